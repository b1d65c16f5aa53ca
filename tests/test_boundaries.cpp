// Nothing passes through a wall: a water ball thrown down and sideways into a
// closed OBJ-mesh box (Akinci single-layer samples) that holds a sphere obstacle.
#include <gtest/gtest.h>

#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

TEST(Boundaries, MeshContainerAndSphereObstacleHoldWater) {
  World w = test::loadWorld("tests/data/mesh_container.json");
  const std::size_t initial = w.particles.size();
  ASSERT_GT(initial, 500u);
  ASSERT_GT(w.boundary.size(), 1000u);
  double worstOutside = -1, worstInside = 1;
  for (int k = 1; k <= 30; ++k) {
    advanceTo(w, 0.02 * k);
    for (const auto& x : w.particles.position) {
      // The cube spans +-0.1 m; its samples sit on the faces.
      worstOutside = std::max(worstOutside, double(x.cwiseAbs().maxCoeff()) - 0.1);
      worstInside = std::min(worstInside, double((x - Vec3(0.05f, -0.1f, 0.f)).norm()) - 0.03);
    }
  }
  EXPECT_EQ(w.particles.size(), initial);
  EXPECT_EQ(w.ledger.removedCount[0], 0u);
  EXPECT_LT(worstOutside, 0.0) << "a particle crossed the mesh wall";
  EXPECT_GT(worstInside, 0.0) << "a particle entered the sphere obstacle";
}
