#include "silt/core/neighbour_grid.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace silt {

void UniformGrid::build(const std::vector<Vec3>& points, const Vec3& origin, const Vec3& extent,
                        Real searchRadius) {
  const Real cellSize = searchRadius / kReach;
  origin_ = origin;
  cellSize_ = cellSize;
  invCellSize_ = Real(1) / cellSize;
  for (int a = 0; a < 3; ++a) {
    const double cellsOnAxis = std::ceil(double(extent[a]) / double(cellSize));
    if (!(cellsOnAxis < double(1 << 30)))
      throw std::runtime_error("neighbour grid: the domain is " + std::to_string(cellsOnAxis) +
                               " cells of size " + std::to_string(cellSize) +
                               " m long on one axis; shrink the domain or coarsen particleSpacing");
    fullDims_[a] = std::max(1, int(cellsOnAxis));
    offset_[a] = 0;
    dims_[a] = fullDims_[a];
  }
  // The block of cells that holds the points, in one pass.
  const std::size_t count = points.size();
  int lo0 = fullDims_[0] - 1, lo1 = fullDims_[1] - 1, lo2 = fullDims_[2] - 1, hi0 = 0, hi1 = 0, hi2 = 0;
#pragma omp parallel for schedule(static) reduction(min : lo0, lo1, lo2) reduction(max : hi0, hi1, hi2)
  for (std::size_t i = 0; i < count; ++i) {
    const Vec3& x = points[i];
    const int c0 = cellCoordinate(x[0], 0), c1 = cellCoordinate(x[1], 1), c2 = cellCoordinate(x[2], 2);
    lo0 = std::min(lo0, c0), lo1 = std::min(lo1, c1), lo2 = std::min(lo2, c2);
    hi0 = std::max(hi0, c0), hi1 = std::max(hi1, c1), hi2 = std::max(hi2, c2);
  }
  const int lo[3] = {count ? lo0 : 0, count ? lo1 : 0, count ? lo2 : 0};
  const int hi[3] = {count ? hi0 : 0, count ? hi1 : 0, count ? hi2 : 0};
  std::size_t cells = 1;
  for (int a = 0; a < 3; ++a) {
    offset_[a] = lo[a];
    dims_[a] = hi[a] - lo[a] + 1;
    cells *= std::size_t(dims_[a]);
  }
  if (cells > (std::size_t(1) << 28))
    throw std::runtime_error("neighbour grid: the particles span " + std::to_string(cells) +
                             " cells of size " + std::to_string(cellSize) +
                             " m; shrink the domain or coarsen particleSpacing");
  const std::size_t n = points.size();
  cellOfPoint_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = points[i];
    const std::size_t c = (std::size_t(cellCoordinate(x[2], 2)) * dims_[1] + cellCoordinate(x[1], 1)) * dims_[0] +
                          cellCoordinate(x[0], 0);
    cellOfPoint_[i] = std::uint32_t(c);
  }
  // Counting sort; serial because it is a few ms and keeps the order fixed.
  cellStart_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cellStart_[cellOfPoint_[i] + 1];
  for (std::size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
  sortedIndex_.resize(n);
  std::vector<std::uint32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sortedIndex_[fill[cellOfPoint_[i]]++] = std::uint32_t(i);
  sortedPoint_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) sortedPoint_[k] = points[sortedIndex_[k]];
}

