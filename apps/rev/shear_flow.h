#pragma once
/// @file shear_flow.h
/// A body of grains sheared as a DEM at constant normal stress (rev_shear_study --dynamic and
/// --periodic; docs/fe2.md, "Sheared as a DEM"): the shear grows at a constant rate, and
/// gamma11 and gamma22 follow the specimen's side-wall servo (micro/walls.h) until the normal
/// stresses are -p. The body is an REV's flow (coupling::RevFlow) or a periodic cell
/// (micro::PeriodicCell), behind the small adapters below.

#include "shear_path.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cosmic/coupling/rev_flow.h>
#include <cosmic/micro/periodic_cell.h>
#include <cosmic/micro/stress_servo.h>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cosmic::apps {

/// The servo of the normal strains (micro::NormalStressServo): the specimen's side walls use
/// gain 0.02 and 200 steps.
using FlowServo = micro::NormalStressServo;

/// How a body is sheared: the rate of gamma12 + gamma21 [1/s], the increments and the DEM
/// steps in each, and how the normal stresses are held.
struct ShearFlowControl {
  double pressure = 0; ///< p > 0 [Pa]
  double rate = 0;     ///< of the shear g = gamma12 + gamma21 [1/s]
  long steps = 1;      ///< DEM steps per increment
  int increments = 1;
  double tolerance = 1e-2; ///< an increment's mean stress misses -p by at most 5 of these
  /// Increment 0 (no shear) runs until its mean is within the tolerance, at most this many
  /// times (the path fails if it is not by then; 1: once, whatever its mean); the strains count
  /// from its end (from_settled) or from zero.
  int settle_increments = 1;
  bool from_settled = false;
  /// The shear as gamma12 alone (a simple shear, as the DEM's band is sheared nearly simply;
  /// the servo holds T22 = -p across the sheared layers) instead of gamma12 = gamma21 (the
  /// symmetric shear a macro model without spin asks an REV, whose principal stretches
  /// e^(+-g/2) elongate a cell).
  bool simple_shear = false;
  FlowServo servo;
};

/// An REV's flow with the servo's stiffness of its consolidated state.
struct RevFlowBody {
  coupling::RevFlow& flow;
  Eigen::Vector2d stiffness_at_zero; ///< d<T>11/dgamma11, d<T>22/dgamma22

  double time_step() const { return flow.time_step(); }
  Eigen::Matrix2d stress() const { return flow.average().stress; }
  Eigen::Matrix2d strain() const { return flow.kinematics().strain; }
  double stiffness(int c) const { return stiffness_at_zero(c); }
  void settled() {}
  void step(const Eigen::Matrix2d& rate) {
    flow.set_rate(rate);
    flow.step();
  }
  /// Why the REV is no longer a material, or "".
  std::string lost() const {
    const int n = flow.grains_outside_frame();
    return n > 0 ? std::to_string(n) + " grain(s) left the REV's frame" : "";
  }
};

/// A periodic cell: its velocity gradient is the rate, its stiffness the contacts' affine one.
struct CellBody {
  micro::PeriodicCell& cell;
  std::vector<micro::Vec2> reference{}; ///< the unwrapped centres when the cell had settled at -p
  Eigen::Matrix2d reference_periods = Eigen::Matrix2d::Identity();

  void settled() {
    reference.resize(cell.size());
    for (int g = 0; g < cell.size(); ++g)
      reference[g] = cell.unwrapped_position(g);
    reference_periods = cell.periods();
  }
  /// Where a simple shear went: the cell cut into `bins` layers by the grains' settled height,
  /// the local shear between neighbouring layers from the change of their mean fractional
  /// x-coordinate, over the cell's mean shear: the smallest and the largest (1 and 1 for a
  /// homogeneous shear; a band gives a large one and others near 0).
  std::pair<double, double> shear_spread(int bins) const {
    std::vector<double> sum(bins, 0.0);
    std::vector<int> count(bins, 0);
    const Eigen::Matrix2d h_inv = cell.periods().inverse(), h0_inv = reference_periods.inverse();
    for (int g = 0; g < cell.size(); ++g) {
      const micro::Vec2 s0 = h0_inv * reference[g], s = h_inv * cell.unwrapped_position(g);
      const double y = s0.y() - std::floor(s0.y());
      const int b = std::min(bins - 1, static_cast<int>(y * bins));
      sum[b] += s.x() - s0.x();
      ++count[b];
    }
    const Eigen::Matrix2d h = cell.periods();
    const double mean_shear = h(0, 1) / h(1, 1) - reference_periods(0, 1) / reference_periods(1, 1);
    double lo = 1e300, hi = -1e300;
    for (int b = 0; b < bins; ++b) {
      const int c = (b + 1) % bins;
      if (count[b] == 0 || count[c] == 0)
        continue;
      // Layers 1 / bins of the height apart; the top one meets the bottom one's image.
      const double jump = sum[c] / count[c] - sum[b] / count[b];
      const double local = mean_shear + jump * h(0, 0) / (h(1, 1) / bins);
      lo = std::min(lo, local / mean_shear);
      hi = std::max(hi, local / mean_shear);
    }
    return {lo, hi};
  }

