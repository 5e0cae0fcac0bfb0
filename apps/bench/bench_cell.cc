// bench_cell: one evaluation of a periodic cell material point (coupling::CellMaterialPoint,
// docs/method.md section 6.7) of the default specimen's kind of grains, consolidated to p and
// committed on the biaxial path at gamma22 = -0.5 % (gamma11 = +0.25 %), asked a further load
// step of gamma22 = -5e-4: the answer and its tangent, as FE2 asks it in a load step's first
// Newton iteration.
//   OMP_NUM_THREADS=1 bench_cell [--benchmark_filter=...]
// (Eigen's products use OpenMP: one thread, as under fe2_biaxial's points loop.)
// Arguments: the solver (0 dynamic with the finite-difference tangent, 1 dynamic without a
// tangent, 2 static with the condensed tangent) and the cell's width in grains (6: 36 grains,
// 8: 80 grains).
#include "allocator.h"

#include <benchmark/benchmark.h>
#include <cosmic/coupling/cell_material_point.h>
#include <map>
#include <memory>

using namespace cosmic;

namespace {

const micro::PeriodicCell& consolidated(int width) {
  static std::map<int, std::unique_ptr<micro::PeriodicCell>> cells;
  auto& c = cells[width];
  if (!c) {
    const micro::BiaxialParameters bp;
    c = std::make_unique<micro::PeriodicCell>(coupling::cell_of_specimen_kind(bp, width, 11));
    coupling::CellConsolidation control;
    control.pressure = bp.pressure;
    coupling::consolidate_cell(*c, control);
  }
  return *c;
}

coupling::CosseratKinematics biaxial(double eps22) {
  coupling::CosseratKinematics k;
  k.strain(0, 0) = -0.5 * eps22;
  k.strain(1, 1) = eps22;
  return k;
}

void BM_CellEvaluation(benchmark::State& state) {
  coupling::CellMaterialParameters p;
  p.pressure = micro::BiaxialParameters().pressure;
  const int solver = static_cast<int>(state.range(0));
  p.solver = solver == 2 ? coupling::CellSolver::static_equilibrium : coupling::CellSolver::dynamic;
  const bool tangent = solver != 1;
  coupling::CellMaterialPoint point(consolidated(static_cast<int>(state.range(1))), p);
  point.apply(biaxial(-5e-3), false);
  point.commit();
  const coupling::CosseratKinematics k = biaxial(-5.5e-3);
  long steps = 0, iterations = 0;
  for (auto _ : state) {
    const auto r = point.apply(k, tangent);
    benchmark::DoNotOptimize(r.stress);
    steps += r.steps;
    iterations += r.newton_iterations;
  }
  state.counters["grains"] = point.committed_cell().size();
  state.counters["dem_steps"] = static_cast<double>(steps) / state.iterations();
  state.counters["newton_its"] = static_cast<double>(iterations) / state.iterations();
}

} // namespace

BENCHMARK(BM_CellEvaluation)
    ->ArgsProduct({{0, 1, 2}, {6, 8}})
    ->ArgNames({"solver", "width"})
    ->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  cosmic::apps::keep_freed_memory(); // as fe2_biaxial
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
