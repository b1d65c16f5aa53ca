#pragma once
// The final-quality render, as in the paper (section 4): a POV-Ray scene per
// frame with the sand as small spheres (the grains), the water surface as a
// refractive mesh and the sand surface faded in by saturation (transparent
// where dry, so the grains show; opaque dark brown where wet).
#include <array>
#include <string>
#include <vector>

#include "silt/render/camera.h"
#include "silt/surface/grains.h"
#include "silt/surface/surfaces.h"

namespace silt {

// obstacles: mesh boundaries (the bunny), drawn light grey.
std::string writePovScene(const Camera& camera, const Grains& grains, const Surfaces& surfaces, const Floor& floor = {},
                          const std::vector<std::array<std::array<float, 3>, 3>>& obstacles = {});

// Runs povray on dir/name.pov, writing dir/name.png (width x height from the
// camera). Returns "" on success, else what went wrong (povray's log tail).
std::string runPovray(const std::string& dir, const std::string& name, const Camera& camera, bool antialias);

// True where a povray executable answers on the PATH.
bool povrayAvailable();

}  // namespace silt
