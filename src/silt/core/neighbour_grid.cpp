#include "silt/core/neighbour_grid.h"

#include <omp.h>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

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
  // The fill pointers in a member, so that no step allocates them afresh
  // (a vector of cells freshly mapped each step page-faults in every page).
  cellFill_.assign(cellStart_.begin(), cellStart_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sortedIndex_[cellFill_[cellOfPoint_[i]]++] = std::uint32_t(i);
  for (auto& coordinate : sortedCoordinate_) coordinate.assign(n + kScanBlock, Real(0));
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& x = points[sortedIndex_[k]];
    for (int a = 0; a < 3; ++a) sortedCoordinate_[a][k] = x[a];
  }
}

namespace {
// The scan's block in AVX-512VL intrinsics where the build targets it
// (-march=native on a CPU that has it, and Real is float); elsewhere the
// portable loop below, which the compiler vectorises but compacts slot by slot.
#if defined(__AVX512F__) && defined(__AVX512VL__) && !defined(SILT_USE_DOUBLE)
#define SILT_SCAN_AVX512 1
#else
#define SILT_SCAN_AVX512 0
#endif

// Both findNeighbours: the scan keeps each kept candidate's sorted slot and
// its squared distance, block by block (below); right after the query's scan,
// with a kernel, a pass over the kept ones (a third or less of the
// candidates, still in cache) computes W and dW/dr / r from those distances;
// then each slot gets its point's index (docs/performance.md, "The scan in
// blocks of eight").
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
    lists.threadSquaredDistances.resize(maxThreads);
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
    auto& squaredDistances = lists.threadSquaredDistances[t];
    if (squaredDistances.size() < buffer.size()) squaredDistances.resize(buffer.size());
    // The buffers keep their size from step to step (growing them zero-fills
    // the new part: 4.5 % of a dam break step when they were cleared each time).
    const std::uint32_t* sortedIndex = grid.sortedIndex();
    const Real *sortedX = grid.sortedCoordinate(0), *sortedY = grid.sortedCoordinate(1),
               *sortedZ = grid.sortedCoordinate(2);
    constexpr std::uint32_t kBlock = UniformGrid::kScanBlock;
    std::size_t used = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3 xi = queries[i];
      const Real qx = xi[0], qy = xi[1], qz = xi[2];
#if SILT_SCAN_AVX512
      const __m256 vqx = _mm256_set1_ps(qx), vqy = _mm256_set1_ps(qy), vqz = _mm256_set1_ps(qz);
      const __m256 vradius2 = _mm256_set1_ps(radius2);
#endif
      const std::size_t before = used;
      grid.forEachCandidateRun(xi, [&](std::uint32_t first, std::uint32_t last) {
        if (buffer.size() < used + (last - first) + kBlock) {
          buffer.resize(2 * (used + (last - first) + kBlock) + 1024);
          if (kernel) values.resize(buffer.size()), derivatives.resize(buffer.size());
          squaredDistances.resize(buffer.size());
        }
        std::uint32_t* out = buffer.data() + used;
        Real* outDistance2 = squaredDistances.data() + used;
        std::size_t count = 0;
        // Whole blocks of kBlock candidates from the coordinate arrays, the
        // slots past the run masked off: a loop the compiler vectorises, with
        // a trip count (one block for most runs of 5 cells) the branch
        // predictor foresees, where a loop over the run's own length
        // mispredicted its exit once per run. Then a branch-free compaction
        // of the kept slots and their squared distances, in order (the kernel
        // pass below reads the distances).
#if SILT_SCAN_AVX512
        // AVX-512VL: the block's squared distances, the mask of the kept
        // ones, and both compressed into place with one instruction each.
        const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        for (std::uint32_t k0 = first; k0 < last; k0 += kBlock) {
          const __m256 dx = _mm256_sub_ps(vqx, _mm256_loadu_ps(sortedX + k0));
          const __m256 dy = _mm256_sub_ps(vqy, _mm256_loadu_ps(sortedY + k0));
          const __m256 dz = _mm256_sub_ps(vqz, _mm256_loadu_ps(sortedZ + k0));
          // The association and fusing of Eigen's squaredNorm as GCC compiles
          // it here, x^2 + (z^2 + y^2): the same bits as the scalar search.
          const __m256 d2 = _mm256_fmadd_ps(dx, dx, _mm256_fmadd_ps(dz, dz, _mm256_mul_ps(dy, dy)));
          const std::uint32_t remaining = last - k0;
          const __mmask8 inRun = remaining >= kBlock ? __mmask8(0xff) : __mmask8((1u << remaining) - 1);
          const __mmask8 keep = _mm256_mask_cmp_ps_mask(inRun, d2, vradius2, _CMP_LT_OQ);
          const __m256i slots = _mm256_add_epi32(_mm256_set1_epi32(int(k0)), lanes);
          _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + count), _mm256_maskz_compress_epi32(keep, slots));
          _mm256_storeu_ps(outDistance2 + count, _mm256_maskz_compress_ps(keep, d2));
          count += std::size_t(__builtin_popcount(keep));
        }
#else
        for (std::uint32_t k0 = first; k0 < last; k0 += kBlock) {
          const Real *bx = sortedX + k0, *by = sortedY + k0, *bz = sortedZ + k0;
          const int remaining = int(last - k0);
          int keep[kBlock];
          Real distance2[kBlock];
#pragma omp simd
          for (int j = 0; j < int(kBlock); ++j) {
            const Real dx = qx - bx[j], dy = qy - by[j], dz = qz - bz[j];
            distance2[j] = dx * dx + (dz * dz + dy * dy);  // Eigen's squaredNorm's association
            keep[j] = int(distance2[j] < radius2) & int(j < remaining);
          }
          for (int j = 0; j < kBlock; ++j) {
            out[count] = k0 + std::uint32_t(j);
            outDistance2[count] = distance2[j];
            count += std::size_t(keep[j]);
          }
        }
#endif
        used += count;
      });
      if (kernel) {
        // In whole blocks too (the buffers have kBlock slots to spare past
        // `used`), so that every slot takes the same vector path wherever
        // its thread's chunk puts it: a loop with a scalar head or tail could
        // round some slots differently, and the lists would depend on the
        // thread count. The square root is the IEEE one (std::sqrt's errno
        // keeps a loop scalar; Eigen's packet sqrt for float is an
        // approximation under its default EIGEN_FAST_MATH). With AVX-512 the
        // lists are bit for bit those of the scalar search (frames of a tank
        // and of both sand models' columns compared byte for byte).
        Real* r = squaredDistances.data();
        Real* w = values.data();
        Real* dw = derivatives.data();
        for (std::size_t k = before; k < used; k += kBlock) {
#if SILT_SCAN_AVX512
          _mm256_storeu_ps(r + k, _mm256_sqrt_ps(_mm256_loadu_ps(r + k)));  // IEEE, as std::sqrt
#else
          Eigen::Map<Eigen::Array<Real, kBlock, 1>> distance(r + k);
          distance = distance.sqrt();
#endif
#pragma omp simd
          for (int j = 0; j < int(kBlock); ++j) kernel->valueAndDerivativeOverR(r[k + j], w[k + j], dw[k + j]);
        }
      }
      for (std::size_t k = before; k < used; ++k) buffer[k] = sortedIndex[buffer[k]];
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
