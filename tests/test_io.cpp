#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "silt/app/progress.h"
#include "silt/boundary/mesh.h"
#include "silt/boundary/sampling.h"
#include "silt/core/ply.h"
#include "silt/io/frame.h"
#include "silt/scene/fill.h"
#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;
namespace fs = std::filesystem;

namespace {
// An icosphere-free closed mesh: a cube of side 2 centred at the origin.
void writeCubeObj(const std::string& path) {
  std::ofstream f(path);
  f << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
       "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 7 3\nf 4 8 7\nf 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n";
}
void writeCubePly(const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  f << "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
  f.write(reinterpret_cast<const char*>(v), sizeof v);
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  for (const auto& q : quads) {
    const unsigned char n = 4;
    f.write(reinterpret_cast<const char*>(&n), 1);
    f.write(reinterpret_cast<const char*>(q), sizeof q);
  }
}
}  // namespace

TEST(Mesh, ObjAndPlyCubesFillToTheirVolume) {
  const std::string obj = (fs::temp_directory_path() / "silt_cube.obj").string();
  const std::string ply = (fs::temp_directory_path() / "silt_cube.ply").string();
  writeCubeObj(obj);
  writeCubePly(ply);
  for (const auto& path : {obj, ply}) {
    TriangleMesh mesh = readMesh(path);
    EXPECT_EQ(mesh.triangles.size(), 12u) << path;
    Transform t;
    t.scale = Vec3d(0.05, 0.05, 0.05);  // a 0.1 m cube
    t.translate = Vec3d(1, 2, 3);
    transformMesh(mesh, t);
    const double dx = 0.01;
    const auto points = fillMesh(mesh, dx);
    // 10 x 10 x 10 lattice cells fit the cube exactly.
    EXPECT_EQ(points.size(), 1000u) << path;
    for (const auto& p : points) EXPECT_LT((p - Vec3d(1, 2, 3)).cwiseAbs().maxCoeff(), 0.05) << path;
  }
}

TEST(Mesh, SphereFillMatchesTheSphereVolume) {
  const double dx = 0.005, radius = 0.05;
  const auto points = fillSphere(Vec3d::Zero(), radius, dx);
  const double volume = points.size() * dx * dx * dx;
  EXPECT_NEAR(volume, 4.0 / 3.0 * kPi * radius * radius * radius, 0.03 * volume);
}

TEST(Mesh, BadFilesAreRefused) {
  const std::string path = (fs::temp_directory_path() / "silt_bad.ply").string();
  std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n";
  EXPECT_THROW(readMesh(path), MeshError);
  EXPECT_THROW(readMesh("/nonexistent.obj"), MeshError);
}

TEST(Frames, PlyHasTheContractPropertiesInIdOrder) {
  World w = test::loadWorld("scenes/dam_break.json", {"simulation.particleSpacing=0.01"});
  std::reverse(w.particles.position.begin(), w.particles.position.end());  // storage order != id order
  std::reverse(w.particles.id.begin(), w.particles.id.end());
  const std::string ply = encodePly(collectFrame(w, 0));
  const std::string header = ply.substr(0, ply.find("end_header\n") + 11);
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  const char* names[] = {"x", "y", "z", "vx", "vy", "vz", "id", "material", "density", "pressure"};
  std::size_t at = 0;
  for (const char* name : names) {
    const std::size_t found = header.find(std::string(" ") + name + "\n", at);
    ASSERT_NE(found, std::string::npos) << name;
    at = found;
  }
  const std::size_t n = w.particles.size();
  std::size_t properties = 0;
  for (std::size_t at = header.find("property"); at != std::string::npos; at = header.find("property", at + 1)) ++properties;
  const std::size_t row = 4 * properties;  // every property is 4 bytes
  ASSERT_EQ(ply.size(), header.size() + n * row);
  for (std::size_t k = 0; k < n; ++k) {
    std::int32_t id;
    std::memcpy(&id, ply.data() + header.size() + k * row + 24, 4);
    ASSERT_EQ(id, std::int32_t(k));
  }
}

