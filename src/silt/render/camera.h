#pragma once
// A pinhole camera for the renders: from the scene's "camera" key, or framed
// automatically on what the scene holds.
#include "silt/core/types.h"
#include "silt/scene/scene.h"

namespace silt {

struct Camera {
  Vec3d position{0, 0, 1}, lookAt{0, 0, 0}, up{0, 1, 0};
  double fov = 40;  // vertical, degrees
  int width = 640, height = 480;

  // Camera space: x right, y up, z the distance along the view direction.
  Vec3d toCamera(const Vec3d& world) const;
  double focalPixels() const;  // pixels per unit of x / z
};

// A floor to stand the picture on: the plane y = height over [min, max] in x and z.
struct Floor {
  bool present = false;
  float height = 0;
  float min[2] = {0, 0}, max[2] = {0, 0};
};

// The scene's camera if it gives one; else one that looks at the box
// [lo, hi] from the front, right and above and sees all of it.
Camera makeCamera(const CameraSpec& spec, const Vec3d& lo, const Vec3d& hi, int width, int height);

}  // namespace silt
