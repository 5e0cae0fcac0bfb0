// rev_constraint_study: REV material points under the boundary constraints D (affine), P
// (periodic) and T (minimal) on the homogeneous path of the biaxial test, against the pure-DEM
// curve (docs/fe2.md, "Which REV").
//
//   rev_constraint_study [--input DIR] [--sizes 5,9,19] [--constraints D,P,T] [--count K]
//                        [--final E] [--increments N] [--relaxation continuation|descent]
//                        [--quasi-static TOL] [--output FILE] [--threads T]
//
// DIR (default output/dem_biaxial) is a dem_biaxial run: its parameters.prm, its consolidated
// state snapshots/snapshot_0000.bin and its response.csv. For each size n, about K (default 12)
// basis grains spread over the specimen (at least one REV radius from the walls) carry REV_n
// material points. Each is driven in N (default 100) equal increments of gamma22 to -E (default
// 0.05), with gamma11 adjusted in every increment (Newton on the REV's own tangent) until
// <T>11 = -p, as the side walls of the DEM hold it, and gamma12 = gamma21 = kappa = 0: the
// path a homogeneous macro state asks of its material points. <T> is the rim-half average (the
// FE2 default). --relaxation and --quasi-static set the fallback of the REVs (the entries
// Relaxation and Quasi-static tolerance of fe2_biaxial, rev_material_point.h). Writes FILE (default
// DIR/../rev_constraints.csv): one row per size, constraint and increment with the means over the
// points that still have an equilibrium, and the mean ellipticity indicator of their tangents and
// the fraction of them that have lost it (ellipticity.h, docs/method.md §4.5). Prints the summary
// table: secant stiffness at -0.1 %, peak -T22 and its strain, T22 at -1, -2 and -5 %, eps_v at the
// peak and at the end, failed points, the cost per evaluation, and the strains at which the first
// point and half of them lose ellipticity; the DEM's row from its response.csv.
#include "cli.h"
#include "options.h"
#include "rev_study_options.h"

#include <algorithm>
#include <chrono>
#include <cosmic/coupling/ellipticity.h>
#include <cosmic/coupling/rev_material_point.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace {

using namespace cosmic;

struct Curve {
  std::vector<double> eps22, eps11, eps_v, T22;
  std::vector<double> ellipticity; ///< of the REV's tangent (ellipticity.h); not in the DEM's
};

/// The summary of a -T22(-eps22) curve.
struct Summary {
  double secant = 0, peak = 0, peak_strain = 0, at1 = 0, at2 = 0, at5 = 0, ev_peak = 0, ev_end = 0;
};

double at_strain(const Curve& c, double e) {
  for (std::size_t i = 1; i < c.eps22.size(); ++i)
    if (-c.eps22[i] >= e) {
      const double s = (e + c.eps22[i - 1]) / (c.eps22[i - 1] - c.eps22[i]);
      return c.T22[i - 1] + s * (c.T22[i] - c.T22[i - 1]);
    }
  return std::numeric_limits<double>::quiet_NaN();
}

Summary summarize(const Curve& c) {
  Summary s;
  if (c.eps22.size() < 2)
    return s;
  s.secant = (at_strain(c, 1e-3) - c.T22[0]) / -1e-3;
  std::size_t peak = 0;
  for (std::size_t i = 0; i < c.T22.size(); ++i)
    if (c.T22[i] < c.T22[peak])
      peak = i;
  s.peak = -c.T22[peak];
  s.peak_strain = -c.eps22[peak];
  s.ev_peak = c.eps_v[peak];
  s.ev_end = c.eps_v.back();
  s.at1 = at_strain(c, 0.01);
  s.at2 = at_strain(c, 0.02);
  s.at5 = at_strain(c, 0.05);
  return s;
}

