#pragma once
#include "silt/sim/world.h"

namespace silt {

// Runs the emitters over (t0, t1], then removes the particles outside the
// domain box; both are booked in world.ledger. The one place where particles
// are added or removed in a step.
void emitAndRemove(World& world, double t0, double t1);

}  // namespace silt
