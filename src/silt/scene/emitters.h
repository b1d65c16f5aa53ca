#pragma once
// Emitters over time: a jet (a disk that keeps a continuous stream) and rain
// (drops at seeded random positions). Their state is all here, so that a
// checkpoint can carry it.
#include <cstdint>
#include <functional>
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
  std::uint64_t blocked = 0;  // places that isClear refused
};

// Adds the particles the emitter makes during (t0, t1]. Serial, between stages.
// A place for which isClear (if given) answers false is skipped: a particle
// born on top of another would meet a pressure of (rho/rho_0)^7 (a nozzle
// buried in a pile, two jets that overlap, rain into a pool reaching its box).
Emission emit(EmitterState& emitter, double t0, double t1, double spacing, Real particleMass, ParticleStore& store,
              const std::function<bool(const Vec3d&)>& isClear = {});

// The next number of a splitmix64 stream, and a uniform double in [0, 1) from it.
std::uint64_t nextRandom(std::uint64_t& state);
double uniform01(std::uint64_t& state);

}  // namespace silt
