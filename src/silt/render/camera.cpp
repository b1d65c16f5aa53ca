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
  // Looking at the box's centre from a fixed direction, as close as the box's
  // eight corners allow with a 6 % margin on each side: the picture is filled
  // by what is framed, not by its bounding sphere.
  const Vec3d centre = 0.5 * (lo + hi);
  const Vec3d towardsCamera = Vec3d(0.45, 0.55, 1.0).normalized();
  c.lookAt = centre;
  c.position = centre + towardsCamera;  // for the basis; the distance follows
  const double tanVertical = 0.94 * std::tan(0.5 * c.fov * kPi / 180);
  const double tanHorizontal = tanVertical * double(width) / height;
  double distance = 1e-6;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3d p((corner & 1) ? hi[0] : lo[0], (corner & 2) ? hi[1] : lo[1], (corner & 4) ? hi[2] : lo[2]);
    // Camera coordinates of the corner with the camera at the centre, then
    // the distance back along towardsCamera that puts it inside the frame.
    const Vec3d q = c.toCamera(p + (c.position - centre));
    const double along = (p - centre).dot(towardsCamera);
    distance = std::max({distance, std::abs(q.x()) / tanHorizontal + along, std::abs(q.y()) / tanVertical + along,
                         along + 1e-6});
  }
  c.position = centre + distance * towardsCamera;
  return c;
}

}  // namespace silt
