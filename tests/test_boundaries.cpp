// Nothing passes through a wall: a water ball thrown down and sideways into a
// closed OBJ-mesh box (Akinci single-layer samples) that holds a sphere obstacle.
#include <gtest/gtest.h>

#include "silt/boundary/stickiness.h"
#include "silt/porous/darcy.h"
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

// CBP05 stickiness, saturation-guided (physics.md sec. 3.2 pitfall): a damp
// sand particle one spacing above a sticky plane, at zero gravity, is pulled
// towards it by about dt a_max (the profile's peak, d = d_stick / 2); dry and
// fully saturated sand are not (c(S) = 0 there).
TEST(Stickiness, DampSandIsPulledTowardsTheWallDryAndMudAreNot) {
  auto pull = [](double saturation) {
    World w = test::loadWorld("tests/data/sticky.json", {"bodies.0.saturation=" + std::to_string(saturation)});
    ParticleStore& ps = w.particles;
    EXPECT_EQ(ps.size(), 1u);
    updateMaterialLaws(ps, w.materials, w.params.waterDensity, w.params.bulkVolume);
    findNeighbours(w.boundary.grid, ps.position, w.params.supportRadius, w.boundaryNeighbours);
    const Real dt = Real(1e-3);
    applyStickiness(ps, w.boundary, w.boundaryNeighbours, w.kernel, w.materials, w.params.supportRadius, dt);
    return ps.velocity[0];
  };
  const Real dt = Real(1e-3), peak = 20;
  const Vec3 damp = pull(0.4);
  EXPECT_LT(damp[1], 0) << "towards the wall";
  EXPECT_NEAR(damp.norm(), dt * peak, 0.1 * dt * peak);
  EXPECT_LT(std::abs(damp[0]) + std::abs(damp[2]), 0.05 * dt * peak);
  EXPECT_NEAR(pull(0.2).norm(), 0.5 * dt * peak, 0.1 * dt * peak) << "c(S)/c_wet = 1/2 halfway to S'";
  EXPECT_EQ(pull(0.0).norm(), 0) << "dry sand does not stick";
  EXPECT_EQ(pull(1.0).norm(), 0) << "mud does not stick";
}
