#include "silt/render/preview.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace silt {
namespace {

struct Buffers {
  int width, height;
  std::vector<float> depth;                  // nearest opaque surface
  std::vector<std::array<float, 3>> colour;  // its shaded colour
  std::vector<float> waterDepth;             // nearest water in front of it
  std::vector<float> waterShade;             // lighting of that water
  std::vector<std::uint16_t> waterLayers;    // how many water splats lie in front of the opaque surface
};

const Vec3d kLight = Vec3d(-0.45, 0.75, -0.5).normalized();  // camera space, from upper left, towards the viewer

// Calls f(pixel index, lambert, depth) over the splat of a sphere.
template <typename F>
void splat(const Camera& camera, double focal, const std::array<float, 3>& centre, double radius, int width,
           int height, F&& f) {
  const Vec3d c = camera.toCamera(Vec3d(centre[0], centre[1], centre[2]));
  if (c.z() <= radius) return;
  const double px = 0.5 * width + focal * c.x() / c.z(), py = 0.5 * height - focal * c.y() / c.z();
  const double rp = std::max(0.6, focal * radius / c.z());
  const int x0 = std::max(0, int(std::floor(px - rp))), x1 = std::min(width - 1, int(std::ceil(px + rp)));
  const int y0 = std::max(0, int(std::floor(py - rp))), y1 = std::min(height - 1, int(std::ceil(py + rp)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double dx = (x + 0.5 - px) / rp, dy = (y + 0.5 - py) / rp, d2 = dx * dx + dy * dy;
      if (d2 > 1) continue;
      const double nz = std::sqrt(1 - d2);
      const Vec3d normal(dx, -dy, -nz);  // towards the camera
      f(std::size_t(y) * width + x, std::max(0.0, normal.dot(kLight)), float(c.z() - radius * nz));
    }
}

}  // namespace

std::array<std::uint8_t, 3> backgroundColour(int y, int height) {
  const double t = height > 1 ? double(y) / (height - 1) : 0;  // 0 top, 1 bottom
  const double top[3] = {0.80, 0.86, 0.93}, bottom[3] = {0.52, 0.55, 0.60};
  std::array<std::uint8_t, 3> c;
  for (int a = 0; a < 3; ++a) c[a] = std::uint8_t(std::lround(255 * (top[a] + t * (bottom[a] - top[a]))));
  return c;
}

Image renderPreview(const Camera& camera, const PreviewScene& scene) {
  const int w = camera.width, h = camera.height;
  const std::size_t pixels = std::size_t(w) * h;
  const float far = std::numeric_limits<float>::infinity();
  Buffers b{w, h, std::vector<float>(pixels, far), std::vector<std::array<float, 3>>(pixels),
            std::vector<float>(pixels, far), std::vector<float>(pixels, 0), std::vector<std::uint16_t>(pixels, 0)};
  const double focal = camera.focalPixels();
  auto opaque = [&](const std::array<float, 3>& centre, double radius, const std::array<float, 3>& albedo) {
    splat(camera, focal, centre, radius, w, h, [&](std::size_t p, double lambert, float depth) {
      if (depth >= b.depth[p]) return;
      b.depth[p] = depth;
      const float shade = float(0.38 + 0.62 * lambert);
      b.colour[p] = {albedo[0] * shade, albedo[1] * shade, albedo[2] * shade};
    });
  };
  // The floor, ray-cast per pixel: a light grey checkerboard of 5 cm squares, lit from above.
  if (scene.floor.present) {
    const Vec3d forward = (camera.lookAt - camera.position).normalized();
    // Row k of the camera basis: world axis k seen in camera space.
    const Vec3d toRight = camera.toCamera(camera.position + Vec3d::UnitX()),
                toUp = camera.toCamera(camera.position + Vec3d::UnitY()),
                toFront = camera.toCamera(camera.position + Vec3d::UnitZ());
    const double floorLight = 0.38 + 0.62 * std::max(0.0, kLight.dot(toUp));  // the floor's normal is world +y
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        // The ray through the pixel, camera space then world space (the rows of the basis).
        const Vec3d c((x + 0.5 - 0.5 * w) / focal, -(y + 0.5 - 0.5 * h) / focal, 1.0);
        const Vec3d d(c.dot(toRight), c.dot(toUp), c.dot(toFront));
        if (std::abs(d.y()) < 1e-12) continue;
        const double t = (scene.floor.height - camera.position.y()) / d.y();
        if (t <= 0) continue;
        const Vec3d hit = camera.position + t * d;
        if (hit.x() < scene.floor.min[0] || hit.x() > scene.floor.max[0] || hit.z() < scene.floor.min[1] ||
            hit.z() > scene.floor.max[1])
          continue;
        const std::size_t p = std::size_t(y) * w + x;
        b.depth[p] = float(t * d.dot(forward));
        const bool dark = (int(std::floor(hit.x() / 0.05)) + int(std::floor(hit.z() / 0.05))) % 2 != 0;
        const float grey = (dark ? 0.62f : 0.70f) * float(floorLight);
        b.colour[p] = {grey, grey, grey * 1.02f};
      }
  }
  // Mesh boundaries: each triangle projected and filled with a depth test (barycentric, depth interpolated
  // in 1/z), Lambert-lit by its face normal turned towards the camera.
  for (const auto& tri : scene.triangles) {
    Vec3d c[3];
    bool behind = false;
    for (int k = 0; k < 3; ++k) {
      c[k] = camera.toCamera(Vec3d(tri[k][0], tri[k][1], tri[k][2]));
      behind = behind || c[k].z() <= 1e-6;
    }
    if (behind) continue;
    Vec3d normal = (c[1] - c[0]).cross(c[2] - c[0]);
    if (normal.norm() <= 0) continue;
    normal.normalize();
    if (normal.z() > 0) normal = -normal;  // towards the camera
    const float shade = float(0.38 + 0.62 * std::max(0.0, normal.dot(kLight)));
    double px[3], py[3];
    for (int k = 0; k < 3; ++k) {
      px[k] = 0.5 * w + focal * c[k].x() / c[k].z();
      py[k] = 0.5 * h - focal * c[k].y() / c[k].z();
    }
    const double area = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, int(std::floor(std::min({px[0], px[1], px[2]})))),
              x1 = std::min(w - 1, int(std::ceil(std::max({px[0], px[1], px[2]}))));
    const int y0 = std::max(0, int(std::floor(std::min({py[0], py[1], py[2]})))),
              y1 = std::min(h - 1, int(std::ceil(std::max({py[0], py[1], py[2]}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double qx = x + 0.5, qy = y + 0.5;
        const double b0 = ((px[1] - qx) * (py[2] - qy) - (px[2] - qx) * (py[1] - qy)) / area;
        const double b1 = ((px[2] - qx) * (py[0] - qy) - (px[0] - qx) * (py[2] - qy)) / area;
        const double b2 = 1 - b0 - b1;
        if (b0 < 0 || b1 < 0 || b2 < 0) continue;
        const float depth = float(1.0 / (b0 / c[0].z() + b1 / c[1].z() + b2 / c[2].z()));
        const std::size_t p = std::size_t(y) * w + x;
        if (depth >= b.depth[p]) continue;
        b.depth[p] = depth;
        b.colour[p] = {0.80f * shade, 0.80f * shade, 0.82f * shade};
      }
  }
  // Opaque first: grains and other particles; the order is the input order, so the image is deterministic.
  if (scene.grains)
    for (std::size_t k = 0; k < scene.grains->size(); ++k) {
      const auto& c = scene.grains->colour[k];
      opaque(scene.grains->position[k], scene.grains->radius[k], {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f});
    }
  for (const auto& x : scene.other) opaque(x, scene.otherRadius, {0.6f, 0.6f, 0.62f});
  // Water: the nearest splat in front of the opaque surface gives the shading, the count the thickness.
  for (const auto& x : scene.water)
    splat(camera, focal, x, scene.waterRadius, w, h, [&](std::size_t p, double lambert, float depth) {
      if (depth >= b.depth[p]) return;
      if (b.waterLayers[p] < 65535) ++b.waterLayers[p];
      if (depth < b.waterDepth[p]) {
        b.waterDepth[p] = depth;
        b.waterShade[p] = float(lambert);
      }
    });

  Image image;
  image.width = w;
  image.height = h;
  image.rgb.resize(3 * pixels);
  for (int y = 0; y < h; ++y) {
    const std::array<std::uint8_t, 3> sky = backgroundColour(y, h);
    for (int x = 0; x < w; ++x) {
      const std::size_t p = std::size_t(y) * w + x;
      float c[3];
      for (int a = 0; a < 3; ++a) c[a] = b.depth[p] < far ? b.colour[p][a] : sky[a] / 255.0f;
      if (b.waterLayers[p] > 0) {
        // Beer-Lambert-like: each layer of particles absorbs a part of what is behind.
        const float alpha = std::min(0.88f, 1.0f - std::pow(0.72f, float(b.waterLayers[p])));
        const float shade = 0.55f + 0.45f * b.waterShade[p];
        const float specular = std::pow(b.waterShade[p], 24.0f) * 0.6f;
        const float water[3] = {0.16f * shade + specular, 0.42f * shade + specular, 0.78f * shade + specular};
        for (int a = 0; a < 3; ++a) c[a] = (1 - alpha) * c[a] + alpha * water[a];
      }
      for (int a = 0; a < 3; ++a) image.rgb[3 * p + a] = std::uint8_t(std::lround(255 * std::clamp(c[a], 0.0f, 1.0f)));
    }
  }
  return image;
}

}  // namespace silt
