#include "silt/render/povray.h"

#include "silt/render/external_program.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace silt {
namespace {

constexpr int kLevels = 16;  // saturation is quantised into this many textures

int level(float saturation) { return std::clamp(int(std::lround(saturation * (kLevels - 1))), 0, kLevels - 1); }

// POV-Ray is left-handed; silt is right-handed: z is mirrored on the way out.
void vec(std::string& out, double x, double y, double z) {
  char b[96];
  std::snprintf(b, sizeof b, "<%.6g,%.6g,%.6g>", x, y, -z);
  out += b;
}

void mesh2(std::string& out, const SurfaceMesh& m, bool perVertexTextures) {
  out += "mesh2 {\n vertex_vectors { " + std::to_string(m.vertices.size());
  for (const auto& v : m.vertices) {
    out += ",";
    vec(out, v[0], v[1], v[2]);
  }
  out += " }\n";
  if (perVertexTextures) {
    out += " texture_list { " + std::to_string(kLevels);
    for (int k = 0; k < kLevels; ++k) out += ", texture { SandSurface" + std::to_string(k) + " }";
    out += " }\n";
  }
  out += " face_indices { " + std::to_string(m.triangles.size());
  char b[96];
  for (const auto& t : m.triangles) {
    // Mirroring z flips the winding; POV-Ray does not care for closed meshes, but keep it outward.
    std::snprintf(b, sizeof b, ",<%u,%u,%u>", t[0], t[2], t[1]);
    out += b;
    if (perVertexTextures) {
      std::snprintf(b, sizeof b, ",%d,%d,%d", level(m.saturation[t[0]]), level(m.saturation[t[2]]),
                    level(m.saturation[t[1]]));
      out += b;
    }
  }
  out += " }\n";
}

}  // namespace

std::string writePovScene(const Camera& camera, const Grains& grains, const Surfaces& surfaces, const Floor& floor,
                          const std::vector<std::array<std::array<float, 3>, 3>>& obstacles) {
  std::string out = "// silt final render (POV-Ray 3.7)\n#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n";
  const double aspect = double(camera.width) / camera.height;
  const double horizontal = 2 * std::atan(std::tan(0.5 * camera.fov * kPi / 180) * aspect) * 180 / kPi;
  out += "camera { perspective location ";
  vec(out, camera.position.x(), camera.position.y(), camera.position.z());
  out += " look_at ";
  vec(out, camera.lookAt.x(), camera.lookAt.y(), camera.lookAt.z());
  char b[200];
  std::snprintf(b, sizeof b, " right x*%.6g up y angle %.6g sky <0,1,0> }\n", aspect, horizontal);
  out += b;
  out += "background { color rgb <0.80,0.86,0.93> }\n";
  const Vec3d toCamera = (camera.position - camera.lookAt);
  const Vec3d key = camera.lookAt + toCamera.norm() * Vec3d(-0.6, 1.4, 0.8), fill = camera.position;
  out += "light_source { ";
  vec(out, key.x(), key.y(), key.z());
  out += " color rgb 1.0 }\nlight_source { ";
  vec(out, fill.x(), fill.y(), fill.z());
  out += " color rgb 0.35 shadowless }\n";
  if (floor.present) {
    out += "box { ";
    vec(out, floor.min[0], floor.height - 0.01, floor.min[1]);
    out += ", ";
    vec(out, floor.max[0], floor.height, floor.max[1]);
    out += " pigment { checker rgb 0.70 rgb 0.62 scale 0.05 } finish { diffuse 0.8 } }\n";
  }
  if (!obstacles.empty()) {
    out += "mesh {\n";
    for (const auto& t : obstacles) {
      out += " triangle { ";
      vec(out, t[0][0], t[0][1], t[0][2]);
      out += ", ";
      vec(out, t[1][0], t[1][1], t[1][2]);
      out += ", ";
      vec(out, t[2][0], t[2][1], t[2][2]);
      out += " }\n";
    }
    out += " pigment { rgb <0.80,0.80,0.82> } finish { diffuse 0.8 }\n}\n";
  }
  // Sand colours by saturation level: grains opaque; the surface transparent where dry.
  for (int k = 0; k < kLevels; ++k) {
    const float s = float(k) / (kLevels - 1);
    const std::array<float, 3> c = sandColour(s);
    std::snprintf(b, sizeof b, "#declare Grain%d = texture { pigment { rgb <%.4f,%.4f,%.4f> } finish { diffuse 0.8 } }\n",
                  k, c[0], c[1], c[2]);
    out += b;
    std::snprintf(b, sizeof b,
                  "#declare SandSurface%d = texture { pigment { rgbt <%.4f,%.4f,%.4f,%.4f> } finish { diffuse 0.8 } }\n",
                  k, c[0], c[1], c[2], 1.0f - s);
    out += b;
  }
  if (grains.size() > 0) {
    out += "union {\n";
    for (std::size_t k = 0; k < grains.size(); ++k) {
      out += " sphere { ";
      vec(out, grains.position[k][0], grains.position[k][1], grains.position[k][2]);
      std::snprintf(b, sizeof b, ", %.5g texture { Grain%d } }\n", grains.radius[k], level(grains.saturation[k]));
      out += b;
    }
    out += "}\n";
  }
  if (!surfaces.sand.triangles.empty()) {
    mesh2(out, surfaces.sand, true);
    out += "}\n";
  }
  if (!surfaces.water.triangles.empty()) {
    mesh2(out, surfaces.water, false);
    out += " material { texture { pigment { rgbf <0.80,0.92,1.0,0.92> } finish { specular 0.7 roughness 0.01 "
           "reflection { 0.05, 0.6 fresnel on } conserve_energy } }\n"
           "  interior { ior 1.33 fade_distance 0.05 fade_power 1001 fade_color <0.3,0.55,0.8> } }\n}\n";
  }
  return out;
}

std::string runPovray(const std::string& dir, const std::string& name, const Camera& camera, bool antialias) {
  // POV-Ray's default I/O restrictions allow the working folder: run it there, with relative names.
  const std::string log = name + ".log";
  std::vector<std::string> argv{"povray", "+I" + name + ".pov", "+O" + name + ".png", "+FN",
                                "+W" + std::to_string(camera.width), "+H" + std::to_string(camera.height), "-D", "-V"};
  if (antialias) argv.insert(argv.end(), {"+A0.3", "+AM2", "+R2"});
  else argv.push_back("-A");
  const int status = runProgram(argv, {dir, log});
  const std::filesystem::path png = std::filesystem::path(dir) / (name + ".png");
  if (status == 0 && std::filesystem::exists(png)) {
    std::filesystem::remove(std::filesystem::path(dir) / log);
    return "";
  }
  std::ifstream in(std::filesystem::path(dir) / log);
  std::stringstream text;
  text << in.rdbuf();
  std::string tail = text.str();
  if (tail.size() > 800) tail = tail.substr(tail.size() - 800);
  return "povray failed (status " + std::to_string(status) + "): " + tail;
}

bool povrayAvailable() { return programOnPath("povray"); }

}  // namespace silt
