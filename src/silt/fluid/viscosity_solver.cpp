#include "silt/fluid/viscosity_solver.h"

#include <limits>
#include <stdexcept>

#include "silt/fluid/implicit_viscosity.h"

namespace silt {
namespace {

// The term lives in the non-pressure pass; here only its step limit.
class ExplicitViscositySolver final : public ViscositySolver {
 public:
  const char* name() const override { return "explicit"; }
  bool explicitTerm() const override { return true; }
  Real timeStepLimit(Real smoothingLength, Real maxKinematicViscosity) const override {
    if (maxKinematicViscosity <= 0) return std::numeric_limits<Real>::infinity();
    return Real(0.125) * smoothingLength * smoothingLength / maxKinematicViscosity;  // BT07 sec. 5
  }
  void apply(ParticleStore&, const NeighbourLists&, const CubicSplineKernel&, const std::vector<MaterialParams>&,
             Real, Real, ViscositySolveReport& report) override {
    report = {};
  }
};

}  // namespace

std::unique_ptr<ViscositySolver> makeViscositySolver(const ViscositySolverSettings& settings) {
  if (settings.method == "explicit") return std::make_unique<ExplicitViscositySolver>();
  if (settings.method == "implicit") return std::make_unique<ImplicitViscositySolver>(settings);
  throw std::invalid_argument("unknown viscosity solver \"" + settings.method + "\" (allowed: \"explicit\", \"implicit\")");
}

}  // namespace silt