TEST(Frames, VtuDeclaresEveryArrayWithMatchingAppendedSizes) {
  World w = test::loadWorld("scenes/dam_break.json", {"simulation.particleSpacing=0.01"});
  const std::string vtu = encodeVtu(collectFrame(w, 0));
  for (const char* name : {"velocity", "id", "material", "density", "pressure", "connectivity", "offsets", "types"})
    EXPECT_NE(vtu.find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
  const std::size_t start = vtu.find("<AppendedData encoding=\"raw\">");
  ASSERT_NE(start, std::string::npos);
  const std::size_t data = vtu.find('_', start) + 1;
  std::uint64_t bytes;
  std::memcpy(&bytes, vtu.data() + data, 8);
  EXPECT_EQ(bytes, 12 * w.particles.size());  // the points block
}

TEST(Boundary, ContainerWallsContinueTheLattice) {
  // A fluid particle at rest in the corner of a container sees the density of the bulk.
  const double dx = 0.01;
  const VolumeSamples walls = sampleBoxContainer(Vec3d(0, 0, 0), Vec3d(0.1, 0.1, 0.1), dx, {"+y"});
  for (const auto& p : walls.points) EXPECT_LT(p[1], 0.1);  // the top is open
  double volume = 0;
  for (double v : walls.volumes) volume += v;
  // Two layers of dx around the box, none above the open top: the shell volume exactly.
  EXPECT_NEAR(volume, 0.14 * 0.12 * 0.14 - 0.1 * 0.1 * 0.1, 1e-9);
}

// slipFaces: the samples beyond only the -z and +z faces are slip; those
// beyond the floor, its edges under the side walls included, keep friction.
TEST(Boundary, SlipFacesMarkOnlyTheSamplesBeyondThem) {
  const double dx = 0.01;
  const VolumeSamples walls = sampleBoxContainer(Vec3d(0, 0, 0), Vec3d(0.1, 0.1, 0.1), dx, {"+y"}, {"-z", "+z"});
  ASSERT_EQ(walls.slip.size(), walls.points.size());
  int slip = 0;
  for (std::size_t k = 0; k < walls.points.size(); ++k) {
    const Vec3d& p = walls.points[k];
    const bool beyondSide = p[2] < 0 || p[2] > 0.1;
    const bool beyondOther = p[0] < 0 || p[0] > 0.1 || p[1] < 0;
    EXPECT_EQ(bool(walls.slip[k]), beyondSide && !beyondOther) << p.transpose();
    slip += walls.slip[k];
  }
  EXPECT_EQ(slip, 2 * 2 * 10 * 10);  // two faces, two layers, 10 x 10 cells each
  // And through a scene: those samples get no friction of either kind.
  World w = test::loadWorld("scenes/sand_column.json");
  int frictionless = 0;
  for (std::size_t b = 0; b < w.boundary.size(); ++b)
    if (w.boundary.sandFriction[b] == 0) {
      ++frictionless;
      EXPECT_TRUE(w.boundary.position[b][2] < 0 || w.boundary.position[b][2] > 0.03);
    }
  EXPECT_GT(frictionless, 0);
}

// The point of the lattice walls: at rest, a fluid lattice touching them has
// the bulk density everywhere, corners included (a single Akinci layer gave
// +30 % on faces and +100 % in corners).
TEST(Boundary, RestingFluidSeesBulkDensityAtWallsAndCorners) {
  World w = test::loadWorld("scenes/hydrostatic.json", {"simulation.gravity=[0,0,0]"});
  step(w, Real(1e-7));  // computes neighbours and densities; nothing moves
  double lo = 1e9, hi = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if (w.particles.position[i][1] > 0.25) continue;  // the free surface is deficient by design
    lo = std::min(lo, double(w.particles.density[i]));
    hi = std::max(hi, double(w.particles.density[i]));
  }
  // The cubic-spline lattice sum is 0.99997 rho_0 (docs/model.md, h_s = 2 dx).
  EXPECT_NEAR(lo, 1000 * 0.99997, 0.5);
  EXPECT_NEAR(hi, 1000 * 0.99997, 0.5);
}

