#pragma once
// `silt render DIR` and `silt surface DIR`, and the preview.png that ends a
// `silt run`: frames read back from a run folder, turned into pictures and
// surfaces.
#include <array>
#include <string>
#include <vector>

#include "silt/io/frame.h"
#include "silt/render/camera.h"
#include "silt/render/image.h"
#include "silt/scene/scene.h"

namespace silt {

// What the visual stages need to know of a scene.
struct VisualScene {
  Scene scene;
  std::vector<bool> isSand;  // per material
  int waterMaterial = -1;    // the first fluid material
  std::vector<std::array<std::array<float, 3>, 3>> meshTriangles;  // mesh boundaries, for the pictures
};
VisualScene makeVisualScene(const Scene& scene);

// The box that the automatic camera frames, clipped to the domain: the
// particles of the given frame, the emitters, sphere and mesh boundaries (box
// boundaries only when there is nothing else).
void framingBounds(const VisualScene& v, const Frame& frame, Vec3d& lo, Vec3d& hi);
// The union of the boxes of two frames (a run's first and last), so that the
// view holds the action from start to end.
void framingBounds(const VisualScene& v, const Frame& first, const Frame& last, Vec3d& lo, Vec3d& hi);

Image renderPreviewFrame(const VisualScene& v, const Camera& camera, const Frame& frame);

// Writes the run's surfaces of one frame into dir: surface_water_NNNNNN.ply,
// surface_sand_NNNNNN.ply (and .obj), levelset_NNNNNN.vdb, grains_NNNNNN.ply.
// Returns the seconds spent meshing.
double writeFrameSurfaces(const VisualScene& v, const Frame& frame, const std::string& dir);

struct RenderOptions {
  std::string runDir;
  std::string camera;             // JSON, as the scene's "camera" key; empty: the scene's or automatic
  std::string quality = "preview";  // or "final" (POV-Ray)
  bool video = false;
  int width = 640, height = 480;
  std::string frames;  // "A:B", "A:", ":B", "last"; empty: all
  bool quiet = false;
};
// Renders DIR/render/frame_NNNNNN.png (and video.mp4). Returns the exit code.
int renderRun(const RenderOptions& options);

struct SurfaceOptions {
  std::string runDir;
  std::string frames;
  double voxel = -1;   // < 0: the scene's output.surfaceVoxel
  int smoothing = -1;  // < 0: the scene's output.surfaceSmoothing
  bool obj = false;
  bool quiet = false;
};
int surfaceRun(const SurfaceOptions& options);

}  // namespace silt
