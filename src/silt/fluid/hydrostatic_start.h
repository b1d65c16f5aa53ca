#pragma once
// The state of bodies at rest, for the first step. Each particle carries the
// weight of the particles above it in its column (a column is a dx x dx prism
// along gravity; a gap of more than 1.5 dx starts a new one), if the column
// rests on a wall sample (one within 1.5 dx under its lowest particle):
//   p = |g| (sum of the masses above + half its own) / dx^2.
// Exact for the lattice columns the scene's bodies are filled with; water and
// sand alike (sand's overburden). Without it an implicit solver starts a body
// with no pressure, and the body falls through its own unsupported weight
// before the pressure holds it.
#include <vector>

#include "silt/core/particle_store.h"

namespace silt {

// Writes particles.pressure (what an implicit solver starts from).
void setHydrostaticPressure(ParticleStore& particles, const std::vector<Vec3>& walls, const Vec3& gravity,
                            Real spacing);

}  // namespace silt
