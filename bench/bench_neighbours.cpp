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

// The search a step runs: a lattice jittered by up to range(1) tenths of dx
// (water at rest is jittered), with the kernel's value and derivative per slot.
static void BM_NeighbourSearchWithKernel(benchmark::State& state) {
  const int side = int(state.range(0));
  const Real dx = Real(0.01), amplitude = Real(state.range(1)) / Real(10);
  std::vector<Vec3> points;
  std::uint32_t seed = 12345;
  auto jitter = [&]() {
    seed = seed * 1664525u + 1013904223u;
    return (Real(seed >> 8) / Real(1 << 24) - Real(0.5)) * 2 * amplitude * dx;
  };
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        const Real x = Real(i) * dx + jitter(), y = Real(j) * dx + jitter(), z = Real(k) * dx + jitter();
        points.emplace_back(x, y, z);
      }
  const CubicSplineKernel kernel(2 * dx);
  UniformGrid grid;
  NeighbourLists lists;
  // One search first, as the steps before have run: the memory is mapped.
  grid.build(points, Vec3::Constant(-dx), Vec3::Constant(Real(side + 2) * dx), kernel.supportRadius());
  findNeighbours(grid, points, kernel, lists);
  for (auto _ : state) {
    grid.build(points, Vec3::Constant(-dx), Vec3::Constant(Real(side + 2) * dx), kernel.supportRadius());
    findNeighbours(grid, points, kernel, lists);
    benchmark::DoNotOptimize(lists.kernelDerivative.data());
  }
  state.SetItemsProcessed(state.iterations() * points.size());
  state.counters["pairs per point"] = double(lists.totalPairs()) / double(points.size());
}
BENCHMARK(BM_NeighbourSearchWithKernel)->Args({46, 0})->Args({46, 1})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
