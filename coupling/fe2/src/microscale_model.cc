#include <algorithm>
#include <cosmic/coupling/ellipticity.h>
#include <cosmic/fe2/microscale_model.h>

namespace cosmic::fe2 {

void RevStatistics::add(const RevStatistics& s) {
  evaluations += s.evaluations;
  newton_iterations += s.newton_iterations;
  fallbacks += s.fallbacks;
  quasi_static += s.quasi_static;
  flowing += s.flowing;
  dem_steps += s.dem_steps;
  seconds += s.seconds;
  max_point_seconds = std::max(max_point_seconds, s.max_point_seconds);
  exported += s.exported;
  imported += s.imported;
}

coupling::CosseratKinematics kinematics_of(const macro::ConstitutiveInputs& in, std::size_t q) {
  coupling::CosseratKinematics k;
  for (int i = 0; i < 2; ++i) {
    k.curvature(i) = in.curvature[q][i];
    for (int j = 0; j < 2; ++j)
      k.strain(i, j) = in.strain[q][i][j];
  }
  return k;
}

void store_response(const Eigen::Matrix2d& stress, const micro::Vec2& couple_stress,
                    const Eigen::Matrix<double, 6, 6>& C, std::size_t q,
                    macro::ConstitutiveOutputs& out) {
  for (int i = 0; i < 2; ++i) {
    out.couple_stress[q][i] = couple_stress(i);
    for (int j = 0; j < 2; ++j) {
      out.stress[q][i][j] = stress(i, j);
      for (int k = 0; k < 2; ++k) {
        out.dstress_dcurvature[q][i][j][k] = C(2 * i + j, 4 + k);
        out.dcouple_dstrain[q][k][i][j] = C(4 + k, 2 * i + j);
        for (int l = 0; l < 2; ++l)
          out.dstress_dstrain[q][i][j][k][l] = C(2 * i + j, 2 * k + l);
      }
      out.dcouple_dcurvature[q][i][j] = C(4 + i, 4 + j);
    }
  }
}

double ellipticity_indicator(const Eigen::Matrix4d& c) {
  return c.allFinite() ? coupling::ellipticity(c).indicator : 1.0;
}

} // namespace cosmic::fe2
