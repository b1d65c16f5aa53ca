#pragma once
// The built-in preview renderer: needs nothing but the frame. Sand grains are
// splatted as lit sphere impostors with a depth buffer, coloured by
// saturation; water particles are splatted behind them into a translucent
// blue layer whose opacity grows with the water's thickness.
#include <array>
#include <vector>

#include "silt/render/camera.h"
#include "silt/render/image.h"
#include "silt/surface/grains.h"

namespace silt {

struct PreviewScene {
  const Grains* grains = nullptr;
  std::vector<std::array<float, 3>> water;  // water particle centres
  float waterRadius = 0.005f;               // splat radius, m
  std::vector<std::array<float, 3>> other;  // particles of other materials (grey)
  float otherRadius = 0.005f;
  Floor floor;
  // Mesh boundaries (the bunny), drawn opaque light grey.
  std::vector<std::array<std::array<float, 3>, 3>> triangles;
};

// The background colour at pixel row y (a vertical gradient), for tests.
std::array<std::uint8_t, 3> backgroundColour(int y, int height);

Image renderPreview(const Camera& camera, const PreviewScene& scene);

}  // namespace silt
