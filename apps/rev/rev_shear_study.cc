// rev_shear_study: REV material points sheared at constant normal stress, towards their
// critical state (docs/fe2.md, "How far an REV dilates").
//
//   rev_shear_study [--input DIR] [--sizes 5,9] [--constraints P] [--count K] [--final G]
//                   [--increments N] [--relaxation continuation|descent] [--quasi-static TOL]
//                   [--output FILE] [--threads T] [--flow F] [--dynamic I] [--periodic N]
//
// DIR (default output/dem_biaxial) is a dem_biaxial run: its parameters.prm and its
// consolidated state snapshots/snapshot_0000.bin. For each size n, about K (default 12) basis
// grains spread over the specimen carry REV_n material points (rev_constraint_study's choice).
// Each is driven in N (default 100) equal increments of the shear gamma12 = gamma21 = gamma / 2
// to gamma = G (default 0.5), with gamma11 and gamma22 adjusted in every increment (Newton on the
// REV's own tangent) until <T>11 = <T>22 = -p (to the quasi-static tolerance times p, or 1e-3 p
// without it; an REV whose answer jumps between states as the control moves it is held at the
// best of them if that is within five times the tolerance, and marked loose): a homogeneous
// shear under the confining pressure on both normals (both normal strains free, so not the
// simple shear of a layer), the grains' mean rotation that of the continuum (kappa = 0). It
// takes a granular material towards its critical state, where the shear stress ratio tau / p,
// tau = (<T>12 + <T>21) / 2, and the volume change eps_v = gamma11 + gamma22 (from zero strain,
// as FE2 asks it) level off. (The REV's skew stress is not held: under P its grains' mean
// rotation is free, and a skew strain moves the REV rigidly.) A point is lost at the first
// increment where the control cannot hold -p, or where the REV has no equilibrium at a trial
// strain. Writes FILE (default DIR/../rev_shear.csv): one row per size, constraint, point and
// increment held, with its strains, stresses, ellipticity indicator, whether the bounded flow
// answered and whether it was held loosely, the path's final shear G, and whether the point was
// lost after this row. Prints per point where it was lost and why (stderr), and per size and
// constraint: the median peak tau / p and its shear, the area change J - 1 at gamma = 0.1, 0.2
// and 0.3 over the points whose path reaches them (their count in brackets), the points lost
// with the median shear and J - 1 there, and the cost per evaluation. With --flow F an REV without
// an acceptable static state answers by F descent evaluations from the predictor, as in fe2_biaxial
// (Flow iterations; docs/method.md 6.4).
//
// With --dynamic I each REV is sheared as a DEM instead (coupling::RevFlow, docs/method.md 6.6):
// the same grains under the same constraint, gamma12 = gamma21 at the rate of the inertial
// number I (I = rate d sqrt(rho / p), as dem_biaxial's), gamma11 and gamma22 moved by the
// specimen's side-wall servo (gain 0.02, integral time 200 steps) with the REV's own normal
// stiffness at zero strain. Increment 0 holds the shear at zero while the servo takes the
// stresses to -p; each row has the stresses averaged over its increment and the strains at its
// end. A point is lost where an interior grain leaves the REV's frame, where the mean stress
// of an increment misses -p by more than five tolerances (the REV no longer carries the
// confinement), or where the DEM blows up.
//
// With --periodic N (and --dynamic I) the bodies are K periodic cells (micro::PeriodicCell,
// docs/method.md 2.7) of N columns and about as many rows of grains of the specimen's kind (its
// lattice spacing, disorder, density and contact law; random seeds 1..K), consolidated to -p by
// the same servo and then sheared as a DEM in simple shear (gamma12 alone, as the DEM's band is
// sheared nearly simply; the servo holds T11 = T22 = -p), strains from the consolidated cell.
// Per cell it prints (stderr) where its shear went: the local shear of layers about two grain
// rows thick over the cell's mean, the smallest and the largest (1 and 1 if homogeneous). A
// cell has no frame to lose: its grains touch their neighbours' images across the period.
//
// Every table row also has the area change J - 1 = det(I + gamma) - 1, which the trace eps_v
// exceeds by gamma12 gamma21 - gamma11 gamma22 (g^2 / 4 - gamma11 gamma22 under a symmetric
// shear g).
#include "cli.h"
#include "options.h"
#include "rev_study_options.h"
#include "shear_flow.h"
#include "shear_path.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cosmic/coupling/cell_material_point.h>
#include <cosmic/coupling/ellipticity.h>
#include <cosmic/coupling/rev_flow.h>
#include <cosmic/coupling/rev_material_point.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <utility>

