// Issue 4: surfaces, grains and renders.
#include <gtest/gtest.h>

#include <openvdb/openvdb.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "silt/boundary/mesh.h"
#include "silt/io/frame.h"
#include "silt/io/frame_reader.h"
#include "silt/render/image.h"
#include "silt/render/povray.h"
#include "silt/render/preview.h"
#include "silt/scene/fill.h"
#include "silt/surface/grains.h"
#include "silt/surface/surfaces.h"
#include "test_support.h"

using namespace silt;
namespace fs = std::filesystem;

namespace {

// A frame of particles of one material, with a saturation column and ids.
Frame frameOf(const std::vector<Vec3d>& points, int material, float saturation, std::int32_t firstId = 0) {
  Frame f;
  f.count = points.size();
  FrameAttribute id{"id", 1, FrameAttribute::Type::Int32, {}, {}};
  FrameAttribute mat{"material", 1, FrameAttribute::Type::Int32, {}, {}};
  FrameAttribute sat{"saturation", 1, FrameAttribute::Type::Float32, {}, {}};
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int a = 0; a < 3; ++a) f.position.push_back(float(points[i][a]));
    id.ints.push_back(firstId + std::int32_t(i));
    mat.ints.push_back(material);
    sat.floats.push_back(saturation);
  }
  f.attributes = {id, mat, sat};
  return f;
}

using test::freshDir;
using test::readBytes;

}  // namespace

// A lattice sphere of radius R = 10 dx meshes to one closed surface that
// encloses the sphere's volume 4/3 pi R^3 within 5 % (issue 4's gate); the
// sand mesh carries the particles' saturation on its vertices.
TEST(Surfaces, SphereOfParticlesMeshesClosedWithinFivePercentOfItsVolume) {
  const double dx = 0.005, radius = 0.05;
  const std::vector<Vec3d> ball = fillSphere(Vec3d(0.1, 0.2, 0.3), radius, dx);
  const double sphereVolume = 4.0 / 3.0 * kPi * radius * radius * radius;
  const Surfaces water = buildSurfaces(frameOf(ball, 0, 0), {false, true}, 0, {dx, 0, OutputSpec{}.surfaceSmoothing});
  ASSERT_GT(water.water.triangles.size(), 1000u);
  EXPECT_TRUE(water.water.isClosed());
  EXPECT_NEAR(water.water.volume() / sphereVolume, 1.0, 0.05);
  EXPECT_TRUE(water.sand.triangles.empty());

  const Surfaces sand = buildSurfaces(frameOf(ball, 1, 0.3f), {false, true}, 0, {dx, 0, OutputSpec{}.surfaceSmoothing});
  EXPECT_TRUE(sand.sand.isClosed());
  EXPECT_NEAR(sand.sand.volume() / sphereVolume, 1.0, 0.05);
  ASSERT_EQ(sand.sand.saturation.size(), sand.sand.vertices.size());
  for (float s : sand.sand.saturation) ASSERT_NEAR(s, 0.3f, 1e-5f);
  // A finer voxel gives the same volume (the surface does not depend on the mesher's resolution).
  const Surfaces fine = buildSurfaces(frameOf(ball, 0, 0), {false, true}, 0, {dx, dx / 4, OutputSpec{}.surfaceSmoothing});
  EXPECT_NEAR(fine.water.volume() / sphereVolume, 1.0, 0.05);
}

