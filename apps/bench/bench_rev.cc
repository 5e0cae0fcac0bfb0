// bench_rev: throughput of the homogenization operator at one instant of the default biaxial
// packing: 1500 REV_5 + 1500 REV_19 (seed Fig. 7a), one evaluation = all ~3000 REVs.
//
// The state is a snapshot of a real run (contacts of a sheared packing):
//   COSMIC_BENCH_SNAPSHOT=/path/to/snapshot_NNNN.bin bench_rev
// default: output/dem_biaxial/snapshots/snapshot_0008.bin (eps22 = -2 % of the default run).
// As in rev_study, the basis particles and memberships come from snapshot_0000.bin of the same
// folder (the reference state) when it exists, else from the snapshot itself.
#include <algorithm>
#include <benchmark/benchmark.h>
#include <chrono>
#include <cmath>
#include <cosmic/coupling/basis_particles.h>
#include <cosmic/coupling/homogenization.h>
#include <cosmic/coupling/rev_material_point.h>
#include <cosmic/micro/biaxial.h>
#include <cosmic/micro/snapshot_io.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

using namespace cosmic;

namespace {

struct Setup {
  micro::ContactNetworkSnapshot snapshot, reference;
  coupling::RevSet revs;
};

const Setup* setup() {
  static std::unique_ptr<Setup> s = [] {
    const char* env = std::getenv("COSMIC_BENCH_SNAPSHOT");
    const std::filesystem::path path = env ? env : "output/dem_biaxial/snapshots/snapshot_0008.bin";
    auto p = std::make_unique<Setup>();
    try {
      p->snapshot = micro::read_snapshot(path.string());
      const auto ref = path.parent_path() / "snapshot_0000.bin";
      p->reference = std::filesystem::exists(ref)
                         ? micro::read_snapshot(ref.string(), p->snapshot.run_id)
                         : p->snapshot;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_rev: %s\n", e.what());
      return std::unique_ptr<Setup>();
    }
    const auto& ref = p->reference;
    const double d = coupling::mean_equal_area_diameter(ref);
    const auto basis = coupling::select_basis_particles(ref.centre, ref.wall_position, 1500, 2 * d);
    for (int n : {5, 19})
      for (int g : basis)
        p->revs.add(g, 0.5 * n * d, ref.centre, n, 2.5 * d);
    return p;
  }();
  return s.get();
}

void BM_AllRevsOneInstant(benchmark::State& state) {
  const Setup* s = setup();
  if (!s) {
    state.SkipWithError("no snapshot: set COSMIC_BENCH_SNAPSHOT");
    return;
  }
  coupling::Homogenizer h(s->revs);
  std::vector<coupling::RevResult> out;
  const coupling::HomogenizationOptions o{state.range(1) != 0, static_cast<int>(state.range(0))};
  for (auto _ : state) {
    h.evaluate(s->snapshot, out, o);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["revs"] = s->revs.size();
  state.counters["contacts"] = static_cast<double>(s->snapshot.contacts.size());
  state.counters["rev_per_s"] = benchmark::Counter(static_cast<double>(s->revs.size()),
                                                   benchmark::Counter::kIsIterationInvariantRate);
}
// args: threads, Love-Weber on/off
BENCHMARK(BM_AllRevsOneInstant)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A fresh Homogenizer: the first evaluation also builds the per-RevSet membership index.
void BM_FirstEvaluation(benchmark::State& state) {
  const Setup* s = setup();
  if (!s) {
    state.SkipWithError("no snapshot: set COSMIC_BENCH_SNAPSHOT");
    return;
  }
  std::vector<coupling::RevResult> out;
  for (auto _ : state) {
    coupling::Homogenizer h(s->revs);
    h.evaluate(s->snapshot, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_FirstEvaluation)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BuildRevSet(benchmark::State& state) {
  const Setup* s = setup();
  if (!s) {
    state.SkipWithError("no snapshot: set COSMIC_BENCH_SNAPSHOT");
    return;
  }
  for (auto _ : state) {
    coupling::RevSet r;
    for (int k = 0; k < s->revs.size(); ++k)
      r.add(s->revs.basis(k), s->revs.radius(k), s->reference.centre, s->revs.size_tag(k),
            2.5 * 2 * s->revs.radius(k) / s->revs.size_tag(k)); // rim 2.5 d, as above
    benchmark::DoNotOptimize(r.total_members());
  }
}
BENCHMARK(BM_BuildRevSet)->Unit(benchmark::kMillisecond);

} // namespace

// The REV material point (rev_material_point.h): an REV_5 cut from a 200-grain packing relaxed
// under the confining pressure, driven by an increment of 1e-4 in gamma22 from the committed
// state; arg 1: with the tangent (condensed for newton; six more relaxations for dynamic, each
// to an unbalanced force ratio of 1e-6).
const micro::Sample& small_relaxed_packing() {
  static const micro::Sample sample = [] {
    micro::BiaxialParameters p;
    p.grains = 200;
    p.width = 0.04 * std::sqrt(200 / 2500.0);
    p.threads = 1;
    p.consolidation_unbalanced_force = 2e-4;
    return micro::relaxed_specimen(p, 2000);
  }();
  return sample;
}

void rev_material_point(benchmark::State& state, coupling::RevSolver solver) {
  const micro::Sample& s = small_relaxed_packing();
  const int basis = micro::central_grain(s);
  coupling::RevMaterialParameters params;
  params.solver = solver;
  coupling::RevMaterialPoint point(s, basis, 2.5 * s.mean_equal_area_diameter(), params);
  coupling::CosseratKinematics k;
  k.strain(1, 1) = -1e-4;
  std::int64_t steps = 0, iterations = 0;
  for (auto _ : state) {
    const auto& r = point.evaluate(k, state.range(0) != 0);
    steps += r.steps;
    iterations += r.newton_iterations;
    benchmark::DoNotOptimize(r.average.stress.data());
  }
  state.counters["members"] = point.members();
  state.counters["dem_steps"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.counters["newton_its"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}

// The default solver (newton); arg 1: with the tangent.
void BM_RevMaterialPoint(benchmark::State& state) {
  rev_material_point(state, coupling::RevSolver::newton);
}
// The damped dynamics (solver dynamic), for the ratio.
void BM_RevMaterialPointDynamic(benchmark::State& state) {
  rev_material_point(state, coupling::RevSolver::dynamic);
}
BENCHMARK(BM_RevMaterialPointDynamic)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RevMaterialPoint)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The contact resultants of an REV_5 at rest (micro::StaticContacts::evaluate), the kernel of
// every static solve and descent step: arg 0 forces only (a descent step), arg 1 with the
// Jacobian (a Newton iteration).
void BM_StaticContacts(benchmark::State& state) {
  const micro::Sample& s = small_relaxed_packing();
  coupling::RevMaterialPoint point(s, micro::central_grain(s), 2.5 * s.mean_equal_area_diameter());
  const micro::StaticContacts contacts(point.committed_state());
  const Eigen::VectorXd q = contacts.configuration(point.committed_state());
  micro::StaticContactState out;
  for (auto _ : state) {
    contacts.evaluate(q, state.range(0) != 0, out);
    benchmark::DoNotOptimize(out.resultant.data());
  }
  state.counters["grains"] = contacts.grains();
  state.counters["contacts"] = static_cast<double>(out.contacts.size());
}
BENCHMARK(BM_StaticContacts)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// A larger packing for REV_19 (about 300 members): 1200 grains.
const micro::Sample& large_relaxed_packing() {
  static const micro::Sample sample = [] {
    micro::BiaxialParameters p;
    p.grains = 1200;
    p.width = 0.04 * std::sqrt(1200 / 2500.0);
    p.threads = 2;
    p.consolidation_unbalanced_force = 2e-4;
    micro::Sample s = micro::relaxed_specimen(p, 2000);
    s.parameters().threads = 1;
    return s;
  }();
  return sample;
}

// A loading path of committed increments with the tangent, as FE2 asks of a material point:
// 200 increments of dgamma22 = -1.5e-4 (to -3 %), dgamma11 = +0.6e-4, dgamma12 = +0.15e-4,
// dgamma21 = -0.05e-4, dkappa = c (2, -1) 1e-5 / d. Args: the REV size n (REV_n) and the
// curvature factor c: 1 is the biaxial-like path; 500 turns the boundary grains by up to
// 0.01 rad per increment, which breaks the interlocking of REV_5 (a peak near
// gamma22 = -1 %, rearrangements, fallbacks to the dynamics). Counters: the
// cost per evaluation (median, mean, max), Newton iterations per evaluation, the share of
// evaluations that fell back to the dynamics, DEM steps per evaluation. With
// COSMIC_BENCH_PATH_CSV=file the path (strain, stress, path taken, cost) is written there.
void BM_RevLoadingPath(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double curvature = static_cast<double>(state.range(1));
  const micro::Sample& s = n <= 5 ? small_relaxed_packing() : large_relaxed_packing();
  const int basis = micro::central_grain(s);
  const double d = s.mean_equal_area_diameter();
  const int increments = 200;
  std::vector<double> cost;
  double iterations = 0, fallbacks = 0, steps = 0;
  int members = 0;
  for (auto _ : state) {
    coupling::RevMaterialPoint point(s, basis, 0.5 * n * d);
    members = point.members();
    coupling::CosseratKinematics k;
    const char* csv_path = std::getenv("COSMIC_BENCH_PATH_CSV");
    std::FILE* csv = csv_path ? std::fopen(csv_path, "w") : nullptr;
    if (csv)
      std::fprintf(csv, "increment,gamma11,gamma22,T11,T22,T12,T21,m1,m2,path,newton_iterations,"
                        "dem_steps,ms,max_overlap_ratio\n");
    for (int i = 1; i <= increments; ++i) {
      k.strain(1, 1) -= 1.5e-4;
      k.strain(0, 0) += 0.6e-4;
      k.strain(0, 1) += 0.15e-4;
      k.strain(1, 0) -= 0.05e-4;
      k.curvature += curvature * micro::Vec2(2e-5, -1e-5) / d;
      const auto t0 = std::chrono::steady_clock::now();
      const coupling::RevMaterialResponse* rp = nullptr;
      try {
        rp = &point.evaluate(k, true);
      } catch (const std::exception& e) {
        state.SkipWithError(
            (std::string("increment ") + std::to_string(i) + ": " + e.what()).c_str());
        break;
      }
      const auto& r = *rp;
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      cost.push_back(ms);
      iterations += r.newton_iterations;
      fallbacks += r.fallback;
      steps += static_cast<double>(r.steps);
      if (csv) {
        const auto& a = r.average;
        std::fprintf(csv, "%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%s,%d,%lld,%.4f,%.4g\n", i,
                     k.strain(0, 0), k.strain(1, 1), a.stress(0, 0), a.stress(1, 1), a.stress(0, 1),
                     a.stress(1, 0), a.couple_stress.x(), a.couple_stress.y(),
                     coupling::to_string(r.path), r.newton_iterations,
                     static_cast<long long>(r.steps), ms,
                     point.trial_state().diagnostics().max_overlap_ratio);
        std::fflush(csv);
      }
      point.commit();
    }
    if (csv)
      std::fclose(csv);
  }
  if (cost.empty())
    return;
  std::vector<double> sorted = cost;
  std::sort(sorted.begin(), sorted.end());
  const double evaluations = static_cast<double>(cost.size());
  double sum = 0;
  for (double c : cost)
    sum += c;
  state.counters["members"] = members;
  state.counters["median_ms"] = sorted[sorted.size() / 2];
  state.counters["mean_ms"] = sum / evaluations;
  state.counters["max_ms"] = sorted.back();
  state.counters["newton_its"] = iterations / evaluations;
  state.counters["fallback_share"] = fallbacks / evaluations;
  state.counters["dem_steps"] = steps / evaluations;
}
BENCHMARK(BM_RevLoadingPath)
    ->Args({5, 1})
    ->Args({5, 500})
    ->Args({19, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
