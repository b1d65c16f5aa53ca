#include "silt/fluid/pressure_solver.h"

#include <stdexcept>

#include "silt/fluid/dfsph.h"
#include "silt/fluid/wcsph.h"

namespace silt {

std::unique_ptr<PressureSolver> makePressureSolver(const PressureSolverSettings& settings) {
  if (settings.method == "wcsph") return std::make_unique<WcsphSolver>(settings.speedOfSound);
  if (settings.method == "dfsph") return std::make_unique<DfsphSolver>(settings);
  throw std::invalid_argument("unknown pressure solver \"" + settings.method + "\" (allowed: \"wcsph\", \"dfsph\")");
}

}  // namespace silt
