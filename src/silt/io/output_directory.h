#pragma once
// The files of a run: particles_NNNNNN.{ply,vtu}, particles.pvd, stats.jsonl, run.json.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "silt/sim/world.h"

namespace silt {

class OutputDirectory {
 public:
  // Creates the folder (and parents). Throws std::runtime_error if it cannot.
  // With resumeFrame > 0 it continues a run: stats.jsonl is cut to the lines
  // of frames before resumeFrame and appended to, and particles.pvd lists
  // the vtu frames already there (frame k at k / fps).
  OutputDirectory(std::string path, std::vector<std::string> formats, int resumeFrame = 0, double fps = 30);
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  // run.json: the resolved scene, program version, git revision, thread count.
  void writeRunInfo(const World& world, int threads);
  // The frame files and one stats.jsonl line.
  void writeFrame(const World& world, int frame, double wallSeconds);

  const std::string& path() const { return path_; }
  static std::string frameName(int frame, const std::string& extension);

 private:
  std::string path_;
  std::vector<std::string> formats_;
  std::vector<std::pair<double, std::string>> vtuFrames_;
  std::FILE* stats_ = nullptr;
};

}  // namespace silt
