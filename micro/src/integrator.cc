#include <cosmic/micro/integrator.h>

namespace cosmic::micro {

void predict(IntegratorType type, DofState& s) {
  const std::size_t n = s.size();
  auto& r = s.r;
  if (type == IntegratorType::gear5) {
    // Taylor predictor: r <- P r with P the upper-triangular Pascal matrix.
    for (std::size_t d = 0; d < n; ++d) {
      const double r0 = r[0][d], r1 = r[1][d], r2 = r[2][d], r3 = r[3][d], r4 = r[4][d],
                   r5 = r[5][d];
      r[0][d] = r0 + r1 + r2 + r3 + r4 + r5;
      r[1][d] = r1 + 2 * r2 + 3 * r3 + 4 * r4 + 5 * r5;
      r[2][d] = r2 + 3 * r3 + 6 * r4 + 10 * r5;
      r[3][d] = r3 + 4 * r4 + 10 * r5;
      r[4][d] = r4 + 5 * r5;
    }
  } else {
    // x += v dt + a dt^2/2; v += a dt/2 (first half kick).
    for (std::size_t d = 0; d < n; ++d) {
      r[0][d] += r[1][d] + r[2][d];
      r[1][d] += r[2][d];
    }
  }
}

void correct(IntegratorType type, DofState& s, const double* a, double dt,
             const unsigned char* skip) {
  const std::size_t n = s.size();
  auto& r = s.r;
  const double h = 0.5 * dt * dt;
  if (type == IntegratorType::gear5) {
    constexpr double c0 = 3.0 / 16.0, c1 = 251.0 / 360.0, c3 = 11.0 / 18.0, c4 = 1.0 / 6.0,
                     c5 = 1.0 / 60.0;
    for (std::size_t d = 0; d < n; ++d) {
      if (skip && skip[d])
        continue;
      const double delta = a[d] * h - r[2][d];
      r[0][d] += c0 * delta;
      r[1][d] += c1 * delta;
      r[2][d] += delta;
      r[3][d] += c3 * delta;
      r[4][d] += c4 * delta;
      r[5][d] += c5 * delta;
    }
  } else {
    for (std::size_t d = 0; d < n; ++d) {
      if (skip && skip[d])
        continue;
      r[2][d] = a[d] * h;
      r[1][d] += r[2][d]; // second half kick
    }
  }
}

} // namespace cosmic::micro