Curve read_dem_curve(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream h(line);
    for (std::string f; std::getline(h, f, ',');)
      names.push_back(f);
  }
  const auto column = [&](const std::string& n) {
    const auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end())
      throw std::runtime_error(path + " has no column '" + n + "'");
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t e11 = column("eps11"), e22 = column("eps22"), ev = column("eps_v"),
                    t22 = column("T22");
  Curve c;
  for (int row = 2; std::getline(in, line); ++row) {
    std::vector<double> v;
    std::stringstream r(line);
    for (std::string f; std::getline(r, f, ',');) {
      const auto x = apps::parse_number(f);
      if (!x)
        throw std::runtime_error(path + ":" + std::to_string(row) + ": '" + f +
                                 "' is not a number");
      v.push_back(*x);
    }
    if (v.size() != names.size())
      throw std::runtime_error(path + ":" + std::to_string(row) + ": " + std::to_string(v.size()) +
                               " fields for " + std::to_string(names.size()) + " columns");
    c.eps11.push_back(v[e11]);
    c.eps22.push_back(v[e22]);
    c.eps_v.push_back(v[ev]);
    c.T22.push_back(v[t22]);
  }
  return c;
}

struct PointPath {
  Curve curve;
  bool failed = false;
  double seconds = 0;
  long evaluations = 0;
  std::string failure;
};

/// One REV on the mixed path; stops at the first increment without equilibrium.
PointPath drive(const micro::Sample& source, int basis, double radius,
                coupling::RevMaterialParameters params, double pressure, double final_strain,
                int increments) {
  PointPath out;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    coupling::RevMaterialPoint point(source, basis, radius, params);
    coupling::CosseratKinematics k;
    for (int i = 0; i <= increments; ++i) {
      k.strain(1, 1) = -final_strain * i / increments;
      const coupling::RevMaterialResponse* r = nullptr;
      for (int it = 0; it < 8; ++it) {
        r = &point.evaluate(k, true);
        ++out.evaluations;
        if (!r->converged)
          throw std::runtime_error("no equilibrium at increment " + std::to_string(i) +
                                   " (residual " + std::to_string(r->newton_residual) + ")");
        const double miss = r->average.stress(0, 0) + pressure;
        if (std::abs(miss) < 1e-3 * pressure)
          break;
        const double c11 = r->tangent(0, 0);
        if (!(c11 > 0))
          throw std::runtime_error("dT11/dgamma11 <= 0 at increment " + std::to_string(i));
        k.strain(0, 0) -= miss / c11;
      }
      const auto& a = r->average;
      out.curve.eps22.push_back(k.strain(1, 1));
      out.curve.eps11.push_back(k.strain(0, 0));
      out.curve.eps_v.push_back(k.strain(0, 0) + k.strain(1, 1));
      out.curve.T22.push_back(a.stress(1, 1));
      out.curve.ellipticity.push_back(
          coupling::ellipticity(r->tangent.topLeftCorner<4, 4>()).indicator);
      point.commit();
    }
  } catch (const std::exception& e) {
    out.failed = true;
    out.failure = e.what();
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void print_row(const char* name, const Summary& s, const std::string& extra) {
  std::printf("%-14s %9.1f %9.1f %8.2f %9.1f %9.1f %9.1f %8.2f %8.2f  %s\n", name, s.secant / 1e6,
              s.peak / 1e3, 100 * s.peak_strain, -s.at1 / 1e3, -s.at2 / 1e3, -s.at5 / 1e3,
              100 * s.ev_peak, 100 * s.ev_end, extra.c_str());
}

} // namespace

