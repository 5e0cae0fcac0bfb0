#include <algorithm>
#include <cosmic/micro/walls.h>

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
      const double v_max = servo.max_speed;
      double v_in;
      if (ww.contact_stiffness > 0.0) {
        const double v_p = servo.gain * error / (ww.contact_stiffness * dt);
        if (servo.integral_steps > 0)
          ww.servo_integral =
              std::clamp(ww.servo_integral + v_p / servo.integral_steps, -v_max, v_max);
        v_in = v_p + ww.servo_integral;
      } else {
        v_in = v_max; // no contact yet: close in
      }
      v_in = std::clamp(v_in, -v_max, v_max);
      const double sign = inward_normal(w).sum(); // +1 for left/bottom, -1 for right/top
      step[w] = sign * v_in * dt;
      ww.velocity = sign * v_in;
    }
  }
  for (int w = 0; w < 4; ++w)
    wall[w].coordinate += step[w];
}

} // namespace cosmic::micro
