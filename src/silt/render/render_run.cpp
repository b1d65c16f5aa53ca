#include "silt/render/render_run.h"

#include "silt/render/external_program.h"

#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "silt/app/progress.h"
#include "silt/boundary/mesh.h"
#include "silt/io/atomic_file.h"
#include "silt/io/frame_reader.h"
#include "silt/render/povray.h"
#include "silt/render/preview.h"
#include "silt/scene/scene_parser.h"
#include "silt/surface/grains.h"
#include "silt/surface/surfaces.h"

namespace silt {
namespace fs = std::filesystem;

namespace {

std::string numbered(const std::string& stem, int frame, const std::string& extension) {
  char name[128];
  std::snprintf(name, sizeof name, "%s_%06d.%s", stem.c_str(), frame, extension.c_str());
  return name;
}

// "A:B", "A:", ":B", "N" or "last" over the frames there are.
std::vector<std::pair<int, std::string>> selectFrames(const std::vector<std::pair<int, std::string>>& all,
                                                      const std::string& spec) {
  if (spec.empty()) return all;
  if (spec == "last") return {all.back()};
  int first = all.front().first, last = all.back().first;
  try {
    const auto colon = spec.find(':');
    if (colon == std::string::npos) {
      first = last = std::stoi(spec);
    } else {
      if (colon > 0) first = std::stoi(spec.substr(0, colon));
      if (colon + 1 < spec.size()) last = std::stoi(spec.substr(colon + 1));
    }
  } catch (const std::exception&) {
    throw std::runtime_error("--frames " + spec + ": expected A:B, A:, :B, a frame number or last");
  }
  std::vector<std::pair<int, std::string>> out;
  for (const auto& f : all)
    if (f.first >= first && f.first <= last) out.push_back(f);
  if (out.empty())
    throw std::runtime_error("--frames " + spec + ": no frame in that range (the run has frames " +
                             std::to_string(all.front().first) + " to " + std::to_string(all.back().first) + ")");
  return out;
}

std::vector<std::array<float, 3>> positionsOf(const Frame& frame, const std::vector<float>& material,
                                              const std::function<bool(int)>& keep) {
  std::vector<std::array<float, 3>> out;
  for (std::size_t i = 0; i < frame.count; ++i)
    if (keep(material.empty() ? 0 : int(material[i])))
      out.push_back({frame.position[3 * i], frame.position[3 * i + 1], frame.position[3 * i + 2]});
  return out;
}

// The floor under the scene: the lowest closed bottom of a box container,
// spread a little beyond the box.
Floor floorOf(const VisualScene& v) {
  Floor f;
  for (const auto& b : v.scene.boundaries) {
    if (b.shape.kind != ShapeSpec::Kind::Box) continue;
    if (std::find(b.openFaces.begin(), b.openFaces.end(), "-y") != b.openFaces.end()) continue;
    const double height = b.shape.min.y() - 2 * v.scene.simulation.particleSpacing;  // under the wall's layers
    if (f.present && height >= f.height) continue;
    const Vec3d size = b.shape.max - b.shape.min;
    f.present = true;
    f.height = float(height);
    f.min[0] = float(b.shape.min.x() - 0.25 * size.x());
    f.min[1] = float(b.shape.min.z() - 0.25 * size.z());
    f.max[0] = float(b.shape.max.x() + 0.25 * size.x());
    f.max[1] = float(b.shape.max.z() + 0.25 * size.z());
  }
  return f;
}

}  // namespace

VisualScene makeVisualScene(const Scene& scene) {
  VisualScene v;
  v.scene = scene;
  for (const auto& b : scene.boundaries) {
    if (b.shape.kind != ShapeSpec::Kind::Mesh || b.shape.meshPath.empty()) continue;
    try {
      TriangleMesh mesh = readMesh(b.shape.meshPath);
      transformMesh(mesh, b.shape.transform);
      for (const auto& t : mesh.triangles) {
        std::array<std::array<float, 3>, 3> tri;
        for (int k = 0; k < 3; ++k)
          for (int a = 0; a < 3; ++a) tri[k][a] = float(mesh.vertices[t[k]][a]);
        v.meshTriangles.push_back(tri);
      }
    } catch (const std::exception&) {
      // A mesh gone since the run is left out of the pictures.
    }
  }
  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    v.isSand.push_back(scene.materials[m].type == "sand");
    if (v.waterMaterial < 0 && scene.materials[m].type == "fluid") v.waterMaterial = int(m);
  }
  return v;
}

