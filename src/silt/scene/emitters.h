#pragma once
// Emitters over time: a jet (a disk that keeps a continuous stream) and rain
// (drops at seeded random positions). Their state is all here, so that a
// checkpoint can carry it.
#include <cstdint>
#include <vector>

#include "silt/core/particle_store.h"
#include "silt/scene/scene.h"

namespace silt {

struct EmitterState {
  EmitterSpec spec;
  std::vector<Vec3d> pattern;      // jet: disk lattice offsets; rain: one drop's lattice offsets
  double travelled = 0;            // jet: distance the newest layer has moved
  bool started = false;            // jet: first layer emitted
  double pendingDrops = 0;         // rain: fractional drops owed
  std::uint64_t randomState = 0;   // rain: splitmix64 state
  std::uint64_t emitted = 0;       // particles made so far
};

EmitterState makeEmitter(const EmitterSpec& spec, double spacing, std::uint64_t seed, std::size_t index);

struct Emission {
  std::uint64_t count = 0;
  double mass = 0;
};

// Adds the particles the emitter makes during (t0, t1]. Serial, between stages.
Emission emit(EmitterState& emitter, double t0, double t1, double spacing, Real particleMass, ParticleStore& store);

// The next number of a splitmix64 stream, and a uniform double in [0, 1) from it.
std::uint64_t nextRandom(std::uint64_t& state);
double uniform01(std::uint64_t& state);

}  // namespace silt
