#include "silt/scene/memory_estimate.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace silt {
namespace {

// Extent of a box clipped to the domain (what can hold particles).
Vec3d clippedExtent(const Scene& scene, const Vec3d& lo, const Vec3d& hi) {
  return (hi.cwiseMin(scene.domainMax) - lo.cwiseMax(scene.domainMin)).cwiseMax(Vec3d::Zero());
}
}  // namespace

MemoryEstimate estimateMemory(const Scene& scene) {
  MemoryEstimate e;
  const double dx = scene.simulation.particleSpacing, cell = dx * dx * dx;
  const double endTime = scene.simulation.endTime;
  const Vec3d domain = scene.domainMax - scene.domainMin;
  for (const auto& b : scene.bodies) {
    const ShapeSpec& s = b.shape;
    if (s.kind == ShapeSpec::Kind::Box) e.particles += clippedExtent(scene, s.min, s.max).prod() / cell;
    if (s.kind == ShapeSpec::Kind::Sphere) e.particles += 4.0 / 3.0 * kPi * std::pow(s.radius, 3) / cell;
    // Mesh bodies are not counted: their volume is known only once the mesh is loaded.
  }
  for (const auto& em : scene.emitters) {
    const double duration = std::max(0.0, std::min(em.end, endTime) - em.start);
    if (em.kind == EmitterSpec::Kind::Jet) {
      e.particles += kPi * em.radius * em.radius * em.speed * duration / cell;
    } else {
      const double dropParticles = std::max(1.0, 4.0 / 3.0 * kPi * std::pow(em.dropRadius, 3) / cell);
      e.particles += em.rate * duration * dropParticles;
    }
  }
  e.particles = std::min(e.particles, 2 * domain.prod() / cell);  // nothing outside the domain survives
  for (const auto& w : scene.boundaries) {
    const ShapeSpec& s = w.shape;
    if (s.kind == ShapeSpec::Kind::Box) {
      const Vec3d x = s.max - s.min;
      e.boundarySamples += 2 * 2 * (x[0] * x[1] + x[1] * x[2] + x[2] * x[0]) / (dx * dx);  // two layers
    } else if (s.kind == ShapeSpec::Kind::Sphere) {
      e.boundarySamples += 4 * kPi * s.radius * s.radius / (dx * dx);
    } else {
      e.boundarySamples += 2 * (domain[0] * domain[1] + domain[1] * domain[2] + domain[2] * domain[0]) / (dx * dx);
    }
  }
  e.bytes = e.particles * kBytesPerParticle + e.boundarySamples * kBytesPerBoundarySample;
  return e;
}

double physicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && pageSize > 0 ? double(pages) * double(pageSize) : 0.0;
}

}  // namespace silt
