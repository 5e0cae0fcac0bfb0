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

} // namespace cosmic::coupling