// The fuzzing corpus (tests/fuzz_corpus/, with the inputs of every crash the
// fuzzers found): each mesh parses or is refused with a MeshError, each scene
// parses or is refused with a SceneError. Under scripts/sanitize_tests.sh this
// also checks them for memory errors and undefined behaviour.
TEST(FuzzCorpus, EveryInputParsesOrIsRefusedCleanly) {
  int inputs = 0;
  for (const char* format : {"obj", "ply"})
    for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("tests/fuzz_corpus/") + format)) {
      std::ifstream in(entry.path(), std::ios::binary);
      std::stringstream bytes;
      bytes << in.rdbuf();
      try {
        (void)parseMesh(bytes.str(), format, entry.path().string());
      } catch (const MeshError&) {
      }
      ++inputs;
    }
  for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("tests/fuzz_corpus/scene"))) {
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    try {
      (void)parseScene(OrderedJson::parse(bytes.str()), entry.path().string());
    } catch (const nlohmann::json::exception&) {
    } catch (const SceneError&) {
    }
    ++inputs;
  }
  EXPECT_GE(inputs, 30);
}

// The ETA comes from the pace of this process. A run resumed at t = 0.2 s of
// 2.4 s that took 45 s for its first 1/30 s has 2.167 s left: 45 s x 65 =
// 2925 s, not the 418 s that the fraction of the whole run (0.233 / 2.4) gave.
TEST(Progress, RemainingTimeCountsOnlyWhatThisProcessSimulated) {
  EXPECT_NEAR(remainingSeconds(0.2 + 1.0 / 30, 0.2, 2.4, 45.0), 45.0 * (2.4 - 0.2 - 1.0 / 30) * 30, 1e-6);
  EXPECT_NEAR(remainingSeconds(1.0, 0.0, 4.0, 10.0), 30.0, 1e-12);  // a fresh run: 1 s in 10 s, 3 s left
  EXPECT_TRUE(std::isnan(remainingSeconds(0.2, 0.2, 2.4, 1.0))) << "nothing done yet";
  EXPECT_EQ(remainingSeconds(2.4, 0.2, 2.4, 99.0), 0.0);
}

// The one PLY module: what it writes it reads back, value for value; it reads
// ascii and big-endian too; a short or lying file is refused, not over-read.
TEST(Ply, WritesAndReadsBackEveryTypeAndFaces) {
  const std::vector<float> xyz{0, 1, 2, 3, 4, 5};
  const std::vector<std::int32_t> id{7, -9};
  const std::vector<std::uint8_t> rgb{10, 20, 30, 40, 50, 60};
  const std::vector<std::array<std::uint32_t, 3>> triangles{{0, 1, 0}};
  const std::string bytes = ply::encode(
      {"made by a test"},
      {{"vertex", 2,
        {ply::column("x", ply::Type::Float32, xyz.data(), 0, 3), ply::column("y", ply::Type::Float32, xyz.data(), 1, 3),
         ply::column("z", ply::Type::Float32, xyz.data(), 2, 3), ply::column("id", ply::Type::Int32, id.data()),
         ply::column("green", ply::Type::UInt8, rgb.data(), 1, 3)},
        nullptr},
       {"face", 1, {}, &triangles}});
  EXPECT_EQ(bytes.substr(0, bytes.find("end_header\n")),
            "ply\nformat binary_little_endian 1.0\ncomment made by a test\nelement vertex 2\nproperty float x\n"
            "property float y\nproperty float z\nproperty int id\nproperty uchar green\nelement face 1\n"
            "property list uchar uint vertex_indices\n");
  EXPECT_EQ(bytes.size(), bytes.find("end_header\n") + 11 + 2 * (3 * 4 + 4 + 1) + (1 + 12));
  const ply::File f = ply::decode(bytes, "t.ply");
  ASSERT_EQ(f.elements.size(), 2u);
  EXPECT_EQ(f.comments, std::vector<std::string>{"made by a test"});
  const ply::Element& v = *f.find("vertex");
  EXPECT_EQ(v.find("y")->values, (std::vector<double>{1, 4}));
  EXPECT_EQ(v.find("id")->values, (std::vector<double>{7, -9}));
  EXPECT_EQ(v.find("green")->values, (std::vector<double>{20, 50}));
  const ply::Property& faces = *f.find("face")->find("vertex_indices");
  EXPECT_EQ(faces.values, (std::vector<double>{0, 1, 0}));
  EXPECT_EQ(faces.rowStart, (std::vector<std::size_t>{0, 3}));
  // An empty element with null columns writes a header alone.
  const std::string empty = ply::encode({}, {{"vertex", 0, {ply::column("x", ply::Type::Float32, (const float*)nullptr)}, nullptr}});
  EXPECT_EQ(ply::decode(empty, "e.ply").elements[0].count, 0u);
}

