// Nothing passes through a wall: a water ball thrown down and sideways into a
// closed OBJ-mesh box (Akinci single-layer samples) that holds a sphere obstacle.
#include <gtest/gtest.h>

#include "silt/boundary/stickiness.h"
#include "silt/boundary/wall_guard.h"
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

// CBP05 stickiness, saturation-guided (docs/model.md): a damp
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

// Issue 5: a particle passing through a wall is caught, and only that. The
// box container [-0.1, 0.1]^3 with its top open has two sample layers outside
// each closed face, so its far side is 2 dx = 0.02 m past the face.
TEST(WallGuards, BoxContainerCatchesOnlyAStepThroughAClosedFace) {
  const Scene scene = loadScene(test::sourcePath("tests/data/escape.json"));
  const WallGuards guards = buildWallGuards(scene, {}, 0.01, 0.024);
  auto escapes = [&](Vec3 from, Vec3 to) {
    return findWallEscape(guards, {to}, {to - from}, Real(1)).has_value();  // dt = 1: velocity = step
  };
  EXPECT_TRUE(escapes({0.095f, 0, 0}, {0.125f, 0, 0})) << "out through +x";
  EXPECT_TRUE(escapes({0, -0.095f, 0}, {0, -0.13f, 0.05f})) << "out through the floor";
  EXPECT_TRUE(escapes({0.095f, -0.095f, 0}, {0.125f, -0.125f, 0})) << "out through a corner";
  EXPECT_FALSE(escapes({0.095f, 0, 0}, {0.115f, 0, 0})) << "into the wall's layers, not through";
  EXPECT_FALSE(escapes({0.125f, 0, 0}, {0.095f, 0, 0})) << "back in";
  EXPECT_FALSE(escapes({0.2f, 0, 0}, {0.13f, 0, 0})) << "towards the wall from outside";
  EXPECT_FALSE(escapes({0, 0.095f, 0}, {0, 0.2f, 0})) << "out through the open top";
  EXPECT_FALSE(escapes({0.095f, 0.105f, 0}, {0.125f, 0.105f, 0})) << "over the rim";
  EXPECT_FALSE(escapes({0.115f, 0.09f, 0}, {0.125f, 0.088f, 0})) << "dropped onto the rim and off its far side";
  EXPECT_TRUE(escapes({0.115f, 0.075f, 0}, {0.125f, 0.073f, 0})) << "through the wall, 2.5 dx under the rim";
  EXPECT_FALSE(escapes({0, 0, 0}, {0.05f, 0.05f, 0.05f})) << "inside";

  // The lowest index is reported, with the face.
  std::vector<Vec3> to = {{0, 0, 0}, {0, -0.125f, 0}, {0, 0, 0}, {0.125f, 0, 0}};
  std::vector<Vec3> step = {{0, 0, 0}, {0, -0.03f, 0}, {0, 0, 0}, {0.03f, 0, 0}};
  const auto e = findWallEscape(guards, to, step, Real(1));
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->particle, 1u);
  EXPECT_EQ(e->boundary, 0);
  EXPECT_EQ(e->face, 2);  // -y
  EXPECT_NEAR(e->crossing.y(), -0.12, 1e-6);
}

// A closed mesh holds fluid on the side its initial particles are: the cube of
// mesh_container.json (+-0.1 m) is a container for its water ball, and an
// obstacle in a scene that starts with no particle near it.
TEST(WallGuards, ClosedMeshIsAContainerOrAnObstacleByWhereTheFluidStarts) {
  const Scene scene = loadScene(test::sourcePath("tests/data/mesh_container.json"));
  const std::vector<Vec3> ball = {{0, 0, 0}, {0.01f, 0, 0}, {0, 0.01f, 0}};
  const WallGuards container = buildWallGuards(scene, ball, 0.008, 0.02);
  const WallGuards obstacle = buildWallGuards(scene, {}, 0.008, 0.02);
  auto escapes = [](const WallGuards& g, Vec3 from, Vec3 to) {
    return findWallEscape(g, {to}, {to - from}, Real(1)).has_value();
  };
  // The mesh's far side is 1.5 dx = 0.012 m past its faces.
  const Vec3 in(0.095f, 0.02f, 0.01f), out(0.115f, 0.02f, 0.01f), deepIn(0.08f, 0.02f, 0.01f);
  EXPECT_TRUE(escapes(container, in, out));
  EXPECT_FALSE(escapes(container, out, in));
  EXPECT_FALSE(escapes(container, in, {0.105f, 0.02f, 0.01f})) << "within the layer";
  EXPECT_TRUE(escapes(obstacle, out, deepIn));
  EXPECT_FALSE(escapes(obstacle, in, out));
  // The sphere obstacle of that scene (centre (0.05, -0.1, 0), r = 0.03): entering it is caught.
  EXPECT_TRUE(escapes(container, {0.05f, -0.06f, 0}, {0.05f, -0.09f, 0}));  // guard at r - 1.5 dx = 0.018
  EXPECT_FALSE(escapes(container, {0.05f, -0.06f, 0}, {0.05f, -0.075f, 0}));
}