  double time_step() const { return cell.time_step(); }
  Eigen::Matrix2d stress() const { return cell.stress(); }
  Eigen::Matrix2d strain() const { return cell.strain(); }
  double stiffness(int c) const { return cell.affine_stiffness()(c); }
  void step(const Eigen::Matrix2d& rate) {
    cell.set_velocity_gradient(rate);
    cell.step();
  }
  std::string lost() const { return ""; }
};

/// Shears `body` as `control` says; one row per increment with the stresses averaged over it
/// and the strains at its end. Lost where body.lost() says so, or where an increment's mean
/// stress misses -p by more than five tolerances (the body no longer carries the
/// confinement); a blow-up ends the path too.
template <class Body>
ShearPath shear_at_constant_pressure(Body& body, const ShearFlowControl& control) {
  ShearPath out;
  const auto t0 = std::chrono::steady_clock::now();
  const double p = control.pressure, dt = body.time_step(), v_max = 10 * control.rate;
  micro::NormalStressServo servo = control.servo;
  Eigen::Matrix2d F0_inv = Eigen::Matrix2d::Identity(); // the settled state, if counted from
  const auto relative = [&] {
    return Eigen::Matrix2d((Eigen::Matrix2d::Identity() + body.strain()) * F0_inv -
                           Eigen::Matrix2d::Identity());
  };
  const auto record = [&](const Eigen::Matrix2d& T, bool loose) {
    const Eigen::Matrix2d g = relative();
    out.gamma.push_back(g(0, 1) + g(1, 0));
    out.normal_strain.emplace_back(g(0, 0), g(1, 1));
    out.area_change.push_back((Eigen::Matrix2d::Identity() + g).determinant() - 1);
    out.loose.push_back(loose);
    out.tau_ratio.push_back(0.5 * (T(0, 1) + T(1, 0)) / p);
    out.normal_ratio.emplace_back(T(0, 0) / p, T(1, 1) / p);
    out.flowing.push_back(true);
    out.ellipticity.push_back(std::numeric_limits<double>::quiet_NaN());
  };
  try {
    // One increment at `shear_rate`: its mean stress. The stress after a step is the servo's
    // input for the next, so each state is averaged once.
    Eigen::Matrix2d T = body.stress();
    const auto run = [&](double shear_rate) {
      Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
      for (long s = 0; s < control.steps; ++s) {
        const Eigen::Vector2d C(body.stiffness(0), body.stiffness(1));
        const Eigen::Vector2d normal = servo.rates(T, p, C, dt, v_max);
        Eigen::Matrix2d r;
        r(0, 0) = normal(0);
        r(1, 1) = normal(1);
        r(0, 1) = control.simple_shear ? shear_rate : 0.5 * shear_rate;
        r(1, 0) = control.simple_shear ? 0.0 : 0.5 * shear_rate;
        body.step(r);
        T = body.stress();
        sum += T;
      }
      out.evaluations += control.steps;
      return Eigen::Matrix2d(sum / control.steps);
    };
    const auto miss = [&](const Eigen::Matrix2d& mean) {
      return std::max(std::abs(mean(0, 0) + p), std::abs(mean(1, 1) + p));
    };
    // Increment 0, no shear: until its mean is within the tolerance, if settling is asked.
    Eigen::Matrix2d mean = run(0.0);
    for (int k = 1; k < control.settle_increments && miss(mean) > control.tolerance * p; ++k)
      mean = run(0.0);
    if (control.settle_increments > 1 && miss(mean) > control.tolerance * p) {
      std::ostringstream m;
      m << "not settled at -p in " << control.settle_increments << " increments (off by "
        << 100 * miss(mean) / p << " % of p)";
      throw std::runtime_error(m.str());
    }
    if (control.from_settled)
      F0_inv = (Eigen::Matrix2d::Identity() + body.strain()).inverse();
    body.settled();
    for (int i = 0; i <= control.increments; ++i) {
      if (i > 0)
        mean = run(control.rate);
      const Eigen::Matrix2d g = relative();
      std::ostringstream m;
      if (const std::string why = body.lost(); !why.empty())
        m << why << " at gamma = " << g(0, 1) + g(1, 0);
      else if (i > 0 && miss(mean) > 5 * control.tolerance * p)
        m << "-p not held at gamma = " << g(0, 1) + g(1, 0) << " (the increment's mean off by "
          << 100 * miss(mean) / p << " % of p)";
      if (!m.str().empty()) {
        if (!out.gamma.empty())
          m << "; eps_v was " << 100 * out.eps_v(out.gamma.size() - 1) << " %";
        throw std::runtime_error(m.str());
      }
      record(mean, i > 0 && miss(mean) > control.tolerance * p); // held within 5 tolerances only
    }
  } catch (const std::exception& e) {
    out.failed = true;
    out.failure = e.what();
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

/// Whole DEM steps per increment of `final_shear / increments` at about `nominal_rate`, and the
/// rate that makes them exact.
inline void shear_steps(double final_shear, int increments, double nominal_rate, double dt,
                        ShearFlowControl& control) {
  control.increments = increments;
  control.steps = std::max(1L, std::lround(final_shear / increments / (nominal_rate * dt)));
  control.rate = final_shear / increments / (control.steps * dt);
}

} // namespace cosmic::apps