// The grains of a particle depend on its id only: the same offsets when the
// particle has moved and the frame lists the particles in another order, and
// the same file from two separate runs of one scene.
TEST(Grains, OffsetsAreFixedByIdAcrossFramesAndRuns) {
  const double dx = 0.01;
  std::vector<Vec3d> points = {{0, 0, 0}, {0.01, 0, 0}, {0.02, 0, 0}};
  const Frame first = frameOf(points, 0, 0.1f, 7);
  // Next frame: moved by (1, 2, 3) cm and listed backwards.
  Frame moved = frameOf({points[2] + Vec3d(0.01, 0.02, 0.03), points[1] + Vec3d(0.01, 0.02, 0.03),
                         points[0] + Vec3d(0.01, 0.02, 0.03)}, 0, 0.9f, 0);
  moved.attributes[0].ints = {9, 8, 7};
  const Grains a = makeGrains(first, {true}, dx, 10), b = makeGrains(moved, {true}, dx, 10);
  ASSERT_EQ(a.size(), 30u);
  ASSERT_EQ(b.size(), 30u);
  for (int particle = 0; particle < 3; ++particle)
    for (int k = 0; k < 10; ++k) {
      const std::size_t ia = 10 * particle + k, ib = 10 * (2 - particle) + k;
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(b.position[ib][c] - a.position[ia][c], c == 0 ? 0.01 : c == 1 ? 0.02 : 0.03, 1e-6);
      EXPECT_EQ(a.radius[ia], b.radius[ib]);
    }
  // Grains stay within the particle's own volume and are not all alike.
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Vec3d centre = points[k / 10];
    const Vec3d g(a.position[k][0], a.position[k][1], a.position[k][2]);
    EXPECT_LE((g - centre).norm(), 0.62 * dx + 1e-6);
  }
  EXPECT_NE(a.position[0], a.position[1]);
  // Wet grains are darker than dry ones.
  EXPECT_LT(int(b.colour[0][0]), int(a.colour[0][0]));

  // Two runs, then `silt surface`: identical grain files.
  std::string grains[2];
  for (int run = 0; run < 2; ++run) {
    const fs::path dir = freshDir("grains" + std::to_string(run));
    ASSERT_EQ(test::runSilt("run " + test::sourcePath("tests/data/preview_block.json") + " -q --no-preview -o " +
                            dir.string()).exitCode, 0);
    const test::CommandResult r = test::runSilt("surface " + dir.string() + " -q --frames 0");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    grains[run] = readBytes(dir / "grains_000000.ply");
  }
  EXPECT_GT(grains[0].size(), 1000u * 10 * 27);  // 1000 sand particles x 10 grains x 27 bytes
  EXPECT_EQ(grains[0], grains[1]);
}

