#include "silt/scene/emitters.h"

#include <cmath>

#include "silt/scene/fill.h"

namespace silt {

std::uint64_t nextRandom(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double uniform01(std::uint64_t& state) { return double(nextRandom(state) >> 11) * 0x1.0p-53; }

EmitterState makeEmitter(const EmitterSpec& spec, double spacing, std::uint64_t seed, std::size_t index) {
  EmitterState e;
  e.spec = spec;
  e.randomState = seed * 0x2545f4914f6cdd1dULL + index + 1;
  if (spec.kind == EmitterSpec::Kind::Jet) {
    const Vec3d n = spec.direction.normalized();
    const Vec3d helper = std::abs(n[0]) < 0.9 ? Vec3d::UnitX() : Vec3d::UnitY();
    const Vec3d t1 = n.cross(helper).normalized(), t2 = n.cross(t1);
    const int half = int(std::ceil(spec.radius / spacing));
    for (int a = -half; a <= half; ++a)
      for (int b = -half; b <= half; ++b) {
        const double u = a * spacing, v = b * spacing;
        if (u * u + v * v <= spec.radius * spec.radius) e.pattern.push_back(u * t1 + v * t2);
      }
    if (e.pattern.empty()) e.pattern.push_back(Vec3d::Zero());
  } else {
    e.pattern = fillSphere(Vec3d::Zero(), spec.dropRadius, spacing);
  }
  return e;
}

Emission emit(EmitterState& e, double t0, double t1, double spacing, Real particleMass, ParticleStore& store,
              const std::function<bool(const Vec3d&)>& isClear) {
  Emission out;
  const EmitterSpec& s = e.spec;
  if (t1 < s.start || t0 >= s.end) return out;  // inactive during (t0, t1]
  const double begin = std::max(t0, s.start), end = std::min(t1, s.end);
  auto add = [&](const Vec3d& x, const Vec3d& v) {
    if (isClear && !isClear(x)) {
      ++out.blocked;
      return;
    }
    store.add(x.cast<Real>(), v.cast<Real>(), particleMass, s.material);
    ++out.count;
    out.mass += particleMass;
  };
  if (s.kind == EmitterSpec::Kind::Jet) {
    const Vec3d velocity = s.speed * s.direction;
    if (!e.started) {
      e.started = true;
      e.travelled = spacing;  // the first layer leaves at the start time
    }
    e.travelled += s.speed * std::max(0.0, end - begin);
    // Each layer leaves when the previous one has moved one spacing; it is
    // placed where it would be now, so the stream has no gaps.
    while (e.travelled >= spacing) {
      e.travelled -= spacing;
      const Vec3d layerCenter = s.center + e.travelled * s.direction;
      for (const auto& offset : e.pattern) add(layerCenter + offset, velocity);
    }
  } else {
    e.pendingDrops += s.rate * std::max(0.0, end - begin);
    while (e.pendingDrops >= 1) {
      e.pendingDrops -= 1;
      Vec3d c;
      for (int a = 0; a < 3; ++a) c[a] = s.boxMin[a] + uniform01(e.randomState) * (s.boxMax[a] - s.boxMin[a]);
      for (const auto& offset : e.pattern) add(c + offset, s.dropVelocity);
    }
  }
  e.emitted += out.count;
  return out;
}

}  // namespace silt
