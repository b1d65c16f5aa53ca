#pragma once
// Running the external programs silt hands work to (POV-Ray, ffmpeg): an
// argument vector through posix_spawnp, never a shell command line, so that a
// path with a quote, a space or a `$` is passed as it is.
#include <string>
#include <vector>

namespace silt {

struct ProgramRun {
  std::string workingDirectory;  // empty: the current one
  std::string outputFile;        // empty: inherit; else stdout and stderr go to this file (truncated)
};

// Runs argv[0] (looked up on the PATH) with its arguments and waits for it.
// Returns its exit status, or -1 if it could not be started or was killed.
int runProgram(const std::vector<std::string>& argv, const ProgramRun& how = {});

// True where `name` is an executable file in a folder of the PATH.
bool programOnPath(const std::string& name);

}  // namespace silt