int main(int argc, char** argv) {
  apps::PathStudyOptions o("5,9,19", "D,P,T", "continuation", "0", "0.05");
  apps::Options options("rev_constraint_study");
  o.add_to(options, "final |eps22| of the path, in (0, 0.5)", "E", "rev_constraints.csv");
  try {
    if (!o.parse(options, argc, argv, 0.5, false, "a strain"))
      return 0;
  } catch (const apps::UsageError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  const std::string& input = o.input;
  const long count = o.count, increments = o.increments, threads = o.threads;
  const double quasi_static = o.quasi_static, final_strain = o.final_value;
  try {
    const std::vector<long> sizes = apps::parse_rev_sizes(o.sizes);
    const apps::StudySpecimen specimen(input);
    const micro::BiaxialParameters& bp = specimen.parameters;
    const micro::Sample& source = specimen.sample;
    const Curve dem = read_dem_curve(input + "/response.csv");
    std::ofstream csv(o.output);
    if (!csv)
      throw std::runtime_error("cannot write " + o.output);
    csv << "size,constraint,increment,points,eps22,eps11,eps_v,T22,ellipticity,nonelliptic\n";
    std::printf("Homogeneous biaxial path, <T>11 = -p = %.0f kPa, to eps22 = -%.1f %% in %ld "
                "increments; means over the points\n",
                -bp.pressure / 1e3, 100 * final_strain, increments);
    std::printf("%-14s %9s %9s %8s %9s %9s %9s %8s %8s\n", "", "E0.1 MPa", "peak kPa", "at %",
                "-T22 1%", "-T22 2%", "-T22 5%", "ev pk %", "ev end %");
    print_row("DEM", summarize(dem), "(" + input + "/response.csv)");
    for (const long n : sizes) {
      const double radius = specimen.radius(n);
      const std::vector<int> basis = specimen.basis(n, count);
      for (const auto& kind : o.kinds) {
        const coupling::RevMaterialParameters params =
            apps::study_rev_parameters(kind.boundary, o.relaxation, quasi_static);
        std::vector<PointPath> paths(basis.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(static_cast <int>(threads))
        for (std::size_t b = 0; b < basis.size(); ++b)
          paths[b] = drive(source, basis[b], radius, params, bp.pressure, final_strain,
                           static_cast<int>(increments));
        Curve mean;
        double seconds = 0;
        long evaluations = 0, failed = 0;
        std::string first_failure;
        for (std::size_t i = 0; i < paths.size(); ++i) {
          const PointPath& p = paths[i];
          seconds += p.seconds;
          evaluations += p.evaluations;
          if (p.failed) {
            std::cerr << "  point " << i << " (grain " << basis[i] << "): " << p.failure << '\n';
            ++failed;
            if (first_failure.empty())
              first_failure = p.failure;
          }
        }
        // Where the points' tangents lose ellipticity: the first of them, and half of them.
        double first_loss = -1, half_loss = -1;
        for (long i = 0; i <= increments; ++i) {
          double e11 = 0, t22 = 0, elliptic = 0;
          int alive = 0, lost = 0;
          for (const auto& p : paths)
            if (static_cast<long>(p.curve.eps22.size()) > i) {
              e11 += p.curve.eps11[i];
              t22 += p.curve.T22[i];
              elliptic += p.curve.ellipticity[i];
              lost += p.curve.ellipticity[i] <= 0;
              ++alive;
            }
          if (alive == 0)
            break;
          const double e22 = -final_strain * static_cast<double>(i) / increments;
          mean.eps22.push_back(e22);
          mean.eps11.push_back(e11 / alive);
          mean.eps_v.push_back(e11 / alive + e22);
          mean.T22.push_back(t22 / alive);
          csv << n << ',' << kind.label << ',' << i << ',' << alive << ',' << e22 << ','
              << e11 / alive << ',' << e11 / alive + e22 << ',' << t22 / alive << ','
              << elliptic / alive << ',' << static_cast<double>(lost) / alive << '\n';
          if (lost > 0 && first_loss < 0)
            first_loss = -e22;
          if (2 * lost >= alive && half_loss < 0)
            half_loss = -e22;
        }
        std::ostringstream extra;
        extra.precision(3);
        extra << basis.size() << " points, " << failed << " failed, "
              << 1e3 * seconds / std::max(1L, evaluations) << " ms/evaluation";
        const auto percent = [](double e) {
          std::ostringstream o;
          o.precision(3);
          if (e < 0)
            o << "not";
          else
            o << 100 * e << " %";
          return o.str();
        };
        extra << "; not elliptic: the first at " << percent(first_loss) << ", half at "
              << percent(half_loss);
        if (!first_failure.empty())
          extra << " (first: " << first_failure << ")";
        const std::string name = std::string(kind.label) + " REV_" + std::to_string(n);
        print_row(name.c_str(), summarize(mean), extra.str());
        std::fflush(stdout);
      }
    }
    std::printf("Written: %s\n", o.output.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
