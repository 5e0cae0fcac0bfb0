// bench_rev: throughput of the homogenization operator at one instant of the default biaxial
// packing: 1500 REV_5 + 1500 REV_19 (seed Fig. 7a), one evaluation = all ~3000 REVs.
//
// The state is a snapshot of a real run (contacts of a sheared packing):
//   COSMIC_BENCH_SNAPSHOT=/path/to/snapshot_NNNN.bin bench_rev
// default: output/dem_biaxial/snapshots/snapshot_0008.bin (eps22 = -2 % of the default run).
// As in rev_study, the basis particles and memberships come from snapshot_0000.bin of the same
// folder (the reference state) when it exists, else from the snapshot itself.
#include <benchmark/benchmark.h>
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
// state and relaxed to an unbalanced force ratio of 1e-6; arg 1: with the tangent (six more
// relaxations).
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

void BM_RevMaterialPoint(benchmark::State& state) {
  const micro::Sample& s = small_relaxed_packing();
  const int basis = micro::central_grain(s);
  coupling::RevMaterialPoint point(s, basis, 2.5 * s.mean_equal_area_diameter());
  coupling::CosseratKinematics k;
  k.strain(1, 1) = -1e-4;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto& r = point.evaluate(k, state.range(0) != 0);
    steps += r.steps;
    benchmark::DoNotOptimize(r.average.stress.data());
  }
  state.counters["members"] = point.members();
  state.counters["dem_steps"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_RevMaterialPoint)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
