#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "silt/core/neighbour_grid.h"

using namespace silt;

namespace {
std::vector<Vec3> randomPoints(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 0.3f);
  std::vector<Vec3> points(n);
  for (auto& p : points) p = Vec3(u(rng), u(rng), u(rng));
  return points;
}

void expectBruteForce(const std::vector<Vec3>& points, Real radius, const Vec3& origin = Vec3::Zero(),
                      const Vec3& extent = Vec3::Constant(Real(0.3))) {
  UniformGrid grid;
  grid.build(points, origin, extent, radius);
  NeighbourLists lists;
  findNeighbours(grid, points, radius, lists);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::vector<std::uint32_t> expected;
    for (std::size_t j = 0; j < points.size(); ++j)
      if ((points[i] - points[j]).squaredNorm() < radius * radius) expected.push_back(std::uint32_t(j));
    std::vector<std::uint32_t> found(lists.index.begin() + lists.begin(i), lists.index.begin() + lists.end(i));
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found, expected) << "particle " << i;
    pairs += expected.size();
  }
  EXPECT_EQ(lists.totalPairs(), pairs);
  EXPECT_GT(pairs, points.size() * 5);  // the test covers real neighbourhoods
}
}  // namespace

TEST(NeighbourGrid, EqualsBruteForceOnRandomPoints) { expectBruteForce(randomPoints(3000, 7), Real(0.03)); }

TEST(NeighbourGrid, EqualsBruteForceAfterMortonReorder) {
  std::vector<Vec3> points = randomPoints(3000, 11);
  const std::vector<std::size_t> order = mortonOrder(points, Vec3::Zero(), Real(0.03));
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);  // a permutation
  std::vector<Vec3> reordered(points.size());
  for (std::size_t k = 0; k < order.size(); ++k) reordered[k] = points[order[k]];
  expectBruteForce(reordered, Real(0.03));
}

// The grid keeps only the cells of the points' bounding box: a cloud in a
// corner of a domain 20 times its size, with a point clamped in from
// outside, finds the same neighbours, and in the same order as in a domain
// that fits the cloud.
TEST(NeighbourGrid, ACloudInALargeDomainKeepsOnlyItsCells) {
  std::vector<Vec3> points = randomPoints(3000, 13);
  for (auto& p : points) p += Vec3::Constant(Real(1.0));
  points.push_back(Vec3(Real(6.5), Real(1.1), Real(1.1)));  // beyond the domain's +x face
  expectBruteForce(points, Real(0.03), Vec3::Zero(), Vec3::Constant(Real(6)));
  UniformGrid large, fitted;
  large.build(points, Vec3::Zero(), Vec3::Constant(Real(6)), Real(0.03));
  fitted.build(points, Vec3::Zero(), Vec3(Real(1.3), Real(1.3), Real(1.3)), Real(0.03));
  EXPECT_LT(large.cellCount(), 2000000u);  // the whole domain would be 400^3 = 6.4e7 cells
  NeighbourLists a, b;
  findNeighbours(large, points, Real(0.03), a);
  std::vector<Vec3> inside(points.begin(), points.end() - 1);
  findNeighbours(fitted, inside, Real(0.03), b);
  for (std::size_t i = 0; i < inside.size(); ++i)
    ASSERT_TRUE(std::equal(a.index.begin() + a.begin(i), a.index.begin() + a.end(i), b.index.begin() + b.begin(i),
                           b.index.begin() + b.end(i)))
        << "particle " << i;
}

TEST(NeighbourGrid, PointsOutsideTheGridAreStillFound) {
  std::vector<Vec3> points = {Vec3(-0.05f, 0.1f, 0.1f), Vec3(-0.04f, 0.1f, 0.1f), Vec3(0.005f, 0.1f, 0.1f)};
  UniformGrid grid;
  grid.build(points, Vec3::Zero(), Vec3::Constant(Real(0.3)), Real(0.03));
  NeighbourLists lists;
  findNeighbours(grid, points, Real(0.03), lists);
  EXPECT_EQ(lists.end(0) - lists.begin(0), 2u);
}

