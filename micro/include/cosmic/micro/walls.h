#pragma once
/// @file walls.h
/// The four rigid walls of a rectangular box: 0 left, 1 right, 2 bottom, 3 top. Each is a line
/// with a solid side; a grain overlapping the solid side gets the same area-law force as a
/// grain–grain contact. A wall is fixed, moves with a prescribed velocity (the platens), or is
/// servo-controlled to a prescribed pressure (the side walls; all four during consolidation).

#include <array>
#include <cosmic/micro/conventions.h>

namespace cosmic::micro {

enum class WallControl : int { fixed = 0, velocity = 1, pressure = 2 };

struct Wall {
  double coordinate = 0; ///< x of a left/right wall, y of a bottom/top wall [m]
  WallControl control = WallControl::fixed;
  double velocity = 0; ///< prescribed d(coordinate)/dt (velocity control) [m/s]
  double pressure = 0; ///< prescribed pressure, > 0 pushes into the box (pressure control) [Pa]
  // Results of the last force evaluation:
  double servo_integral = 0;    ///< integral part of the servo speed (pressure control) [m/s]
  Vec2 force{0, 0};             ///< total contact force the grains exert on the wall [N/m]
  double contact_stiffness = 0; ///< sum of k_n over its contacts [Pa]
  int contacts = 0;
};

/// Servo of pressure-controlled walls, a PI controller of the wall speed along its inward normal:
///   v = gain * e / (K dt) + v_i,   dv_i/dt = v_p / (integral_steps dt),   e = p L - F,
/// limited to max_speed, where F is the force the grains exert on the wall, L its loaded length
/// and K the sum of its contacts' normal stiffnesses. The proportional part alone removes the
/// fraction `gain` of the force error per step but lags a moving target (the dilating side
/// walls of a compression test) by an error proportional to the speed; the integral part
/// learns that speed and removes the lag.
struct ServoParameters {
  double gain = 0.02;          ///< [-]; above ~0.1 the contact dampers make the loop unstable
  double integral_steps = 200; ///< integral time in steps [-]; 0 switches the integral off
  double max_speed = 0.0;      ///< [m/s]; must be set > 0 for pressure control
};

class Walls {
public:
  static constexpr int left = 0, right = 1, bottom = 2, top = 3;

  std::array<Wall, 4> wall;
  ServoParameters servo;

  /// Unit normal pointing from the wall into the box.
  static Vec2 inward_normal(int w) {
    switch (w) {
    case left:
      return {1, 0};
    case right:
      return {-1, 0};
    case bottom:
      return {0, 1};
    default:
      return {0, -1};
    }
  }
  /// A point on the wall line.
  Vec2 point(int w) const {
    return w < 2 ? Vec2(wall[w].coordinate, 0.0) : Vec2(0.0, wall[w].coordinate);
  }
  double width() const { return wall[right].coordinate - wall[left].coordinate; }
  double height() const { return wall[top].coordinate - wall[bottom].coordinate; }
  /// Length over which a wall's pressure acts: the box height for side walls, width for platens.
  double loaded_length(int w) const { return w < 2 ? height() : width(); }
  /// Normal force the grains exert on wall w, > 0 when they push it outwards.
  double normal_force(int w) const { return -wall[w].force.dot(inward_normal(w)); }
  /// Velocity of wall w as a vector.
  Vec2 velocity_vector(int w) const {
    return w < 2 ? Vec2(wall[w].velocity, 0.0) : Vec2(0.0, wall[w].velocity);
  }

  /// Moves the walls by one step dt according to their control, using the forces of the last
  /// evaluation. Sets `velocity` of servo walls to the speed they moved with.
  void advance(double dt);
};

} // namespace cosmic::micro
