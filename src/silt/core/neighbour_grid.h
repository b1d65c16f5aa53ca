#pragma once
// Uniform grid built by a counting sort, and compressed neighbour lists
// shared by every stage of a step. Cells are half the search radius wide and
// a query scans 5 x 5 x 5 of them: 42 % fewer candidates than 3 x 3 x 3 cells
// of the full radius (docs/performance.md).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "silt/core/kernel.h"
#include "silt/core/types.h"

namespace silt {

class UniformGrid {
 public:
  // Sorts the points into cells of a box [origin, origin + extent), half the
  // search radius wide. Points outside are clamped into the border cells.
  // Only the cells of the points' bounding box are kept (whole cells of the
  // box's grid, so every point falls in the same cell and every scan visits
  // the same cells in the same order as in the whole box): a splash in a
  // large domain costs the cells it spans, not the domain's.
  void build(const std::vector<Vec3>& points, const Vec3& origin, const Vec3& extent, Real searchRadius);

  // Calls f(j, x_j) for every point j in the cells around x (a superset of
  // the points within the search radius of x), in a fixed order. Positions
  // are read from a cell-ordered copy, so the scan streams through memory.
  template <typename F>
  void forEachCandidate(const Vec3& x, F&& f) const {
    forEachCandidateRun(x, [&](std::uint32_t begin, std::uint32_t end) {
      for (std::uint32_t k = begin; k < end; ++k)
        f(sortedIndex_[k], Vec3(sortedCoordinate_[0][k], sortedCoordinate_[1][k], sortedCoordinate_[2][k]));
    });
  }

  // Calls f(begin, end) for each run of contiguous cells around x; the
  // points of a run are sortedIndex()[k] at sortedCoordinate(axis)[k] for k
  // in [begin, end).
  template <typename F>
  void forEachCandidateRun(const Vec3& x, F&& f) const {
    const int cx = cellCoordinate(x[0], 0), cy = cellCoordinate(x[1], 1), cz = cellCoordinate(x[2], 2);
    const int z0 = std::max(cz - kReach, 0), z1 = std::min(cz + kReach, dims_[2] - 1);
    const int y0 = std::max(cy - kReach, 0), y1 = std::min(cy + kReach, dims_[1] - 1);
    const int x0 = std::max(cx - kReach, 0), x1 = std::min(cx + kReach, dims_[0] - 1);
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y) {
        const std::size_t row = (std::size_t(z) * dims_[1] + y) * dims_[0];
        f(cellStart_[row + x0], cellStart_[row + x1 + 1]);
      }
  }
  const std::uint32_t* sortedIndex() const { return sortedIndex_.data(); }
  // The points by coordinate (x, y, z arrays in cell order), each padded
  // with kScanBlock zeros past the last point, so that a scan may read a whole
  // block past the end of a run.
  const Real* sortedCoordinate(int axis) const { return sortedCoordinate_[axis].data(); }
  static constexpr int kScanBlock = 8;

  std::size_t cellCount() const { return cellStart_.empty() ? 0 : cellStart_.size() - 1; }
  Real cellSize() const { return cellSize_; }
  static constexpr int kReach = 2;  // cells scanned on each side

  // The cell of a coordinate in the whole box's grid, less the kept block's
  // offset, clamped into the block.
  int cellCoordinate(Real value, int axis) const {
    int c = int((value - origin_[axis]) * invCellSize_);
    c = (c < 0 ? 0 : (c >= fullDims_[axis] ? fullDims_[axis] - 1 : c)) - offset_[axis];
    return c < 0 ? 0 : (c >= dims_[axis] ? dims_[axis] - 1 : c);
  }

 private:
  Vec3 origin_ = Vec3::Zero();  // the whole box's
  int fullDims_[3] = {1, 1, 1};  // the whole box's cells per axis
  int offset_[3] = {0, 0, 0};    // the kept block's first cell in the whole box's grid
  Real cellSize_ = 1, invCellSize_ = 1;
  int dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> cellStart_;   // size cells + 1
  std::vector<std::uint32_t> sortedIndex_;  // point indices sorted by cell
  std::vector<std::uint32_t> cellOfPoint_;
  std::vector<std::uint32_t> cellFill_;  // the counting sort's next slot per cell
  std::vector<Real> sortedCoordinate_[3];  // the points in cell order, by axis
};

// Neighbour lists in compressed-row form: the neighbours of query i are
// index[offset[i] .. offset[i+1]), in the grid's fixed order.
struct NeighbourLists {
  std::vector<std::uint32_t> offset;
  std::vector<std::uint32_t> index;
  // With a kernel given to findNeighbours, per slot k: W(r_ij) and
  // dW/dr / r (so that grad_i W_ij = kernelDerivative[k] (x_i - x_j)), at the
  // positions the lists were built from. Every pair loop of a step reads
  // them instead of recomputing the distance and the kernel (the positions
  // do not change until the step's last stages). Empty otherwise.
  std::vector<Real> kernelValue;
  std::vector<Real> kernelDerivative;
  std::vector<std::vector<std::uint32_t>> threadBuffers;  // reused between steps
  std::vector<std::vector<Real>> threadValues, threadDerivatives, threadSquaredDistances;
  std::vector<std::size_t> threadUsed;  // the slots of each thread's buffers in use

  std::uint32_t begin(std::size_t i) const { return offset[i]; }
  std::uint32_t end(std::size_t i) const { return offset[i + 1]; }
  std::size_t totalPairs() const { return index.size(); }
  bool hasKernels() const { return kernelValue.size() == index.size() && kernelDerivative.size() == index.size(); }
  // For the pair loops that read the kernels: lists found without a kernel,
  // or for another number of queries (particles added or removed since), are a
  // caller's error. The lists hold until the positions move: a stage that
  // runs after the step's integration must search again.
  void requireKernels(const char* who, std::size_t queryCount) const;
};

// For each query point, the indices of the grid's points within radius (a
// point itself included when the queries are the grid's points). Parallel
// over queries; the result does not depend on the thread count.
void findNeighbours(const UniformGrid& grid, const std::vector<Vec3>& queries, Real radius, NeighbourLists& lists);

// The same within the kernel's support radius, with the kernel's value and
// derivative per slot (NeighbourLists::kernelValue, kernelDerivative).
void findNeighbours(const UniformGrid& grid, const std::vector<Vec3>& queries, const CubicSplineKernel& kernel,
                    NeighbourLists& lists);

// The transpose of lists whose entries index `sourceCount` points: for each
// source, the queries that listed it, in increasing query order. Exact and
// deterministic; cheaper than a second grid search when the lists are sparse.
void transposeNeighbours(const NeighbourLists& lists, std::size_t sourceCount, NeighbourLists& transposed);

// A permutation that orders points along a Morton (Z-order) curve of grid
// cells, for cache locality; ties keep the current order.
std::vector<std::size_t> mortonOrder(const std::vector<Vec3>& points, const Vec3& origin, Real cellSize);

}  // namespace silt
