#include <cosmic/micro/walls.h>

#include <algorithm>

namespace cosmic::micro {

void Walls::advance(double dt) {
  // Pressures act on the lengths of the current box: evaluate all targets before moving.
  std::array<double, 4> step{};
  for (int w = 0; w < 4; ++w) {
    Wall& ww = wall[w];
    if (ww.control == WallControl::velocity) {
      step[w] = ww.velocity * dt;
    } else if (ww.control == WallControl::pressure) {
      const double error = ww.pressure * loaded_length(w) - normal_force(w); // > 0: push in
      const double max_step = servo.max_speed * dt;
      double inward = ww.contact_stiffness > 0.0 ? servo.gain * error / ww.contact_stiffness
                                                 : max_step; // no contact yet: close in
      inward = std::clamp(inward, -max_step, max_step);
      const double sign = inward_normal(w).sum(); // +1 for left/bottom, -1 for right/top
      step[w] = sign * inward;
      ww.velocity = step[w] / dt;
    }
  }
  for (int w = 0; w < 4; ++w)
    wall[w].coordinate += step[w];
}

} // namespace cosmic::micro
