#pragma once
/// @file rev_output.h
/// Output of REV results: CSV rows (long format) and ParaView point data on the basis
/// particles. Units: T in Pa, m in N/m, V in m^2, lengths in m.

#include <cosmic/coupling/homogenization.h>
#include <cosmic/micro/snapshot.h>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace cosmic::coupling {

/// snapshot,step,eps22,index,grain,x0,y0,status,members,boundary,volume,T11,T12,T21,T22,m1,m2,
/// M_norm,asymmetry,Msm1,Msm2,F1_imbalance,F2_imbalance,moment_imbalance
/// (x0, y0: reference position of the basis particle; M_norm = |<M>| = sqrt(m1^2 + m2^2);
/// asymmetry = |T12 - T21|; Msm: stress moment (67)_1; status 0 ok, 1 < 3 boundary
/// particles, 2 zero area, with nan averages).
std::string rev_csv_header();
void write_rev_csv_row(std::ostream& os, int snapshot, std::int64_t step, double eps22, int index,
                       int grain, const micro::Vec2& reference_position, const RevResult& r);

/// VTK XML UnstructuredGrid (ASCII) with one vertex cell per basis particle at its current
/// centre in `s`; point data: grain, status, members, boundary_particles, volume, stress
/// (T11 T12 T21 T22), couple_stress (m1 m2 0), couple_stress_norm, asymmetry. `results` holds
/// basis.size() entries. Written atomically; FieldData TimeValue [s] and Step.
void write_rev_vtu(const std::string& path, const micro::ContactNetworkSnapshot& s,
                   const std::vector<int>& basis, const RevResult* results, double time,
                   std::int64_t step);

/// The basis particles inside and outside the first shear band (indices into the basis list),
/// and the rotation measure used: at each basis particle the mean |theta_to - theta_from| of the
/// grains whose reference centres lie within `radius` of it.
struct BandParticles {
  int inside = -1, outside = -1;
  std::vector<double> measure; ///< per basis particle [rad]
};

/// Inside = largest measure. Outside = smallest mean |rotation change| over the larger
/// `outside_radius` (e.g. that of the largest REV), so that the outside particle's REVs stay
/// clear of the band. A grain id >= 0 in `inside_grain` /
/// `outside_grain` overrides the choice (it must be a basis particle; std::runtime_error
/// otherwise).
BandParticles pick_band_particles(const std::vector<micro::Vec2>& reference_centre,
                                  const std::vector<int>& basis,
                                  const std::vector<double>& rotation_from,
                                  const std::vector<double>& rotation_to, double radius,
                                  double outside_radius, int inside_grain = -1,
                                  int outside_grain = -1);

} // namespace cosmic::coupling