void framingBounds(const VisualScene& v, const Frame& frame, Vec3d& lo, Vec3d& hi) {
  lo = Vec3d::Constant(1e30);
  hi = -lo;
  auto add = [&](const Vec3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  // What the action is: the particles, where the emitters put more, and the
  // obstacles (spheres, meshes) they meet. Box boundaries are containers,
  // mostly far larger than what moves in them: framed only when nothing else is.
  for (std::size_t i = 0; i < frame.count; ++i)
    add(Vec3d(frame.position[3 * i], frame.position[3 * i + 1], frame.position[3 * i + 2]));
  for (const auto& e : v.scene.emitters) {
    if (e.kind == EmitterSpec::Kind::Jet) add(e.center);
    else {
      add(e.boxMin);
      add(e.boxMax);
    }
  }
  for (const auto& b : v.scene.boundaries)
    if (b.shape.kind == ShapeSpec::Kind::Sphere) {
      add(b.shape.center.array() - b.shape.radius);
      add(b.shape.center.array() + b.shape.radius);
    }
  for (const auto& triangle : v.meshTriangles)  // the meshes makeVisualScene read
    for (const auto& corner : triangle) add(Vec3d(corner[0], corner[1], corner[2]));
  if ((lo.array() > hi.array()).any())
    for (const auto& b : v.scene.boundaries)
      if (b.shape.kind == ShapeSpec::Kind::Box) {
        add(b.shape.min);
        add(b.shape.max);
      }
  if ((lo.array() > hi.array()).any()) {
    lo = v.scene.domainMin;
    hi = v.scene.domainMax;
  }
  lo = lo.cwiseMax(v.scene.domainMin);
  hi = hi.cwiseMin(v.scene.domainMax);
}

void framingBounds(const VisualScene& v, const Frame& first, const Frame& last, Vec3d& lo, Vec3d& hi) {
  Vec3d lastLo, lastHi;
  framingBounds(v, first, lo, hi);
  framingBounds(v, last, lastLo, lastHi);
  lo = lo.cwiseMin(lastLo);
  hi = hi.cwiseMax(lastHi);
}

Image renderPreviewFrame(const VisualScene& v, const Camera& camera, const Frame& frame) {
  const double dx = v.scene.simulation.particleSpacing;
  const Grains grains = makeGrains(frame, v.isSand, dx, v.scene.output.grainsPerParticle);
  const std::vector<float> material = frameColumn(frame, "material");
  PreviewScene p;
  p.grains = &grains;
  p.water = positionsOf(frame, material, [&](int m) { return m == v.waterMaterial; });
  p.waterRadius = float(0.6 * dx);
  p.other = positionsOf(frame, material, [&](int m) {
    return m != v.waterMaterial && !(m >= 0 && std::size_t(m) < v.isSand.size() && v.isSand[m]);
  });
  p.otherRadius = float(0.55 * dx);
  p.floor = floorOf(v);
  p.triangles = v.meshTriangles;
  return renderPreview(camera, p);
}

double writeFrameSurfaces(const VisualScene& v, const Frame& frame, const std::string& dir) {
  const double start = omp_get_wtime();
  const OutputSpec& o = v.scene.output;
  const fs::path d(dir);
  const Surfaces s = buildSurfaces(frame, v.isSand, v.waterMaterial,
                                   {v.scene.simulation.particleSpacing, o.surfaceVoxel, o.surfaceSmoothing},
                                   (d / numbered("levelset", frame.index, "vdb")).string());
  const double seconds = omp_get_wtime() - start;
  for (const auto& format : o.surfaceFormats) {
    const bool ply = format == "ply";
    writeFileAtomically((d / numbered("surface_water", frame.index, format)).string(),
                        ply ? encodeMeshPly(s.water) : encodeMeshObj(s.water));
    writeFileAtomically((d / numbered("surface_sand", frame.index, format)).string(),
                        ply ? encodeMeshPly(s.sand) : encodeMeshObj(s.sand));
  }
  const Grains grains = makeGrains(frame, v.isSand, v.scene.simulation.particleSpacing, o.grainsPerParticle);
  writeFileAtomically((d / numbered("grains", frame.index, "ply")).string(), encodeGrainsPly(grains));
  return seconds;
}

int renderRun(const RenderOptions& options) {
  const std::string runJson = (fs::path(options.runDir) / "run.json").string();
  std::vector<std::string> overrides;
  if (!options.camera.empty()) overrides.push_back("camera=" + options.camera);
  const VisualScene v = makeVisualScene(loadRunScene(runJson, overrides));
  const auto all = listPlyFrames(options.runDir);
  const auto frames = selectFrames(all, options.frames);
  const bool final = options.quality == "final";
  if (final && !povrayAvailable())
    throw std::runtime_error("--quality final needs POV-Ray (Debian package povray; scripts/setup.sh installs it)");
  // One camera for every frame, framed on the first and the last, so the view does not jump.
  Vec3d lo, hi;
  framingBounds(v, readPlyFrame(all.front().second), readPlyFrame(all.back().second), lo, hi);
  const Camera camera = makeCamera(v.scene.camera, lo, hi, options.width, options.height);
  const fs::path out = fs::path(options.runDir) / "render";
  fs::create_directories(out);
  TaskProgress progress(final ? "render (POV-Ray)" : "render (preview)", frames.size(), options.quiet);
  const double start = omp_get_wtime();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame frame = readPlyFrame(frames[k].second);
    const std::string name = numbered("frame", frames[k].first, "png");
    if (!final) {
      writeFileAtomically((out / name).string(), encodePng(renderPreviewFrame(v, camera, frame)));
    } else {
      const double dx = v.scene.simulation.particleSpacing;
      const OutputSpec& o = v.scene.output;
      const Surfaces s = buildSurfaces(frame, v.isSand, v.waterMaterial, {dx, o.surfaceVoxel, o.surfaceSmoothing});
      const Grains grains = makeGrains(frame, v.isSand, dx, o.grainsPerParticle);
      const std::string stem = "pov_" + std::to_string(frames[k].first);
      writeFileAtomically((out / (stem + ".pov")).string(), writePovScene(camera, grains, s, floorOf(v), v.meshTriangles));
      const std::string error = runPovray(out.string(), stem, camera, true);
      if (!error.empty()) throw std::runtime_error((out / (stem + ".pov")).string() + ": " + error);
      fs::rename(out / (stem + ".png"), out / name);  // complete: povray wrote it before exiting
      fs::rename(out / (stem + ".pov"), out / numbered("frame", frames[k].first, "pov"));
    }
    progress.update(k + 1, omp_get_wtime() - start);
  }
  progress.finish();
  if (!options.quiet)
    std::fprintf(stderr, "render: %zu frames in %s (%.2f s per frame)\n", frames.size(), out.string().c_str(),
                 (omp_get_wtime() - start) / double(frames.size()));
  if (options.video) {
    if (!programOnPath("ffmpeg"))
      throw std::runtime_error("--video needs ffmpeg (Debian package ffmpeg; scripts/setup.sh installs it)");
    char fps[32];
    std::snprintf(fps, sizeof fps, "%g", v.scene.output.fps);
    // Frames k at k / fps: the video plays in simulated time.
    const std::vector<std::string> argv{"ffmpeg", "-y", "-loglevel", "error", "-framerate", fps, "-start_number",
                                        std::to_string(frames.front().first), "-i", "frame_%06d.png", "-frames:v",
                                        std::to_string(frames.size()), "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                        "-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4", "video.tmp.mp4"};
    if (runProgram(argv, {out.string(), ""}) != 0)
      throw std::runtime_error("ffmpeg failed to write " + (out / "video.mp4").string());
    fs::rename(out / "video.tmp.mp4", out / "video.mp4");  // whole, or not there
    if (!options.quiet) std::fprintf(stderr, "render: %s\n", (out / "video.mp4").string().c_str());
  }
  return 0;
}

int surfaceRun(const SurfaceOptions& options) {
  const std::string runJson = (fs::path(options.runDir) / "run.json").string();
  std::vector<std::string> overrides;
  if (options.voxel >= 0) overrides.push_back("output.surfaceVoxel=" + std::to_string(options.voxel));
  if (options.smoothing >= 0) overrides.push_back("output.surfaceSmoothing=" + std::to_string(options.smoothing));
  if (options.obj) overrides.push_back("output.surfaceFormats=[\"ply\",\"obj\"]");
  const VisualScene v = makeVisualScene(loadRunScene(runJson, overrides));
  const auto frames = selectFrames(listPlyFrames(options.runDir), options.frames);
  TaskProgress progress("surfaces", frames.size(), options.quiet);
  const double start = omp_get_wtime();
  double meshing = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    meshing += writeFrameSurfaces(v, readPlyFrame(frames[k].second), options.runDir);
    progress.update(k + 1, omp_get_wtime() - start);
  }
  progress.finish();
  if (!options.quiet)
    std::fprintf(stderr, "surfaces: %zu frames in %s, %.2f s meshing per frame\n", frames.size(),
                 options.runDir.c_str(), meshing / double(frames.size()));
  return 0;
}

}  // namespace silt