TEST(NeighbourGrid, TransposeEqualsTheReverseSearch) {
  const std::vector<Vec3> fluid = randomPoints(2000, 3), walls = randomPoints(800, 5);
  UniformGrid fluidGrid, wallGrid;
  fluidGrid.build(fluid, Vec3::Zero(), Vec3::Constant(Real(0.3)), Real(0.03));
  wallGrid.build(walls, Vec3::Zero(), Vec3::Constant(Real(0.3)), Real(0.03));
  NeighbourLists fluidToWall, wallToFluid, transposed;
  findNeighbours(wallGrid, fluid, Real(0.03), fluidToWall);
  findNeighbours(fluidGrid, walls, Real(0.03), wallToFluid);
  transposeNeighbours(fluidToWall, walls.size(), transposed);
  ASSERT_EQ(transposed.offset, wallToFluid.offset);
  for (std::size_t b = 0; b < walls.size(); ++b) {
    std::vector<std::uint32_t> expected(wallToFluid.index.begin() + wallToFluid.begin(b),
                                        wallToFluid.index.begin() + wallToFluid.end(b));
    std::sort(expected.begin(), expected.end());
    const std::vector<std::uint32_t> got(transposed.index.begin() + transposed.begin(b),
                                         transposed.index.begin() + transposed.end(b));
    ASSERT_EQ(got, expected) << "wall sample " << b;
  }
  EXPECT_GT(transposed.totalPairs(), 1000u);
}

// With a kernel, the lists are the same, and each slot carries W(r_ij) and
// dW/dr / r at the pair's distance (to float rounding of r), with 1, 2 and 3
// threads alike; lists found without one carry none.
TEST(NeighbourGrid, KernelPerSlotIsTheKernelAtThePairsDistance) {
  const std::vector<Vec3> points = randomPoints(3000, 17);
  const CubicSplineKernel kernel(Real(0.03));
  UniformGrid grid;
  grid.build(points, Vec3::Zero(), Vec3::Constant(Real(0.3)), kernel.supportRadius());
  NeighbourLists plain, withKernel;
  findNeighbours(grid, points, kernel.supportRadius(), plain);
  EXPECT_FALSE(plain.hasKernels());
  EXPECT_THROW(plain.requireKernels("test", points.size()), std::logic_error);
  std::vector<NeighbourLists> byThreads(3);
  for (int threads = 1; threads <= 3; ++threads) {
    omp_set_num_threads(threads);
    findNeighbours(grid, points, kernel, byThreads[threads - 1]);
  }
  omp_set_num_threads(omp_get_num_procs());
  withKernel = byThreads[0];
  ASSERT_TRUE(withKernel.hasKernels());
  ASSERT_EQ(withKernel.index, plain.index);
  ASSERT_EQ(withKernel.offset, plain.offset);
  for (int t = 1; t < 3; ++t) {
    EXPECT_EQ(byThreads[t].index, withKernel.index);
    EXPECT_EQ(byThreads[t].kernelValue, withKernel.kernelValue);
    EXPECT_EQ(byThreads[t].kernelDerivative, withKernel.kernelDerivative);
  }
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::uint32_t k = withKernel.begin(i); k < withKernel.end(i); ++k) {
      const Real r = (points[i] - points[withKernel.index[k]]).norm();
      ASSERT_NEAR(withKernel.kernelValue[k], kernel.value(r), 1e-5 * kernel.valueAtZero());
      ASSERT_NEAR(withKernel.kernelDerivative[k], kernel.derivativeOverR(r),
                  1e-5 * std::abs(kernel.derivativeOverR(Real(0.25) * kernel.supportRadius())));
    }
  EXPECT_GT(withKernel.totalPairs(), points.size() * 5);
  EXPECT_NO_THROW(withKernel.requireKernels("test", points.size()));
  EXPECT_THROW(withKernel.requireKernels("test", points.size() + 1), std::logic_error);

  // Lists reused for fewer queries, then for bare lists, then again with the
  // kernel (the thread buffers keep their size between searches) are the
  // lists found afresh.
  const std::vector<Vec3> fewer(points.begin(), points.begin() + 1000);
  NeighbourLists reused = byThreads[1], fresh;
  findNeighbours(grid, fewer, kernel, reused);
  findNeighbours(grid, fewer, kernel, fresh);
  EXPECT_EQ(reused.offset, fresh.offset);
  EXPECT_EQ(reused.index, fresh.index);
  EXPECT_EQ(reused.kernelValue, fresh.kernelValue);
  EXPECT_EQ(reused.kernelDerivative, fresh.kernelDerivative);
  findNeighbours(grid, points, kernel.supportRadius(), reused);
  EXPECT_EQ(reused.index, plain.index);
  EXPECT_FALSE(reused.hasKernels());
  findNeighbours(grid, points, kernel, reused);
  EXPECT_EQ(reused.index, withKernel.index);
  EXPECT_EQ(reused.kernelValue, withKernel.kernelValue);
  EXPECT_EQ(reused.kernelDerivative, withKernel.kernelDerivative);
}
