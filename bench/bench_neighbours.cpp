// Micro benchmarks of the neighbour search (Google Benchmark). Whole-step
// throughput is `silt bench`.
#include <benchmark/benchmark.h>

#include "silt/core/neighbour_grid.h"

using namespace silt;

static void BM_NeighbourSearch(benchmark::State& state) {
  const int side = int(state.range(0));
  const Real dx = Real(0.01);
  std::vector<Vec3> points;
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) points.emplace_back(Vec3(i, j, k) * dx);
  UniformGrid grid;
  NeighbourLists lists;
  for (auto _ : state) {
    grid.build(points, Vec3::Constant(-dx), Vec3::Constant(Real(side + 2) * dx), 2 * dx);
    findNeighbours(grid, points, 2 * dx, lists);
    benchmark::DoNotOptimize(lists.index.data());
  }
  state.SetItemsProcessed(state.iterations() * points.size());
}
BENCHMARK(BM_NeighbourSearch)->Arg(20)->Arg(46)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
