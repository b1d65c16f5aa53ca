#include "silt/render/camera.h"

#include <algorithm>
#include <cmath>

namespace silt {

Vec3d Camera::toCamera(const Vec3d& world) const {
  const Vec3d forward = (lookAt - position).normalized();
  Vec3d right = forward.cross(up);
  if (right.norm() < 1e-9) right = forward.cross(Vec3d(0, 0, 1));  // looking straight up or down
  right.normalize();
  const Vec3d trueUp = right.cross(forward);
  const Vec3d d = world - position;
  return {d.dot(right), d.dot(trueUp), d.dot(forward)};
}

double Camera::focalPixels() const { return 0.5 * height / std::tan(0.5 * fov * kPi / 180); }

Camera makeCamera(const CameraSpec& spec, const Vec3d& lo, const Vec3d& hi, int width, int height) {
  Camera c;
  c.width = width;
  c.height = height;
  c.fov = spec.fov;
  if (spec.given) {
    c.position = spec.position;
    c.lookAt = spec.lookAt;
    return c;
  }
  const Vec3d centre = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-6);
  // The bounding sphere fits the narrower of the two fields of view.
  const double halfVertical = 0.5 * c.fov * kPi / 180;
  const double halfHorizontal = std::atan(std::tan(halfVertical) * double(width) / height);
  const double distance = radius / std::sin(std::min(halfVertical, halfHorizontal));
  c.lookAt = centre;
  c.position = centre + distance * Vec3d(0.45, 0.55, 1.0).normalized();
  return c;
}

}  // namespace silt