// `silt run` ends with preview.png: with the scene's camera looking at a sand
// block and a water block side by side, the block's pixels are sand-coloured,
// the water's blue and the corners the background.
TEST(Preview, SandPixelsWhereTheSandIsAndBackgroundElsewhere) {
  const fs::path dir = freshDir("preview");
  const test::CommandResult r =
      test::runSilt("run " + test::sourcePath("tests/data/preview_block.json") + " -q -o " + dir.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Image image = readPng((dir / "preview.png").string());
  ASSERT_EQ(image.width, 640);
  ASSERT_EQ(image.height, 480);
  // Camera at z = 0.6 looking down -z, fov 40: focal 659 px. The block (x, y within 5 cm of the
  // view axis, front face at 0.55 m) covers pixels 320 +- 60, 240 +- 60; the water block x in [0.12, 0.18].
  int sand = 0, blue = 0;
  for (int y = 200; y < 280; ++y)
    for (int x = 280; x < 360; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      if (p[0] > p[1] && p[1] > p[2] && p[0] - p[2] > 15) ++sand;  // tan, lit or in shade; the sky is bluish
    }
  for (int y = 230; y < 280; ++y)
    for (int x = 470; x < 520; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      if (p[2] > p[0] + 40) ++blue;
    }
  EXPECT_GT(sand, 0.95 * 80 * 80) << "sand-coloured pixels in the block";
  EXPECT_GT(blue, 0.9 * 50 * 50) << "blue pixels on the water";
  for (const auto& [x, y] : {std::pair{5, 5}, std::pair{634, 5}, std::pair{5, 474}, std::pair{634, 474}, std::pair{320, 60}}) {
    const std::array<std::uint8_t, 3> expected = backgroundColour(y, 480);
    const std::uint8_t* p = image.pixel(x, y);
    EXPECT_EQ(p[0], expected[0]);
    EXPECT_EQ(p[1], expected[1]);
    EXPECT_EQ(p[2], expected[2]);
  }
  // `silt render` writes the same picture for the same frame, and a video.
  const test::CommandResult rendered = test::runSilt("render " + dir.string() + " -q --video");
  ASSERT_EQ(rendered.exitCode, 0) << rendered.output;
  EXPECT_EQ(readBytes(dir / "render" / "frame_000000.png"), readBytes(dir / "preview.png"));
  const std::string video = readBytes(dir / "render" / "video.mp4");
  ASSERT_GT(video.size(), 100u);
  EXPECT_EQ(video.substr(4, 4), "ftyp");  // an MP4 box
}

// The final render: POV-Ray draws a tiny scene into a PNG of the requested size.
TEST(PovRay, TinySceneRendersToAPngOfTheRequestedSize) {
  if (!povrayAvailable()) GTEST_SKIP() << "povray is not installed (scripts/setup.sh installs the Debian package)";
  const fs::path dir = freshDir("povray");
  ASSERT_EQ(test::runSilt("run " + test::sourcePath("tests/data/preview_block.json") + " -q --no-preview -o " +
                          dir.string() + " --set simulation.particleSpacing=0.02").exitCode, 0);
  const test::CommandResult r = test::runSilt("render " + dir.string() + " -q --quality final --width 96 --height 64");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Image image = readPng((dir / "render" / "frame_000000.png").string());
  EXPECT_EQ(image.width, 96);
  EXPECT_EQ(image.height, 64);
  EXPECT_TRUE(fs::exists(dir / "render" / "frame_000000.pov"));
  // The sand block sits in the middle: tan there, not the background.
  const std::uint8_t* p = image.pixel(48, 32);
  EXPECT_GT(int(p[0]) - int(p[2]), 15);  // the background there is bluish (b > r)
}

// "output": {"surfaces": true} writes, per frame, both meshes, the level sets
// (a .vdb that OpenVDB reads back with grids "water" and "sand") and the grains;
// the frame reader reads back what the run wrote.
TEST(Surfaces, RunWritesMeshesLevelSetsAndGrainsPerFrame) {
  const fs::path dir = freshDir("surfaces");
  const test::CommandResult r =
      test::runSilt("run " + test::sourcePath("tests/data/preview_block.json") + " -q --no-preview -o " +
                    dir.string() + " --set output.surfaces=true --set 'output.surfaceFormats=[\"ply\",\"obj\"]'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* name : {"surface_water_000000.ply", "surface_sand_000000.ply", "surface_water_000000.obj",
                           "surface_sand_000000.obj", "levelset_000000.vdb", "grains_000000.ply"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  openvdb::initialize();
  openvdb::io::File file((dir / "levelset_000000.vdb").string());
  file.open();
  EXPECT_TRUE(file.hasGrid("water"));
  EXPECT_TRUE(file.hasGrid("sand"));
  file.close();
  const Frame frame = readPlyFrame((dir / "particles_000000.ply").string());
  EXPECT_EQ(frame.count, 1000u + 216u);
  EXPECT_EQ(frameColumn(frame, "saturation").size(), frame.count);
  EXPECT_THROW(decodePly("ply\nformat ascii 1.0\nend_header\n", "x.ply"), FrameReadError);
  EXPECT_THROW(decodePly(readBytes(dir / "particles_000000.ply").substr(0, 2000), "cut.ply"), FrameReadError);
  EXPECT_THROW(decodePly(readBytes(dir / "particles_000000.ply") + "tail", "long.ply"), FrameReadError);
}

// `silt surface` writes meshes the mesh reader takes back (one PLY module),
// and `silt render --video` works in a folder whose name a shell would split:
// POV-Ray and ffmpeg get an argument vector.
TEST(Render, SurfacesReadBackAndAVideoInAFolderNamedWithAQuoteAndADollar) {
  const fs::path dir = freshDir("it's a $folder");
  // runSilt goes through a shell (the test's, not silt's): quote the name for it.
  std::string quoted = "'";
  for (char c : dir.string()) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  const test::CommandResult r =
      test::runSilt("run " + test::sourcePath("tests/data/preview_block.json") + " -q --no-preview -o " + quoted +
                    " --set output.surfaces=true --end 0.05");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const TriangleMesh water = readMesh((dir / "surface_water_000000.ply").string());
  EXPECT_GT(water.triangles.size(), 100u);
  const test::CommandResult video = test::runSilt("render " + quoted + " --video -q --width 64 --height 48");
  ASSERT_EQ(video.exitCode, 0) << video.output;
  EXPECT_GT(fs::file_size(dir / "render" / "video.mp4"), 100u);
  EXPECT_FALSE(fs::exists(dir / "render" / "video.tmp.mp4"));
}
