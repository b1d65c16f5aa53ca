#include "silt/io/output_directory.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "silt/io/atomic_file.h"
#include "silt/io/frame.h"
#include "silt/io/stats.h"
#include "silt/version.h"

namespace silt {

OutputDirectory::OutputDirectory(std::string path, std::vector<std::string> formats, int resumeFrame, double fps)
    : path_(std::move(path)), formats_(std::move(formats)) {
  std::error_code error;
  std::filesystem::create_directories(path_, error);
  if (error) throw std::runtime_error(path_ + ": cannot create the output folder: " + error.message());
  const std::string statsPath = path_ + "/stats.jsonl";
  if (resumeFrame > 0) {
    // Keep the lines of the frames before the resumed one (a run stopped
    // after its checkpoint may have written a few more).
    std::ifstream in(statsPath);
    std::string line, kept;
    for (int k = 0; k < resumeFrame && std::getline(in, line); ++k) kept += line + "\n";
    writeFileAtomically(statsPath, kept);
    if (std::find(formats_.begin(), formats_.end(), "vtu") != formats_.end())
      for (int k = 0; k < resumeFrame; ++k) vtuFrames_.emplace_back(k / fps, frameName(k, "vtu"));
  }
  stats_ = std::fopen(statsPath.c_str(), resumeFrame > 0 ? "a" : "w");
  if (!stats_) throw std::runtime_error(path_ + "/stats.jsonl: cannot open for writing");
}

OutputDirectory::~OutputDirectory() {
  if (stats_) std::fclose(stats_);
}

std::string OutputDirectory::frameName(int frame, const std::string& extension) {
  char name[64];
  std::snprintf(name, sizeof name, "particles_%06d.%s", frame, extension.c_str());
  return name;
}

void OutputDirectory::writeRunInfo(const World& world, int threads) {
  nlohmann::ordered_json j;
  j["program"] = "silt";
  j["version"] = kVersion;
  j["gitRevision"] = kGitRevision;
  j["threads"] = threads;
  j["real"] = sizeof(Real) == 4 ? "float" : "double";
  j["sceneFile"] = world.scene.file;
  j["scene"] = sceneToJson(world.scene);
  j["initialParticles"] = world.particles.size();
  j["boundaryParticles"] = world.boundary.size();
  writeFileAtomically(path_ + "/run.json", j.dump(2) + "\n");
}

void OutputDirectory::writeFrame(const World& world, int frame, double wallSeconds) {
  const Frame f = collectFrame(world, frame);
  for (const auto& format : formats_) {
    const std::string name = frameName(frame, format);
    writeFileAtomically(path_ + "/" + name, format == "ply" ? encodePly(f) : encodeVtu(f));
    if (format == "vtu") {
      vtuFrames_.emplace_back(world.time, name);
      writeFileAtomically(path_ + "/particles.pvd", encodePvd(vtuFrames_));
    }
  }
  const std::string line = frameStats(world, frame, wallSeconds).dump() + "\n";
  // One write per line, flushed: a killed run leaves whole lines.
  if (std::fwrite(line.data(), 1, line.size(), stats_) != line.size() || std::fflush(stats_) != 0)
    throw std::runtime_error(path_ + "/stats.jsonl: write failed");
}

}  // namespace silt