namespace {
// Both findNeighbours: with a kernel, the scan keeps each candidate's sorted
// slot, and right after the query's scan a pass over the kept ones (a third
// or less of the candidates, still in cache) computes W and dW/dr / r and
// puts the point's index in the slot. Keeping the squared distance beside
// every candidate instead (a second store per candidate) made the dam break
// bench 3 % slower (docs/performance.md).
void searchNeighbours(const UniformGrid& grid, const std::vector<Vec3>& queries, Real radius,
                      const CubicSplineKernel* kernel, NeighbourLists& lists) {
  const std::size_t n = queries.size();
  const Real radius2 = radius * radius;
  lists.offset.assign(n + 1, 0);
  const int maxThreads = omp_get_max_threads();
  if (int(lists.threadBuffers.size()) < maxThreads) {
    lists.threadBuffers.resize(maxThreads);
    lists.threadValues.resize(maxThreads);
    lists.threadDerivatives.resize(maxThreads);
  }
  lists.threadUsed.assign(maxThreads, 0);
  std::vector<std::size_t> chunkBegin(maxThreads + 1, n);
  int usedThreads = 1;
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
#pragma omp single
    usedThreads = nt;
    const std::size_t begin = n * std::size_t(t) / nt, end = n * std::size_t(t + 1) / nt;
    chunkBegin[t] = begin;
    auto& buffer = lists.threadBuffers[t];
    auto& values = lists.threadValues[t];
    auto& derivatives = lists.threadDerivatives[t];
    if (kernel && values.size() < buffer.size()) values.resize(buffer.size()), derivatives.resize(buffer.size());
    // The buffers keep their size from step to step (growing them zero-fills
    // the new part: 4.5 % of a dam break step when they were cleared each time).
    const std::uint32_t* sortedIndex = grid.sortedIndex();
    const Vec3* sortedPoint = grid.sortedPoint();
    std::size_t used = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3 xi = queries[i];
      const std::size_t before = used;
      grid.forEachCandidateRun(xi, [&](std::uint32_t first, std::uint32_t last) {
        if (buffer.size() < used + (last - first)) {
          buffer.resize(2 * (used + (last - first)) + 1024);
          if (kernel) values.resize(buffer.size()), derivatives.resize(buffer.size());
        }
        std::uint32_t* out = buffer.data() + used;
        std::size_t count = 0;
        // Branch-free compaction: write every candidate, keep those inside.
        if (kernel) {  // the sorted slot for now: the kernel pass below reads its point again
          for (std::uint32_t k = first; k < last; ++k) {
            out[count] = k;
            count += (xi - sortedPoint[k]).squaredNorm() < radius2;
          }
        } else {
          for (std::uint32_t k = first; k < last; ++k) {
            out[count] = sortedIndex[k];
            count += (xi - sortedPoint[k]).squaredNorm() < radius2;
          }
        }
        used += count;
      });
      if (kernel)
        for (std::size_t k = before; k < used; ++k) {
          const std::uint32_t slot = buffer[k];
          const Real r = std::sqrt((xi - sortedPoint[slot]).squaredNorm());
          values[k] = kernel->value(r);
          derivatives[k] = kernel->derivativeOverR(r);
          buffer[k] = sortedIndex[slot];
        }
      lists.offset[i + 1] = std::uint32_t(used - before);
    }
    lists.threadUsed[t] = used;
  }
  for (std::size_t i = 0; i < n; ++i) lists.offset[i + 1] += lists.offset[i];
  lists.index.resize(lists.offset[n]);
  lists.kernelValue.resize(kernel ? lists.offset[n] : 0);
  lists.kernelDerivative.resize(kernel ? lists.offset[n] : 0);
#pragma omp parallel num_threads(usedThreads)
  {
    const int t = omp_get_thread_num();
    if (t < usedThreads) {
      const std::size_t at = lists.offset[chunkBegin[t]], used = lists.threadUsed[t];
      std::copy_n(lists.threadBuffers[t].begin(), used, lists.index.begin() + at);
      if (kernel) {
        std::copy_n(lists.threadValues[t].begin(), used, lists.kernelValue.begin() + at);
        std::copy_n(lists.threadDerivatives[t].begin(), used, lists.kernelDerivative.begin() + at);
      }
    }
  }
}
}  // namespace

void NeighbourLists::requireKernels(const char* who, std::size_t queryCount) const {
  if (!hasKernels())
    throw std::logic_error(std::string(who) +
                           ": the neighbour lists have no kernel values (findNeighbours with a kernel)");
  if (offset.size() != queryCount + 1)
    throw std::logic_error(std::string(who) + ": the neighbour lists are for " +
                           std::to_string(offset.empty() ? 0 : offset.size() - 1) + " queries, not " +
                           std::to_string(queryCount) + " (found before particles were added or removed)");
}

void findNeighbours(const UniformGrid& grid, const std::vector<Vec3>& queries, Real radius, NeighbourLists& lists) {
  searchNeighbours(grid, queries, radius, nullptr, lists);
}

void findNeighbours(const UniformGrid& grid, const std::vector<Vec3>& queries, const CubicSplineKernel& kernel,
                    NeighbourLists& lists) {
  searchNeighbours(grid, queries, kernel.supportRadius(), &kernel, lists);
}

void transposeNeighbours(const NeighbourLists& lists, std::size_t sourceCount, NeighbourLists& transposed) {
  const std::size_t queries = lists.offset.empty() ? 0 : lists.offset.size() - 1;
  transposed.offset.assign(sourceCount + 1, 0);
  for (std::uint32_t j : lists.index) ++transposed.offset[j + 1];
  for (std::size_t j = 0; j < sourceCount; ++j) transposed.offset[j + 1] += transposed.offset[j];
  transposed.index.resize(lists.index.size());
  std::vector<std::uint32_t> fill(transposed.offset.begin(), transposed.offset.end() - 1);
  for (std::size_t i = 0; i < queries; ++i)
    for (std::uint32_t k = lists.begin(i); k < lists.end(i); ++k) transposed.index[fill[lists.index[k]]++] = std::uint32_t(i);
}

namespace {
std::uint64_t spreadBits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

std::vector<std::size_t> mortonOrder(const std::vector<Vec3>& points, const Vec3& origin, Real cellSize) {
  const std::size_t n = points.size();
  std::vector<std::pair<std::uint64_t, std::size_t>> keys(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const double c = std::floor((points[i][a] - origin[a]) / cellSize);
      code |= spreadBits(std::uint64_t(std::clamp(c, 0.0, double(0x1fffff)))) << a;
    }
    keys[i] = {code, i};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = keys[k].second;
  return order;
}

}  // namespace silt