namespace {

using namespace cosmic;

/// The REV's kinematics for the shear g and the adjusted normal strains x = (gamma11, gamma22).
coupling::CosseratKinematics shear_kinematics(double g, const Eigen::Vector2d& x) {
  coupling::CosseratKinematics k;
  k.strain(0, 0) = x(0);
  k.strain(1, 1) = x(1);
  k.strain(0, 1) = 0.5 * g;
  k.strain(1, 0) = 0.5 * g;
  return k;
}

/// One REV sheared under -p on both normals, held to `tolerance` p; stops at the first
/// increment without an equilibrium or whose stresses cannot be held.
apps::ShearPath drive(const micro::Sample& source, int basis, double radius,
                      const coupling::RevMaterialParameters& params, double pressure,
                      double final_shear, int increments, double tolerance) {
  apps::ShearPath out;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    coupling::RevMaterialPoint point(source, basis, radius, params);
    Eigen::Vector2d x = Eigen::Vector2d::Zero(), last_change = Eigen::Vector2d::Zero();
    for (int i = 0; i <= increments; ++i) {
      const double g = final_shear * i / increments;
      const Eigen::Vector2d start = x;
      x += last_change; // the last increment's change of the unknowns: the predictor
      const coupling::RevMaterialResponse* r = nullptr;
      bool held = false;
      double worst = 0, best_worst = std::numeric_limits<double>::infinity();
      Eigen::Vector2d best = x;
      // The REV at `at`: its larger miss of -p (also in `worst`); throws if it has no answer.
      const auto answer = [&](const Eigen::Vector2d& at) {
        r = &point.evaluate(shear_kinematics(g, at), true);
        ++out.evaluations;
        if (!r->converged && !r->flowing)
          throw std::runtime_error("no equilibrium at gamma = " + std::to_string(g) +
                                   " (residual " + std::to_string(r->newton_residual) + ")");
        const Eigen::Matrix2d& T = r->average.stress;
        worst = std::max(std::abs(T(0, 0) + pressure), std::abs(T(1, 1) + pressure));
        return worst;
      };
      for (int it = 0; it < 30 && !held; ++it) {
        answer(x);
        if (worst < best_worst) {
          best_worst = worst;
          best = x;
        }
        held = worst < tolerance * pressure;
        if (held)
          break;
        const Eigen::Matrix2d& T = r->average.stress;
        const Eigen::Vector2d miss(T(0, 0) + pressure, T(1, 1) + pressure);
        // d(miss) / d(gamma11, gamma22): rows and columns 11 and 22 of the tangent (component
        // order 11, 12, 21, 22).
        const Eigen::Matrix<double, 6, 6>& C = r->tangent;
        Eigen::Matrix2d J;
        J << C(0, 0), C(0, 3), C(3, 0), C(3, 3);
        const Eigen::FullPivLU<Eigen::Matrix2d> lu(J);
        if (!lu.isInvertible())
          throw std::runtime_error("singular stress control at gamma = " + std::to_string(g));
        Eigen::Vector2d dx = lu.solve(-miss);
        // At most 1 % of strain per correction: a nearly singular tangent asks more.
        const double largest = dx.cwiseAbs().maxCoeff();
        if (largest > 0.01)
          dx *= 0.01 / largest;
        x += dx;
      }
      // An REV that jumps between two states as the control moves it (a rearrangement between
      // nearby strains: the control then cycles) is held at the best of them if that is within
      // five times the tolerance, and counted.
      if (!held && best_worst < 5 * tolerance * pressure &&
          answer(best) < 5 * tolerance * pressure) {
        x = best;
        held = true;
      }
      if (!held) {
        std::ostringstream m;
        m << "-p not held at gamma = " << g << " (the closest of its iterates off by "
          << 100 * best_worst / pressure << " % of p; eps_v was " << 100 * (start(0) + start(1))
          << " %)";
        throw std::runtime_error(m.str());
      }
      const Eigen::Matrix2d& T = r->average.stress;
      out.gamma.push_back(g);
      out.normal_strain.emplace_back(x(0), x(1));
      out.area_change.push_back((1 + x(0)) * (1 + x(1)) - 0.25 * g * g - 1);
      out.loose.push_back(best_worst >= tolerance * pressure);
      out.tau_ratio.push_back(0.5 * (T(0, 1) + T(1, 0)) / pressure);
      out.normal_ratio.emplace_back(T(0, 0) / pressure, T(1, 1) / pressure);
      out.flowing.push_back(r->flowing);
      out.ellipticity.push_back(coupling::ellipticity(r->tangent.topLeftCorner<4, 4>()).indicator);
      point.commit();
      // The first increment's predictor is not the adjustment to -p at g = 0.
      last_change = i == 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(x - start);
    }
  } catch (const std::exception& e) {
    out.failed = true;
    out.failure = e.what();
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

/// One REV sheared as a DEM (coupling::RevFlow) at the inertial number `inertial`.
apps::ShearPath drive_flow(const micro::Sample& source, int basis, double radius,
                           const coupling::RevMaterialParameters& params, double pressure,
                           double final_shear, int increments, double inertial, double tolerance) {
  try {
    coupling::RevMaterialPoint point(source, basis, radius, params);
    // The servo's stiffness: d<T>11/dgamma11 and d<T>22/dgamma22 of the consolidated state.
    const Eigen::Matrix<double, 6, 6> C = point.evaluate({}, true).tangent;
    point.revert();
    if (!(C(0, 0) > 0 && C(3, 3) > 0))
      throw std::runtime_error("no positive normal stiffness at zero strain for the servo");
    coupling::RevFlow flow(point);
    apps::RevFlowBody body{flow, Eigen::Vector2d(C(0, 0), C(3, 3))};
    const double density = source.mass(basis) / source.area(basis);
    apps::ShearFlowControl control;
    control.pressure = pressure;
    control.tolerance = tolerance;
    apps::shear_steps(final_shear, increments,
                      inertial / (point.mean_diameter() * std::sqrt(density / pressure)),
                      flow.time_step(), control);
    return apps::shear_at_constant_pressure(body, control);
  } catch (const std::exception& e) {
    apps::ShearPath out;
    out.failed = true;
    out.failure = e.what();
    return out;
  }
}

/// A periodic cell of `columns` x about as many grains of the specimen's kind (spacing,
/// disorder, density, contact law; the packing's own random seed), consolidated to -p by the
/// servo and then sheared as a DEM in simple shear (gamma12 alone); strains from the
/// consolidated cell.
apps::ShearPath drive_cell(const micro::BiaxialParameters& bp, int columns, std::uint64_t seed,
                           double final_shear, int increments, double inertial, double tolerance) {
  try {
    micro::PeriodicCell cell = coupling::cell_of_specimen_kind(bp, columns, seed);
    apps::CellBody body{cell};
    apps::ShearFlowControl control;
    control.pressure = bp.pressure;
    control.tolerance = tolerance;
    control.settle_increments = 200;
    control.from_settled = true;
    control.simple_shear = true;
    apps::shear_steps(final_shear, increments,
                      inertial / (cell.mean_diameter() * std::sqrt(bp.density / bp.pressure)),
                      cell.time_step(), control);
    apps::ShearPath out = apps::shear_at_constant_pressure(body, control);
    if (!body.reference.empty()) {
      const int bins = std::max(4, coupling::cell_rows(columns) / 2);
      const auto [lo, hi] = body.shear_spread(bins);
      std::ostringstream m;
      m.precision(3);
      m << "the local shear of its " << bins << " layers over the mean: " << lo << " to " << hi;
      out.note = m.str();
    }
    return out;
  } catch (const std::exception& e) {
    apps::ShearPath out;
    out.failed = true;
    out.failure = e.what();
    return out;
  }
}

/// Writes the rows of one group of paths (a size and constraint, or the periodic cells) to
/// `csv` and prints its summary: the median peak tau / p and its shear, eps_v at 0.1, 0.2 and 0.3
/// over the points held there, the points lost, and the cost.
void report(long size, const std::string& label, const std::string& name,
            const std::vector<int>& ids, const std::vector<apps::ShearPath>& paths,
            double final_shear, bool dem, std::ostream& csv) {
  for (std::size_t b = 0; b < paths.size(); ++b)
    for (std::size_t i = 0; i < paths[b].gamma.size(); ++i)
      csv << size << ',' << label << ',' << b << ',' << ids[b] << ',' << i << ','
          << paths[b].gamma[i] << ',' << paths[b].normal_strain[i].first << ','
          << paths[b].normal_strain[i].second << ',' << paths[b].eps_v(i) << ','
          << paths[b].area_change[i] << ',' << paths[b].tau_ratio[i] << ','
          << paths[b].normal_ratio[i].first << ',' << paths[b].normal_ratio[i].second << ','
          << paths[b].ellipticity[i] << ',' << int(paths[b].flowing[i]) << ','
          << int(paths[b].loose[i]) << ',' << final_shear << ','
          << int(paths[b].failed && i + 1 == paths[b].gamma.size()) << '\n';
  double seconds = 0;
  long evaluations = 0, loose = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    seconds += paths[i].seconds;
    evaluations += paths[i].evaluations;
    loose += std::count(paths[i].loose.begin(), paths[i].loose.end(), true);
    if (paths[i].failed)
      std::cerr << "  point " << i << " (grain " << ids[i] << "): " << paths[i].failure << '\n';
    if (!paths[i].note.empty())
      std::cerr << "  point " << i << " (seed " << ids[i] << "): " << paths[i].note << '\n';
  }
  // Per point: its peak tau / p and the shear there, and where it was lost. At the
  // shears of the table: the area change J - 1 over the points whose path reaches them (each
  // interpolated on its own path: a cell's shear is not exactly a multiple of the increment's),
  // and how many.
  std::vector<double> peak_tau, peak_gamma, lost_gamma, lost_ev;
  for (const auto& path : paths) {
    if (path.gamma.empty())
      continue;
    const auto k =
        std::max_element(path.tau_ratio.begin(), path.tau_ratio.end()) - path.tau_ratio.begin();
    peak_tau.push_back(path.tau_ratio[k]);
    peak_gamma.push_back(path.gamma[k]);
    if (path.failed) {
      lost_gamma.push_back(path.gamma.back());
      lost_ev.push_back(path.area_change.back());
    }
  }
  const auto median = [](std::vector<double> v) {
    if (v.empty())
      return std::numeric_limits<double>::quiet_NaN();
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  std::ostringstream row;
  row.precision(3);
  row << name << ": " << paths.size() << " points; peak tau/p " << median(peak_tau) << " at gamma "
      << median(peak_gamma) << " (medians); J-1";
  for (const double at : {0.1, 0.2, 0.3}) {
    double e = 0;
    int held = 0;
    for (const auto& path : paths)
      for (std::size_t i = 1; i < path.gamma.size(); ++i)
        if (path.gamma[i - 1] < at && path.gamma[i] >= at - 1e-9) {
          const double w = (at - path.gamma[i - 1]) / (path.gamma[i] - path.gamma[i - 1]);
          e += (1 - w) * path.area_change[i - 1] + w * path.area_change[i];
          ++held;
          break;
        }
    if (held > 0)
      row << " " << 100 * e / held << " % at " << at << " (" << held << ")";
  }
  row << "; " << lost_gamma.size() << " lost";
  if (!lost_gamma.empty())
    row << " at a median gamma " << median(lost_gamma) << ", J-1 " << 100 * median(lost_ev) << " %";
  row << "; " << loose << " increments held within 5 tolerances; "
      << (dem ? 1e6 : 1e3) * seconds / std::max(1L, evaluations)
      << (dem ? " us/DEM step" : " ms/evaluation");
  std::printf("%s\n", row.str().c_str());
  std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv) {
  apps::PathStudyOptions o("5,9", "P", "descent", "1e-2", "0.5");
  long flow = 0;
  std::string dynamic = "0";
  apps::Options options("rev_shear_study");
  o.add_to(options, "final shear gamma12 + gamma21, in (0, 2]", "G", "rev_shear.csv");
  options.integer("--flow", &flow, 0,
                  "descent evaluations of the bounded flow that answers an REV without an "
                  "acceptable static state (fe2_biaxial's Flow iterations; 0: off, the point "
                  "is lost there)");
  options.text("--dynamic", &dynamic,
               "shear the REVs as a DEM at this inertial number of the shear rate, with the "
               "normal strains servo-controlled to -p (0: the static path)",
               "I");
  long cells = 0;
  options.integer("--periodic", &cells, 0,
                  "shear --count periodic cells this many grains wide, of the specimen's "
                  "grains, as a DEM (needs --dynamic; --sizes and --constraints do not apply)");
  double inertial = 0;
  try {
    if (!o.parse(options, argc, argv, 2, true, "a shear"))
      return 0;
    const auto i = apps::parse_number(dynamic);
    if (!i || !(*i >= 0 && *i <= 0.1))
      throw apps::UsageError("--dynamic needs an inertial number in [0, 0.1], got '" + dynamic +
                             "'");
    inertial = *i;
    if (inertial > 0 && flow > 0)
      throw apps::UsageError("--dynamic and --flow exclude each other");
    if (cells > 0 && inertial == 0)
      throw apps::UsageError("--periodic needs --dynamic I (a cell is sheared as a DEM)");
    if (cells != 0 && cells < 3)
      throw apps::UsageError("--periodic needs at least 3 grains across");
  } catch (const apps::UsageError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  const std::string& input = o.input;
  const long count = o.count, increments = o.increments, threads = o.threads;
  const double quasi_static = o.quasi_static, final_shear = o.final_value;
  const double tolerance = quasi_static > 0 ? quasi_static : 1e-3;
  try {
    const std::vector<long> sizes = apps::parse_rev_sizes(o.sizes);
    const apps::StudySpecimen specimen(input);
    const micro::BiaxialParameters& bp = specimen.parameters;
    const micro::Sample& source = specimen.sample;
    const double p = bp.pressure; // the confining pressure, > 0
    std::ofstream csv(o.output);
    if (!csv)
      throw std::runtime_error("cannot write " + o.output);
    csv << "size,constraint,point,grain,increment,gamma,gamma11,gamma22,eps_v,area_change,"
           "tau_over_p,"
           "T11_over_p,T22_over_p,ellipticity,flowing,loose,final,lost\n";
    std::printf("Shear at <T>11 = <T>22 = -p = %.0f kPa, to gamma = %.2f in %ld increments%s\n",
                -p / 1e3, final_shear, increments,
                inertial > 0 ? (", as a DEM at the inertial number " + dynamic).c_str() : "");
    if (cells > 0) {
      std::vector<int> seeds(static_cast<std::size_t>(count));
      std::vector<apps::ShearPath> paths(seeds.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(static_cast <int>(threads))
      for (std::size_t b = 0; b < seeds.size(); ++b) {
        seeds[b] = static_cast<int>(b) + 1;
        paths[b] = drive_cell(bp, static_cast<int>(cells), static_cast<std::uint64_t>(seeds[b]),
                              final_shear, static_cast<int>(increments), inertial, tolerance);
      }
      report(cells, "C", "periodic cell " + std::to_string(cells) + " grains wide", seeds, paths,
             final_shear, true, csv);
    }
    for (const long n : cells > 0 ? std::vector<long>{} : sizes) {
      const double radius = specimen.radius(n);
      const std::vector<int> basis = specimen.basis(n, count);
      for (const auto& kind : o.kinds) {
        coupling::RevMaterialParameters params =
            apps::study_rev_parameters(kind.boundary, o.relaxation, quasi_static);
        params.flow_iterations = static_cast<int>(flow);
        std::vector<apps::ShearPath> paths(basis.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(static_cast <int>(threads))
        for (std::size_t b = 0; b < basis.size(); ++b)
          paths[b] = inertial > 0 ? drive_flow(source, basis[b], radius, params, p, final_shear,
                                               static_cast<int>(increments), inertial, tolerance)
                                  : drive(source, basis[b], radius, params, p, final_shear,
                                          static_cast<int>(increments), tolerance);
        report(n, kind.label, std::string(kind.label) + " REV_" + std::to_string(n), basis, paths,
               final_shear, inertial > 0, csv);
      }
    }
    std::printf("Written: %s\n", o.output.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
