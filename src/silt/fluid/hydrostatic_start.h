#pragma once
// The pressure of a body at rest, for the first step: each particle carries
// the weight of the particles above it in its column (a column is a
// dx x dx prism along gravity), p = |g| (sum of the masses above + half its
// own) / dx^2. Exact for the lattice columns the scene's bodies are filled
// with; water and sand alike (sand's overburden). An implicit solver starts
// from it (its warm start), so that a tank or a pile does not first fall
// through its own unsupported weight.
#include "silt/core/particle_store.h"

namespace silt {

void setHydrostaticPressure(ParticleStore& particles, const Vec3& gravity, Real spacing);

}  // namespace silt
