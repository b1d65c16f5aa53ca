#pragma once
// A scene as plain data in SI units, defaults resolved. Parsed and validated
// by parseScene (scene_parser.h); written back as run.json by sceneToJson.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "silt/core/types.h"

namespace silt {

using OrderedJson = nlohmann::ordered_json;

struct MaterialSpec {
  std::string name;
  std::string type = "fluid";
  double density = 1000;    // rest density, kg/m^3
  double viscosity = 1e-6;  // kinematic viscosity, m^2/s
  // sand
  double frictionAngle = 33;  // degrees: the Mohr-Coulomb angle, tau = p tan(angle) + c in simple shear
  double cohesionDry = 0;       // Pa, Mohr-Coulomb shear cohesion c of dry sand
  double cohesionWet = 0;       // Pa, c at the ideal saturation
  double idealSaturation = 0.4; // S', where cohesion peaks
  double porosity = 0.4;        // phi
  double permeability = 1e-10;  // K, m^2
  double capillaryPressure = 4000;  // k_p, Pa: drives water from wet to dry sand
  double mudViscosity = 5;      // mu, Pa s: mixture viscosity at full saturation
  double oversaturationPressure = 40000;  // k_o, Pa: pushes water out of sand above S = 1
  double emissionThreshold = 0.05;  // delta_e: surface sand above S = 1 + delta_e emits water particles
  double absorptionRate = 20;   // k_abs, 1/s: how fast touching water soaks in
  // u_abs, m/s; when > 0, k_abs = u_abs / dx, so the water soaked up per unit
  // of contact area does not depend on the particle spacing.
  double absorptionSpeed = 0;
  double bedFriction = 0.003;  // C_f: the skin friction rho_w C_f |u| u of water flowing over the bed
  double grainDiameter = 5e-4;  // d, m: the grains' size in Shields' threshold (porous/drag.h)
  double clusterRange = 0.9;  // h' as a fraction of the support radius h_s
  std::string granularModel = "ld09";  // "ld09" or "druckerPrager" (granular/plastic_stress.h)
};

// Scale, then rotate (degrees about x, then y, then z), then translate.
// The keys of a "box" object (the domain, a box shape, a rain emitter's box).
struct BoxSpec {
  Vec3d min{0, 0, 0}, max{0, 0, 0};
};

struct Transform {
  Vec3d scale{1, 1, 1};
  Vec3d rotateDegrees{0, 0, 0};
  Vec3d translate{0, 0, 0};
  Vec3d apply(const Vec3d& p) const;
};

struct ShapeSpec {
  enum class Kind { Box, Sphere, Mesh, Plane };
  Kind kind = Kind::Box;
  Vec3d min{0, 0, 0}, max{0, 0, 0};      // box
  Vec3d center{0, 0, 0};                 // sphere
  double radius = 0;                     // sphere
  std::string meshFile;                  // mesh, as written in the scene
  std::string meshPath;                  // mesh, resolved path that exists
  Transform transform;                   // mesh
  Vec3d point{0, 0, 0}, normal{0, 1, 0}; // plane
};

struct BodySpec {
  MaterialIndex material = 0;
  ShapeSpec shape;
  Vec3d velocity{0, 0, 0};
  double saturation = 0;  // sand bodies: initial saturation S
};

struct EmitterSpec {
  enum class Kind { Jet, Rain };
  Kind kind = Kind::Jet;
  MaterialIndex material = 0;
  double start = 0, end = 1e30;
  // jet
  Vec3d center{0, 0, 0}, direction{0, -1, 0};
  double radius = 0.01, speed = 1;
  // rain
  Vec3d boxMin{0, 0, 0}, boxMax{0, 0, 0};
  double rate = 100;        // drops per second
  double dropRadius = 0.003;
  Vec3d dropVelocity{0, 0, 0};
};

struct BoundarySpec {
  ShapeSpec shape;
  std::vector<std::string> openFaces;  // box faces left open: -x +x -y +y -z +z ("top" = +y)
  std::vector<std::string> slipFaces;  // box faces without friction (symmetry planes of a wider flow)
  std::vector<std::string> drainFaces;  // box faces that drain the sand's pore water at p_w = 0
  double friction = 0;                 // Akinci boundary viscosity coefficient sigma_b
  double sandFriction = 0.6;           // Coulomb coefficient between sand and this wall
  double stickiness = 0;               // m/s^2: peak pull on damp sand (CBP05 sec. 3.2, scaled by c(S)/c_wet)
};

struct SimulationSpec {
  double particleSpacing = 0.01;
  double endTime = 1;
  Vec3d gravity{0, -9.81, 0};
  double settleTime = 0;  // s: the bodies settle, damped, before t = 0 (sim/settle.h)
  double maxTimeStep = 1e-3;
  double minTimeStep = 1e-8;
  double maxDensityError = 0.5;  // a particle denser than (1 + this) rho_0 stops the run (exit 3)
  double cfl = 0.4;
  std::string pressureSolver = "wcsph";  // "wcsph" or "dfsph" (fluid/pressure_solver.h)
  double densityTolerance = 5e-4;       // DFSPH: mean compression at which the density solve stops
  double divergenceTolerance = 1e-3;    // DFSPH: mean dt Drho/Dt / rho_0 at which the divergence solve stops
  int maxPressureIterations = 100;      // DFSPH: iteration cap of each solve
  std::string pressureAcceleration = "none";  // DFSPH: "none" (relaxed Jacobi) or "chebyshev"
  std::string viscositySolver = "explicit";  // "explicit" or "implicit" (fluid/viscosity_solver.h)
  double viscosityTolerance = 1e-3;          // implicit: residual over the first at which the solve stops
  int maxViscosityIterations = 100;          // implicit: iteration cap per step
  double granularTolerance = 0.01;  // druckerPrager: mean sqrt(J2(D)) of static sand, 1/s, at which the stress solve stops
  int granularIterations = 50;      // druckerPrager: iteration cap per step
  std::string granularAcceleration = "none";  // druckerPrager: "none" (plain projected Jacobi) or "nesterov"
  std::string granularCoupling = "joint";     // druckerPrager with dfsph: "joint" or "sequential" (sim/stages.cpp)
  std::string interphaseDrag = "none";  // "none", "darcyForchheimer" or "bedShear" (porous/drag.h)
  std::string effectiveStress = "none";  // "none" or "terzaghi" (porous/pore_pressure.h)
  double porePressureTolerance = 1e-3;  // terzaghi: |r| / |b| at which the pore-pressure solve stops
  int porePressureIterations = 200;     // terzaghi: iteration cap per step
  double speedOfSound = 0;   // 0: derived from expectedMaxSpeed
  double expectedMaxSpeed = 0;  // 0: estimated from the scene (sqrt(2 g H), emitter speeds)
  double xsph = 0;
  double artificialViscosity = 0.02;  // alpha (BT07); damps acoustic noise of WCSPH
  int seed = 1;
  int reorderEvery = 10;
  double minFluidMass = 0.1;  // fraction of a full particle's mass under which a soaking water particle is removed
};

struct OutputSpec {
  double fps = 30;
  std::vector<std::string> formats{"vtu", "ply"};
  int checkpointEvery = 10;  // frames between checkpoints (0: none); also on SIGINT/SIGTERM
  bool surfaces = false;     // per frame: water and sand meshes, their level sets (.vdb) and the grains
  std::vector<std::string> surfaceFormats{"ply"};  // meshes: "ply" (binary), "obj"
  double surfaceVoxel = 0;   // m; 0 = particleSpacing / 2
  int surfaceSmoothing = 1;  // Gaussian smoothing passes of the colour field
  int grainsPerParticle = 10;
  bool preview = true;       // preview.png of the last frame at the end of `silt run`
};

// The view of renders; not given: framed on the domain.
struct CameraSpec {
  bool given = false;
  Vec3d position{0, 0, 1}, lookAt{0, 0, 0};
  double fov = 40;  // vertical, degrees
};

struct Scene {
  std::string file;  // the scene file as given, for messages
  SimulationSpec simulation;
  Vec3d domainMin{-1, -1, -1}, domainMax{1, 1, 1};
  std::vector<MaterialSpec> materials;
  std::vector<BodySpec> bodies;
  std::vector<EmitterSpec> emitters;
  std::vector<BoundarySpec> boundaries;
  OutputSpec output;
  CameraSpec camera;
};

// The scene with every default filled in, as run.json records it.
OrderedJson sceneToJson(const Scene& scene);

}  // namespace silt
