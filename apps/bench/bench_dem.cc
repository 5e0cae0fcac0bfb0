// DEM throughput on the default dense packing (2500 Voronoi grains under confinement):
// particle-steps per second on 1 and 2 threads, and the cost of one contact evaluation.
//
//   build/apps/bench/bench_dem [--benchmark_filter=...]
//
// The packing is the default biaxial specimen after 3000 steps of consolidation: every grain
// is in contact with its Voronoi neighbours (mean coordination ~5.8), as during the test.
// BM_PeriodicCellShear/N/S: a periodic cell N grains wide of the specimen's kind (spacing,
// disorder 0.6, contact law), compressed into contact and sheared simply at about the
// studies' rate, with a Verlet skin of S / 10 mean diameters: steps per second and the list's
// rebuilds per step.
#include <algorithm>
#include <benchmark/benchmark.h>
#include <cmath>
#include <cosmic/micro/biaxial.h>
#include <cosmic/micro/overlap.h>
#include <cosmic/micro/periodic_cell.h>

namespace {

using namespace cosmic::micro;

const BiaxialTest& dense_packing() {
  static const BiaxialTest test = [] {
    BiaxialParameters p;
    p.threads = 1;
    BiaxialTest t(p);
    for (int k = 0; k < 3000; ++k)
      t.advance();
    return t;
  }();
  return test;
}

void BM_DemStep(benchmark::State& state) {
  BiaxialTest t = dense_packing();
  Sample& s = t.sample();
  s.parameters().threads = static_cast<int>(state.range(0));
  s.run(20); // warm the caches and the thread pool
  for (auto _ : state)
    s.step();
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(s.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["grains"] = s.size();
  state.counters["contacts"] = s.diagnostics().grain_contacts + s.diagnostics().wall_contacts;
}
BENCHMARK(BM_DemStep)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

/// Overlap geometry of every touching grain pair, as the force loop calls it.
void BM_ContactGeometry(benchmark::State& state) {
  const Sample& s = dense_packing().sample();
  std::vector<std::pair<int, int>> touching;
  for (std::size_t k = 0; k < s.pairs().size(); ++k)
    if (s.pairs()[k].j >= 0 && s.pair_results()[k].area > 0)
      touching.emplace_back(s.pairs()[k].i, s.pairs()[k].j);
  // World shapes with their normals and bounding circles.
  std::vector<std::vector<Vec2>> normals(s.size());
  std::vector<ConvexShape> shapes(s.size());
  for (int g = 0; g < s.size(); ++g) {
    const PolygonView v = s.world_polygon(g);
    normals[g].resize(v.n);
    edge_normals(v, normals[g].data());
    shapes[g] = {v.v, normals[g].data(), v.n, s.position(g), s.bounding_radius(g)};
  }
  double sum = 0;
  for (auto _ : state) {
    for (const auto& [i, j] : touching) {
      Overlap o;
      if (convex_overlap(shapes[i], shapes[j], s.position(j) - s.position(i), o))
        sum += o.area;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(touching.size()));
  state.counters["ns_per_contact"] = benchmark::Counter(
      static_cast<double>(touching.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["contacts"] = static_cast<double>(touching.size());
}
BENCHMARK(BM_ContactGeometry)->Unit(benchmark::kMicrosecond);

void BM_PeriodicCellShear(benchmark::State& state) {
  PeriodicPackingParameters pp;
  pp.columns = static_cast<int>(state.range(0));
  pp.rows = 2 * static_cast<int>(std::lround(pp.columns / std::sqrt(3.0)));
  pp.spacing = std::sqrt(0.04 * 0.08 / (2500 * std::sqrt(3.0) / 2)); // the specimen's
  pp.disorder = 0.6;
  PeriodicCellParameters cp;
  cp.contact = BiaxialParameters::default_contact();
  cp.skin = 0.1 * static_cast<double>(state.range(1));
  PeriodicCell cell(periodic_voronoi_packing(pp), cp);
  // Into contact: 0.1 % of isotropic compression in 2000 steps.
  cell.set_velocity_gradient(-0.001 / (2000 * cell.time_step()) * Eigen::Matrix2d::Identity());
  for (int k = 0; k < 2000; ++k)
    cell.step();
  // Simple shear at I = 2.5e-3: rate = I / (d sqrt(rho / p)), p = 100 kPa.
  const double rate = 2.5e-3 / (cell.mean_diameter() * std::sqrt(2650 / 1e5));
  Eigen::Matrix2d L = Eigen::Matrix2d::Zero();
  L(0, 1) = rate;
  cell.set_velocity_gradient(L);
  const std::int64_t built = cell.rebuilds();
  std::int64_t steps = 0;
  for (auto _ : state) {
    cell.step();
    ++steps;
  }
  state.counters["grains"] = cell.size();
  state.counters["contacts"] = cell.contacts();
  state.counters["rebuilds_per_step"] = static_cast<double>(cell.rebuilds() - built) /
                                        static_cast<double>(std::max<std::int64_t>(1, steps));
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(cell.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PeriodicCellShear)
    ->Args({8, 2})
    ->Args({16, 2})
    ->Args({24, 2})
    ->Args({24, 5})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

} // namespace

BENCHMARK_MAIN();
