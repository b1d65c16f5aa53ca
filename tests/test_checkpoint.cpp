// Checkpoints: exact round trip, refusal of damaged files, and a run stopped
// by SIGINT and resumed giving frames byte-identical to an uninterrupted run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "silt/io/checkpoint.h"
#include "silt/scene/emitters.h"
#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;
namespace fs = std::filesystem;

namespace {
int runCommand(const std::string& command) {
  const int status = std::system((command + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

using test::freshDir;
using test::readBytes;
}  // namespace

// Encoding the state read back from a checkpoint gives the same bytes, and the
// restored world steps exactly as the original.
TEST(Checkpoint, RoundTripIsExactAndStepsIdentically) {
  World a = test::loadWorld("scenes/pour_on_sand.json", {"simulation.particleSpacing=0.01"});
  advanceTo(a, 0.15);
  const fs::path dir = freshDir("roundtrip");
  fs::create_directories(dir);
  writeCheckpoint(a, 4, (dir / "c.silt").string());
  World b = test::loadWorld("scenes/pour_on_sand.json", {"simulation.particleSpacing=0.01"});
  EXPECT_EQ(readCheckpoint((dir / "c.silt").string(), b), 4);
  EXPECT_EQ(encodeCheckpoint(b, 4), encodeCheckpoint(a, 4));
  advanceTo(a, 0.2);
  advanceTo(b, 0.2);
  EXPECT_EQ(encodeCheckpoint(b, 6), encodeCheckpoint(a, 6));
}

TEST(Checkpoint, DamagedTruncatedAndForeignFilesAreRefused) {
  World a = test::loadWorld("scenes/dam_break.json", {"simulation.particleSpacing=0.02"});
  const std::string good = encodeCheckpoint(a, 0);
  const fs::path dir = freshDir("damaged");
  fs::create_directories(dir);
  auto refuses = [&](const std::string& bytes, const std::string& reason) {
    const fs::path path = dir / "c.silt";
    std::ofstream(path, std::ios::binary) << bytes;
    World b = test::loadWorld("scenes/dam_break.json", {"simulation.particleSpacing=0.02"});
    try {
      readCheckpoint(path.string(), b);
      ADD_FAILURE() << "accepted a checkpoint that is " << reason;
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  };
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  refuses(flipped, "damaged");
  refuses(good.substr(0, good.size() - 100), "damaged");
  refuses("not a checkpoint at all, just text", "not a silt checkpoint");
  // Another scene's state (a different number of materials) does not fit.
  World sand = test::loadWorld("scenes/pour_on_sand.json", {"simulation.particleSpacing=0.01"});
  refuses(encodeCheckpoint(sand, 0), "does not fit");
}

// `silt run` stopped by SIGINT writes a checkpoint and exits with 130;
// `silt run --resume DIR` continues, and every frame equals, byte for byte,
// the frame of an uninterrupted run. Water on sand with absorption and a jet;
// oversaturated sand emitting water; and plain water.
TEST(Checkpoint, InterruptedAndResumedRunMatchesUninterrupted) {
  const std::string silt = SILT_BINARY;
  struct Case {
    std::string scene, spacing, end, extra, mustHappen;  // mustHappen: a stats key that must end above 0
  };
  // pour_on_sand soaking about twice as fast as its own (k_abs = 0.24 / 0.006 =
  // 40/s): about ten water particles are absorbed whole by 0.5 s (at its own
  // rate, zero or one), so the resume crosses that event for sure.
  for (const Case& c : {Case{"scenes/pour_on_sand.json", "0.006", "0.5", " --set materials.sand.absorptionSpeed=0.24",
                             "absorbedParticles"},
                        Case{"tests/data/oversaturated.json", "0.004", "0.5",
                             " --set bodies.0.saturation=1.3 --set output.fps=50", "emittedParticles"},
                        Case{"scenes/dam_break.json", "0.005", "0.4", "", ""}}) {
    SCOPED_TRACE(c.scene);
    const std::string scene = test::sourcePath(c.scene);
    const std::string args = " --threads 2 -q --set simulation.particleSpacing=" + c.spacing +
                             " --set output.checkpointEvery=3 --set 'output.formats=[\"ply\"]' --end " + c.end + c.extra;
    const fs::path whole = freshDir("whole"), parts = freshDir("parts");
    ASSERT_EQ(runCommand(silt + " run " + scene + " -o " + whole.string() + args), 0);
    // SIGINT once frame 4 is written, one frame after the first checkpoint
    // (frame 3): the resume goes back over a frame already on disk, on any
    // machine, however fast.
    const fs::path frame4 = parts / "particles_000004.ply";
    const int stopped = runCommand("{ " + silt + " run " + scene + " -o " + parts.string() + args +
                                   " & pid=$!; while kill -0 $pid && [ ! -e " + frame4.string() +
                                   " ]; do sleep 0.01; done; kill -INT $pid; wait $pid; }");
    ASSERT_EQ(stopped, 130) << "the run must be interrupted";
    ASSERT_TRUE(fs::exists(parts / "checkpoint.silt"));
    ASSERT_EQ(runCommand(silt + " run --resume " + parts.string() + " --threads 2 -q"), 0);
    int frames = 0;
    for (const auto& entry : fs::directory_iterator(whole)) {
      if (entry.path().extension() != ".ply") continue;
      const fs::path other = parts / entry.path().filename();
      ASSERT_TRUE(fs::exists(other)) << other;
      EXPECT_EQ(readBytes(entry.path()), readBytes(other)) << entry.path().filename();
      ++frames;
    }
    EXPECT_GE(frames, 15);
    // The resumed stats.jsonl has one line per frame, and the last says the porous event happened.
    std::ifstream stats(parts / "stats.jsonl");
    int lines = 0;
    std::string last;
    for (std::string line; std::getline(stats, line);) {
      ++lines;
      last = line;
    }
    EXPECT_EQ(lines, frames);
    if (!c.mustHappen.empty()) {
      EXPECT_GT(nlohmann::json::parse(last)["water"][c.mustHappen].get<double>(), 0) << last;
    }
  }
}

namespace {
// A PLY is whole when its size is its header plus vertex count x record size.
bool plyIsWhole(const std::string& bytes) {
  const std::size_t end = bytes.find("end_header\n");
  if (bytes.rfind("ply\n", 0) != 0 || end == std::string::npos) return false;
  std::istringstream header(bytes.substr(0, end));
  std::size_t count = 0, record = 0;
  for (std::string line; std::getline(header, line);) {
    std::istringstream words(line);
    std::string first, type, name;
    words >> first;
    if (first == "element") words >> name >> count;
    if (first == "property") {
      words >> type;
      record += type == "double" ? 8 : type == "float" || type == "int" || type == "uint" ? 4
                : type == "short" || type == "ushort"                                   ? 2
                                                                                         : 1;
    }
  }
  return bytes.size() == end + 11 + count * record;
}
}  // namespace

// SIGKILL at several moments (fixed pseudo-random times): whatever the run
// left is complete. Every PLY has all its records, every VTU and the PVD end
// their XML, every stats.jsonl line is JSON, and the checkpoint reads back.
TEST(Checkpoint, KilledRunsLeaveOnlyCompleteFiles) {
  const std::string silt = SILT_BINARY;
  const std::string scene = test::sourcePath("scenes/pour_on_sand.json");
  std::uint64_t state = 12345;
  int filesChecked = 0, kills = 0;
  for (int run = 0; run < 5; ++run) {
    const double at = 0.5 + 2.5 * uniform01(state);
    const fs::path dir = freshDir("kill" + std::to_string(run));
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.2f", at);
    const int code = runCommand("timeout -s KILL " + std::string(seconds) + " " + silt + " run " + scene + " -o " +
                                dir.string() + " --threads 2 -q --set simulation.particleSpacing=0.006" +
                                " --set output.checkpointEvery=2 --end 0.5");
    if (code != 137 && code != 124) continue;  // finished before the kill
    ++kills;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const fs::path& p = entry.path();
      if (p.extension() == ".tmp" || p.string().find(".tmp") != std::string::npos) continue;  // never renamed into place
      const std::string bytes = readBytes(p);
      SCOPED_TRACE(p.string());
      if (p.extension() == ".ply") {
        EXPECT_TRUE(plyIsWhole(bytes));
      }
      if (p.extension() == ".vtu" || p.extension() == ".pvd") {
        EXPECT_NE(bytes.find("</VTKFile>", bytes.size() > 20 ? bytes.size() - 20 : 0), std::string::npos);
      }
      if (p.filename() == "run.json") {
        EXPECT_NO_THROW({ const auto parsed = nlohmann::json::parse(bytes); (void)parsed; });
      }
      if (p.filename() == "stats.jsonl") {
        std::istringstream lines(bytes);
        for (std::string line; std::getline(lines, line);) {
          EXPECT_NO_THROW({ const auto parsed = nlohmann::json::parse(line); (void)parsed; });
        }
        EXPECT_TRUE(bytes.empty() || bytes.back() == '\n');
      }
      if (p.filename() == "checkpoint.silt") {
        World w = test::loadWorld("scenes/pour_on_sand.json", {"simulation.particleSpacing=0.006"});
        EXPECT_NO_THROW(readCheckpoint(p.string(), w));
      }
      ++filesChecked;
    }
  }
  RecordProperty("kills", kills);
  RecordProperty("filesChecked", filesChecked);
  EXPECT_GE(kills, 3);
  EXPECT_GT(filesChecked, 20);
}