TEST(Ply, ReadsAsciiAndBigEndianAndRefusesBadFiles) {
  const ply::File a = ply::decode("ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty short y\n"
                                  "end_header\n1.5 -3\n2.5e1 4\n",
                                  "a.ply");
  EXPECT_EQ(a.elements[0].find("x")->values, (std::vector<double>{1.5, 25}));
  EXPECT_EQ(a.elements[0].find("y")->values, (std::vector<double>{-3, 4}));
  std::string big = "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty int n\nproperty float f\nend_header\n";
  big += std::string("\x00\x00\x01\x02", 4);  // 258
  big += std::string("\x3f\xc0\x00\x00", 4);  // 1.5f
  const ply::File b = ply::decode(big, "b.ply");
  EXPECT_EQ(b.elements[0].find("n")->values[0], 258);
  EXPECT_EQ(b.elements[0].find("f")->values[0], 1.5);
  auto refused = [](const std::string& bytes, const std::string& why) {
    try {
      ply::decode(bytes, "bad.ply");
      ADD_FAILURE() << "accepted: " << why;
    } catch (const ply::Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.ply: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused("obj\n", "not a PLY file");
  refused("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "no end_header");
  refused("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nend_header\n12345678",
          "more rows than data");  // 3 rows of 4 bytes in 8
  refused(std::string("ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                      "end_header\n\x03") + "1234",
          "ends early");  // a list of three ints with one there
  refused("ply\nformat binary_little_endian 1.0\nelement vertex 400000000\nproperty float x\nend_header\n1234", "more rows than data");
  refused("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n1\n", "unknown type");
  refused("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\nseven\n", "not a number");
}

// The one inside test, against a closed unit cube: inside, outside on each
// side, and on a row through its vertices' coordinates.
TEST(Mesh, InsideClosedMeshOfACube) {
  const fs::path path = fs::temp_directory_path() / "silt_inside_cube.obj";
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  const TriangleMesh cube = readMesh(path.string());
  EXPECT_TRUE(insideClosedMesh(cube, Vec3d(0.5, 0.5, 0.5)));
  EXPECT_TRUE(insideClosedMesh(cube, Vec3d(0.01, 0.5, 0.5)));
  EXPECT_TRUE(insideClosedMesh(cube, Vec3d(0.5, 0.0, 0.0)));  // on an edge's line: nudged inside
  for (const Vec3d& p : {Vec3d(-0.5, 0.5, 0.5), Vec3d(1.5, 0.5, 0.5), Vec3d(0.5, -0.5, 0.5), Vec3d(0.5, 1.5, 0.5),
                         Vec3d(0.5, 0.5, -0.5), Vec3d(0.5, 0.5, 1.5)})
    EXPECT_FALSE(insideClosedMesh(cube, p)) << p.transpose();
}

// `silt bench` times what `silt run` does: its default shot writes run.json,
// a PLY frame per 1/30 s, stats.jsonl and the split with the output's share;
// a segment without a frame time is refused before anything runs.
TEST(Bench, DefaultShotWritesWhatARunWrites) {
  const std::filesystem::path dir = test::freshDir("bench_shot");
  const std::filesystem::path json = test::freshDir("bench_shot_json");
  const test::CommandResult r = test::runSilt("bench --particles 1000 --threads 1 --segment 0.04 -o " + dir.string() +
                                              " --json " + json.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "run.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "particles_000000.ply"));
  EXPECT_TRUE(std::filesystem::exists(dir / "particles_000001.ply"));
  EXPECT_FALSE(std::filesystem::exists(dir / "particles_000002.ply"));  // the segment ends on frame 1 (1/30 s)
  std::ifstream stats(dir / "stats.jsonl");
  int lines = 0;
  for (std::string line; std::getline(stats, line);) ++lines;
  EXPECT_EQ(lines, 2);
  const OrderedJson result = OrderedJson::parse(test::readBytes(json))[0];
  EXPECT_EQ(result["particles"], 1000u);
  EXPECT_EQ(result["frames"], 2);
  EXPECT_NEAR(result["simulatedSeconds"].get<double>(), 1.0 / 30, 1e-9);
  EXPECT_GT(result["steps"].get<int>(), 0);
  EXPECT_TRUE(result["stageSeconds"].contains("output"));
  EXPECT_EQ(result["stepsBoundBy"]["pressure"].get<int>() + result["stepsBoundBy"]["frame"].get<int>(),
            result["steps"].get<int>());  // WCSPH: the acoustic CFL, or landing on the frame
  // WCSPH and water alone: no iterative solve ran.
  for (const char* key : {"densityIterations", "divergenceIterations", "viscosityIterations", "granularIterations",
                          "porePressureIterations"})
    EXPECT_EQ(result[key].get<int>(), 0) << key;
  EXPECT_NE(r.output.find("iterations: 0 density, 0 divergence, 0 viscosity, 0 granular, 0 pore pressure"),
            std::string::npos)
      << r.output;

  // DFSPH: each step runs at least one divergence-free and two constant-density iterations.
  const std::filesystem::path dfsphJson = test::freshDir("bench_shot_dfsph_json");
  const test::CommandResult d = test::runSilt(
      "bench --particles 1000 --threads 1 --segment 0.04 --set simulation.pressureSolver='\"dfsph\"' --json " +
      dfsphJson.string());
  ASSERT_EQ(d.exitCode, 0) << d.output;
  const OrderedJson dfsph = OrderedJson::parse(test::readBytes(dfsphJson))[0];
  EXPECT_GE(dfsph["divergenceIterations"].get<int>(), dfsph["steps"].get<int>());
  EXPECT_GE(dfsph["densityIterations"].get<int>(), 2 * dfsph["steps"].get<int>());

  // A saturated bed: the Drucker-Prager stress solve iterates at least once per step; the pore-pressure solve,
  // warm-started, may converge in none at rest, but not in every step of the bed's first 0.05 s. (At 1 cm, 180
  // grains: a tenth of the scene's cost, which matters under the sanitizers.)
  const std::filesystem::path bedJson = test::freshDir("bench_shot_bed_json");
  const test::CommandResult b = test::runSilt("bench --scene " + test::sourcePath("tests/data/saturated_bed.json") +
                                              " --set materials.sand.granularModel='\"druckerPrager\"'"
                                              " --set simulation.particleSpacing=0.01 --threads 1"
                                              " --segment 0.05 --json " + bedJson.string());
  ASSERT_EQ(b.exitCode, 0) << b.output;
  const OrderedJson bed = OrderedJson::parse(test::readBytes(bedJson))[0];
  EXPECT_GE(bed["granularIterations"].get<int>(), bed["steps"].get<int>());
  EXPECT_GE(bed["porePressureIterations"].get<int>(), 1);

  const test::CommandResult tooShort = test::runSilt("bench --particles 1000 --threads 1 --segment 0.01");
  EXPECT_EQ(tooShort.exitCode, 2) << tooShort.output;
  EXPECT_NE(tooShort.output.find("holds no frame time"), std::string::npos) << tooShort.output;
}
