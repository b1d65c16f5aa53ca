#include "silt/scene/scene_schema.h"

#include <charconv>
#include <initializer_list>
#include <cmath>

namespace silt {
namespace {
constexpr double kHugeValue = 1e30;  // "≥ 0": no upper bound
}  // namespace

const std::vector<KeySpec<SimulationSpec>>& simulationKeys() {
  using S = SimulationSpec;
  static const std::vector<KeySpec<S>> keys = {
      {"particleSpacing", "m", &S::particleSpacing, 1e-5, 10, "[1e-5, 10]", {},
       "Δx, the lattice spacing of bodies and emitters. The kernel support is h_s = 2Δx"},
      {"endTime", "s", &S::endTime, 0, 1e7, "≥ 0", {}, "simulated time"},
      {"gravity", "m/s²", &S::gravity, 0, 0, "any", {}, ""},
      {"settleTime", "s", &S::settleTime, 0, 100, "[0, 100]", {},
       "before t = 0 the bodies settle for this long under gravity, with damped velocities, no emitters and no "
       "water flow, and the shot starts at rest from the packing they reach, without the lattice start's "
       "acoustic ringing. Bodies not held by walls flow meanwhile (docs/model.md, \"A quiet start\")"},
      {"maxTimeStep", "s", &S::maxTimeStep, 1e-9, 1, "[1e-9, 1]", {}, "upper bound of the adaptive Δt"},
      {"minTimeStep", "s", &S::minTimeStep, 1e-15, 1e-2, "[1e-15, 1e-2]", {},
       "if Δt falls below it, the run stops with exit code 3"},
      {"maxDensityError", "–", &S::maxDensityError, 1e-3, 100, "[1e-3, 100]", {},
       "if a particle's density exceeds its rest density by this fraction, the run stops in the density stage "
       "with exit code 3, naming the particle (WCSPH normally stays within a few %)"},
      {"cfl", "–", &S::cfl, 1e-3, 1, "[1e-3, 1]", {},
       "Δt ≤ cfl · h / (c + v_max) with `wcsph`, Δt ≤ cfl · h / v_max with `dfsph`"},
      {"pressureSolver", "–", &S::pressureSolver, 0, 0, "", {"wcsph", "dfsph"},
       "how the pressure is found: weakly compressible SPH with the Tait equation (bound by the acoustic CFL), or "
       "the implicit divergence-free SPH of Bender & Koschier (bound by the velocity CFL). `dfsph` is "
       "experimental: see docs/model.md, \"Pressure solvers\""},
      {"densityTolerance", "–", &S::densityTolerance, 1e-6, 0.1, "[1e-6, 0.1]", {},
       "`dfsph`: the constant-density solve stops when the mean predicted compression is under this fraction of "
       "the rest density"},
      {"divergenceTolerance", "–", &S::divergenceTolerance, 1e-6, 0.1, "[1e-6, 0.1]", {},
       "`dfsph`: the divergence-free solve stops when the mean density change per step, dt · max(0, Dρ/Dt) / ρ0, "
       "is under this"},
      {"maxPressureIterations", "–", &S::maxPressureIterations, 1, 10000, "[1, 10000]", {},
       "`dfsph`: the iteration cap of each solve"},
      {"pressureAcceleration", "–", &S::pressureAcceleration, 0, 0, "", {"none", "chebyshev"},
       "`dfsph`: `\"none\"` runs both solves' relaxed Jacobi iterations plain; `\"chebyshev\"` accelerates "
       "them (a third of the density iterations in fig. 4), and leaves a tank at rest's pressure gradient "
       "swinging by up to 7 % from frame to frame at the default tolerance (docs/model.md, \"Pressure solvers\")"},
      {"viscositySolver", "–", &S::viscositySolver, 0, 0, "", {"explicit", "implicit"},
       "how the Laplacian viscosity (water's and mud's) is applied: explicitly, which bounds the step by "
       "0.125 h²/ν_max (mud at 5 Pa s and Δx = 2.2 mm: 0.19 ms), or by backward Euler solved with conjugate "
       "gradients, which bounds nothing (docs/model.md, \"Viscosity\")"},
      {"viscosityTolerance", "–", &S::viscosityTolerance, 1e-8, 0.5, "[1e-8, 0.5]", {},
       "`implicit`: the solve stops when the residual is under this fraction of the first"},
      {"maxViscosityIterations", "–", &S::maxViscosityIterations, 1, 10000, "[1, 10000]", {},
       "`implicit`: the iteration cap per step"},
      {"granularTolerance", "1/s", &S::granularTolerance, 1e-6, 100, "[1e-6, 100]", {},
       "sand with `\"granularModel\": \"druckerPrager\"`: the stress solve stops when the mean shear rate √J2(D) "
       "left in the sand inside the yield surface is under this"},
      {"granularIterations", "–", &S::granularIterations, 1, 10000, "[1, 10000]", {},
       "sand with `\"granularModel\": \"druckerPrager\"`: the stress solve's iteration cap per step"},
      {"granularAcceleration", "–", &S::granularAcceleration, 0, 0, "", {"none", "nesterov"},
       "sand with `\"granularModel\": \"druckerPrager\"`: `\"none\"` runs the stress solve's projected Jacobi "
       "iterations plain; `\"nesterov\"` accelerates them (restarted when the residual grows), and diverged where "
       "water soaks a dry bed (docs/model.md, \"Sand that fails by stress\")"},
      {"granularCoupling", "–", &S::granularCoupling, 0, 0, "", {"joint", "sequential"},
       "sand with `\"granularModel\": \"druckerPrager\"` and `dfsph`: `\"joint\"` iterates the stress solve "
       "together with a correction of the constant-density pressure and the walls' contact and Coulomb friction, so "
       "that the stress, the pressure and the floor's friction hold at once; `\"sequential\"` solves the pressure "
       "first, then the wall friction and the stress, which lets static sand dilate at DFSPH's steps (docs/model.md, "
       "\"Sand that fails by stress\"). WCSPH's pressure is "
       "explicit, so with it both are the sequential solve"},
      {"interphaseDrag", "–", &S::interphaseDrag, 0, 0, "", {"none", "darcyForchheimer", "bedShear"},
       "momentum exchange between free water and sand: `\"darcyForchheimer\"`, the Darcy drag μ_w/K with "
       "Ergun's inertial term, per pair of water and sand particles, so that water flowing over and into sand "
       "carries it; `\"bedShear\"`, the skin friction τ_b = ρ_w C_f u² of water flowing over a bed at u (C_f the sand's "
       "`bedFriction`), on each water particle's share of the bed's area (docs/model.md, \"Drag between water and "
       "sand\"); `\"none\"`, LD09's coupling by pressure alone"},
      {"effectiveStress", "–", &S::effectiveStress, 0, 0, "", {"none", "terzaghi"},
       "`\"terzaghi\"`: the sand's friction and yield read the effective pressure p − p_w, p_w the pressure of the "
       "water in saturated pores, solved each step from Darcy's law (steady seepage: hydrostatic at rest), so "
       "saturated and submerged sand is weaker than dry sand under the same load (docs/model.md, \"Effective "
       "stress\"); `\"none\"`: the total pressure, as in LD09"},
      {"porePressureTolerance", "–", &S::porePressureTolerance, 1e-10, 0.1, "[1e-10, 0.1]", {},
       "`terzaghi`: the pore-pressure solve stops when its residual is under this share of its right side"},
      {"porePressureIterations", "–", &S::porePressureIterations, 1, 10000, "[1, 10000]", {},
       "`terzaghi`: the pore-pressure solve's iteration cap per step"},
      {"speedOfSound", "m/s", &S::speedOfSound, 0, 1e5, "[0, 1e5]", {}, "c. With 0, c = 10 · `expectedMaxSpeed`",
       "0 = auto"},
      {"expectedMaxSpeed", "m/s", &S::expectedMaxSpeed, 0, 1e4, "[0, 1e4]", {},
       "with 0: √(2 g H) for the highest fluid or emitter above the domain floor, combined with the fastest body or "
       "emitter speed",
       "0 = auto"},
      {"artificialViscosity", "–", &S::artificialViscosity, 0, 10, "[0, 10]", {},
       "α of the BT07 artificial viscosity, on approaching pairs. It damps WCSPH acoustic noise"},
      {"xsph", "–", &S::xsph, 0, 1, "[0, 1]", {}, "XSPH velocity smoothing ε"},
      {"seed", "–", &S::seed, 0, 2147483647, "[0, 2147483647]", {},
       "seeds every random choice (rain). Same seed, same result"},
      {"minFluidMass", "–", &S::minFluidMass, 0, 0.9, "[0, 0.9]", {},
       "a soaking water particle lighter than this fraction of a full particle is absorbed whole and removed"},
      {"reorderEvery", "steps", &S::reorderEvery, 1, 1000000, "[1, 1000000]", {},
       "how often particles are re-sorted along a Morton curve, for cache locality"},
  };
  return keys;
}

const std::vector<KeySpec<MaterialSpec>>& materialKeys() {
  using M = MaterialSpec;
  static const std::vector<KeySpec<M>> keys = {
      {"type", "–", &M::type, 0, 0, "", {"fluid", "sand"}, ""},
      {"density", "kg/m³", &M::density, 1, 1e5, "[1, 1e5]", {},
       "rest density ρ0 (for sand: the bulk density, e.g. 1600)", "required", false, true},
      {"viscosity", "m²/s", &M::viscosity, 0, 1e3, "[0, 1e3]", {}, "kinematic viscosity ν (water: 1e-6)",
       "1e-6 (fluid), 0 (sand)"},
      {"frictionAngle", "degrees", &M::frictionAngle, 0, 80, "[0, 80]", {},
       "sand only: the Mohr–Coulomb angle φ, so that τ = p tan φ + c in simple shear", nullptr, true},
      {"cohesionDry", "Pa", &M::cohesionDry, 0, 1e7, "[0, 1e7]", {},
       "sand only: the Mohr–Coulomb cohesion c of dry sand", nullptr, true},
      {"cohesionWet", "Pa", &M::cohesionWet, 0, 1e7, "[0, 1e7]", {},
       "sand only: c at the ideal saturation (LD09 eq. 6: linear from dry up to S', then down to 0 at S = 1)",
       nullptr, true},
      {"idealSaturation", "–", &M::idealSaturation, 0.01, 0.99, "[0.01, 0.99]", {},
       "sand only: S', where cohesion peaks. Above it, friction falls to 0 and mud viscosity rises", nullptr, true},
      {"porosity", "–", &M::porosity, 0.01, 0.95, "[0.01, 0.95]", {},
       "sand only: φ. The pores of a particle hold ρ_w φ Δx³ of water", nullptr, true},
      {"permeability", "m²", &M::permeability, 1e-20, 1e-3, "[1e-20, 1e-3]", {}, "sand only: K in Darcy's law",
       nullptr, true},
      {"capillaryPressure", "Pa", &M::capillaryPressure, 0, 1e8, "[0, 1e8]", {},
       "sand only: k_p, the pressure p(S) = k_p S that draws water into dry sand. Together with K it sets the "
       "diffusivity D = K k_p/(μ_w φ) (1e-3 m²/s with the defaults)",
       nullptr, true},
      {"mudViscosity", "Pa·s", &M::mudViscosity, 0, 1e5, "[0, 1e5]", {},
       "sand only: μ, the mixture viscosity at full saturation", nullptr, true},
      {"oversaturationPressure", "Pa", &M::oversaturationPressure, 0, 1e9, "[0, 1e9]", {},
       "sand only: k_o in the pore pressure p(S) = k_p S + k_o max(0, S − 1). It pushes water out of sand above "
       "S = 1, towards the surface, where it is emitted. With K it sets the Darcy substep, Δt ≤ 0.5h²/(3D) with "
       "D = K(k_p + k_o)/(μ_w φ)",
       nullptr, true},
      {"emissionThreshold", "–", &M::emissionThreshold, 0, 1, "[0, 1]", {},
       "sand only: δ_e. Surface sand above S = 1 + δ_e gathers the excess water (above S = 1) of itself and its "
       "neighbours, and gives it back as a water particle once that makes a full one",
       nullptr, true},
      {"absorptionRate", "1/s", &M::absorptionRate, 0, 1e4, "[0, 1e4]", {},
       "sand only: k_abs, how fast water particles touching unsaturated sand soak in", nullptr, true},
      {"absorptionSpeed", "m/s", &M::absorptionSpeed, 0, 100, "[0, 100]", {},
       "sand only, instead of `absorptionRate` (giving both is an error): k_abs = absorptionSpeed / "
       "particleSpacing, so the water taken up per unit of contact area is the same at any spacing (docs/model.md, "
       "\"The same soaking at any spacing\")",
       "unset", true},
      {"granularModel", "–", &M::granularModel, 0, 0, "", {"ld09", "druckerPrager"},
       "sand only: how sand yields. `ld09`: the paper's rigid test on σ_r = ρΔx²D/Δt and rigid clusters (its "
       "strength depends on the step). `druckerPrager`: a rigid-plastic stress with memory, solved each step "
       "within the Drucker–Prager surface √J2 ≤ sin φ p + cos φ c, independent of the step (docs/model.md, \"Sand "
       "that fails by stress\"). All sand materials of a scene use one model",
       nullptr, true},
      {"bedFriction", "–", &M::bedFriction, 0, 1, "[0, 1]", {},
       "sand only, with `interphaseDrag` `\"bedShear\"`: C_f, the bed's skin friction coefficient in τ_b = ρ_w C_f "
       "u² (0.002–0.005 for sand beds in open-channel flow)",
       nullptr, true},
      {"grainDiameter", "m", &M::grainDiameter, 1e-6, 0.1, "[1e-6, 0.1]", {},
       "sand only, with `interphaseDrag` `\"bedShear\"`: d, the grains' diameter. Where the bed's shear stress "
       "passes Shields' threshold θ_c (ρ_g − ρ_w) g d (θ_c from d, Soulsby & Whitehouse 1997), the top sand is "
       "entrained: it loses its cohesion and friction for the step",
       nullptr, true},
      {"clusterRange", "–", &M::clusterRange, 0.3, 1, "[0.3, 1]", {},
       "sand only, `ld09`: h' as a fraction of h_s. Rigid sand particles closer than h' move as one rigid cluster", nullptr,
       true},
  };
  return keys;
}

const std::vector<KeySpec<BodySpec>>& bodyKeys() {
  using B = BodySpec;
  static const std::vector<KeySpec<B>> keys = {
      {"velocity", "m/s", &B::velocity, 0, 0, "any", {}, "the body's initial velocity"},
      {"saturation", "–", &B::saturation, 0, 2, "[0, 2]", {},
       "sand bodies: the initial saturation S of the pores (above 1: oversaturated, the excess drains and is "
       "emitted)",
       nullptr, true},
  };
  return keys;
}

namespace {
// Every emitter's active window, then its type's keys.
std::vector<KeySpec<EmitterSpec>> withEmissionWindow(std::initializer_list<KeySpec<EmitterSpec>> typeKeys) {
  using E = EmitterSpec;
  std::vector<KeySpec<E>> keys = {
      {"start", "s", &E::start, 0, kHugeValue, "≥ 0", {}, "when it starts emitting"},
      {"end", "s", &E::end, 0, kHugeValue, "≥ 0", {}, "when it stops (≥ start)", "`simulation.endTime`"},
  };
  keys.insert(keys.end(), typeKeys);
  return keys;
}
}  // namespace

const std::vector<KeySpec<EmitterSpec>>& jetKeys() {
  using E = EmitterSpec;
  static const std::vector<KeySpec<E>> keys = withEmissionWindow({
      {"center", "m", &E::center, 0, 0, "any", {}, "the centre of the nozzle's disc", nullptr, false, true},
      {"direction", "–", &E::direction, 0, 0, "not zero", {}, "the jet's direction (normalized)", nullptr, false,
       true},
      {"radius", "m", &E::radius, 1e-6, 100, "[1e-6, 100]", {}, "the nozzle's radius", nullptr, false, true},
      {"speed", "m/s", &E::speed, 1e-6, 1e4, "[1e-6, 1e4]", {},
       "the stream's speed. The jet emits a lattice disc layer each time the previous layer has moved Δx, so the "
       "stream is continuous: the flux is ρ · (disc lattice area) · speed",
       nullptr, false, true},
  });
  return keys;
}

const std::vector<KeySpec<EmitterSpec>>& rainKeys() {
  using E = EmitterSpec;
  static const std::vector<KeySpec<E>> keys = withEmissionWindow({
      {"rate", "1/s", &E::rate, 0, 1e9, "[0, 1e9]", {},
       "drops per second, each starting at a uniform random place (from `simulation.seed`) in the emitter's `box`",
       nullptr, false, true},
      {"dropRadius", "m", &E::dropRadius, 1e-6, 10, "[1e-6, 10]", {}, "each drop is the lattice sphere of this radius (at least one particle)"},
      {"velocity", "m/s", &E::dropVelocity, 0, 0, "any", {}, "the drops' initial velocity"},
  });
  return keys;
}

const std::vector<KeySpec<BoundarySpec>>& boundaryKeys() {
  using B = BoundarySpec;
  static const std::vector<std::string> faces{"none", "top", "bottom", "-x", "+x", "-y", "+y", "-z", "+z"};
  static const std::vector<KeySpec<B>> keys = {
      {"open", "–", &B::openFaces, 0, 0, "", faces,
       "box boundaries: the faces left open, one name or an array (`\"top\"` = `\"+y\"`, `\"bottom\"` = "
       "`\"-y\"`)"},
      {"slipFaces", "–", &B::slipFaces, 0, 0, "", faces,
       "box boundaries: the faces without friction for sand and water (no `friction`, `sandFriction` or "
       "`stickiness`): a symmetry plane, for a slice standing for the middle of a wider flow "
       "(scenes/sand_column.json)"},
      {"drainFaces", "–", &B::drainFaces, 0, 0, "", faces,
       "box boundaries: the faces that drain the sand's pore water, a filter open to the air at p_w = 0 (a "
       "permeameter's outlet, a drained floor), never an open face. Sand next to them loses stored water at the Darcy rate of the "
       "head between its pores and the drain, never gains any; `stats.jsonl` books it as `water.drained`"},
      {"friction", "–", &B::friction, 0, 100, "[0, 100]", {},
       "the Akinci boundary viscosity σ_b for water and mud. 0 means slip"},
      {"sandFriction", "–", &B::sandFriction, 0, 10, "[0, 10]", {},
       "the Coulomb coefficient between sand and this wall"},
      {"stickiness", "m/s²", &B::stickiness, 0, 1e4, "[0, 1e4]", {},
       "makes damp sand stick to this wall (Clavet et al. 2005 sec. 3.2): within d_stick = 2Δx of the wall's "
       "samples a sand particle is pulled towards the wall by up to this acceleration (at d = Δx, where resting "
       "sand sits), scaled by c(S)/c_wet, so dry sand and mud slide and sand at the ideal saturation holds best. A "
       "few g (20–50) holds damp sand on a steep mesh"},
  };
  return keys;
}

const std::vector<KeySpec<BoxSpec>>& boxKeys() {
  using X = BoxSpec;
  static const std::vector<KeySpec<X>> keys = {
      {"min", "m", &X::min, 0, 0, "any", {}, "the lower corner", nullptr, false, true},
      {"max", "m", &X::max, 0, 0, "> min", {}, "the upper corner, above `min` on every axis", nullptr, false, true},
  };
  return keys;
}

const std::vector<KeySpec<ShapeSpec>>& sphereKeys() {
  using S = ShapeSpec;
  static const std::vector<KeySpec<S>> keys = {
      {"center", "m", &S::center, 0, 0, "any", {}, "the centre", nullptr, false, true},
      {"radius", "m", &S::radius, 1e-6, 1e4, "[1e-6, 1e4]", {}, "the radius", nullptr, false, true},
  };
  return keys;
}

const std::vector<KeySpec<ShapeSpec>>& planeKeys() {
  using S = ShapeSpec;
  static const std::vector<KeySpec<S>> keys = {
      {"point", "m", &S::point, 0, 0, "any", {}, "a point of the plane", nullptr, false, true},
      {"normal", "–", &S::normal, 0, 0, "not zero", {}, "the plane's normal (normalized; either sign: the wall keeps the particles on the side where most of them start)", nullptr,
       false, true},
  };
  return keys;
}

const std::vector<KeySpec<Transform>>& meshKeys() {
  using T = Transform;
  static const std::vector<KeySpec<T>> keys = {
      {"scale", "–", &T::scale, 1e-9, 1e9, "[1e-9, 1e9]", {},
       "one factor, or one per axis `[sx, sy, sz]`, applied first", nullptr, false, false, true},
      {"rotate", "degrees", &T::rotateDegrees, 0, 0, "any", {},
       "about x, then y, then z, applied after the scale"},
      {"translate", "m", &T::translate, 0, 0, "any", {}, "applied last"},
  };
  return keys;
}

const std::vector<KeySpec<OutputSpec>>& outputKeys() {
  using O = OutputSpec;
  static const std::vector<KeySpec<O>> keys = {
      {"fps", "1/s", &O::fps, 1e-3, 1e5, "[1e-3, 1e5]", {},
       "frames per simulated second. Frame k is at t = k / fps, and frame 0 is the initial state"},
      {"formats", "–", &O::formats, 0, 0, "", {"vtu", "ply"}, "which particle files to write"},
      {"checkpointEvery", "frames", &O::checkpointEvery, 0, 1000000, "[0, 1000000]", {},
       "frames between checkpoints (`checkpoint.silt`, overwritten each time); 0 = none. A checkpoint is also "
       "written when the run is stopped by SIGINT or SIGTERM"},
      {"surfaces", "–", &O::surfaces, 0, 0, "", {},
       "per frame, also write the water and sand surfaces, their level sets and the sand grains (see "
       "[rendering.md](rendering.md))"},
      {"surfaceFormats", "–", &O::surfaceFormats, 0, 0, "", {"ply", "obj"},
       "mesh formats for the surfaces: `\"ply\"` (binary), `\"obj\"`"},
      {"surfaceVoxel", "m", &O::surfaceVoxel, 0, 10, "[0, 10]", {},
       "voxel size of the surface grid. 0 means particleSpacing / 2; otherwise at least particleSpacing / 8"},
      {"surfaceSmoothing", "–", &O::surfaceSmoothing, 0, 20, "[0, 20]", {},
       "Gaussian smoothing passes of the colour field before meshing. Each pass rounds the surface and shrinks a "
       "curved one a little (a ball of 10 Δx: 1.7 % of its volume per pass)"},
      {"grainsPerParticle", "–", &O::grainsPerParticle, 1, 64, "[1, 64]", {},
       "sand grains per sand particle in `grains_NNNNNN.ply` and the renders"},
      {"preview", "–", &O::preview, 0, 0, "", {},
       "at the end of `silt run`, render the last frame to `preview.png` (640 × 480, the built-in renderer). "
       "`--no-preview` turns it off for one run"},
  };
  return keys;
}

const std::vector<KeySpec<CameraSpec>>& cameraKeys() {
  using C = CameraSpec;
  static const std::vector<KeySpec<C>> keys = {
      {"position", "m", &C::position, 0, 0, "any", {}, "where the camera is", "required", false, true},
      {"lookAt", "m", &C::lookAt, 0, 0, "any", {}, "the point in the middle of the picture (not equal to `position`)",
       "required", false, true},
      {"fov", "degrees", &C::fov, 1, 170, "[1, 170]", {}, "the vertical field of view"},
  };
  return keys;
}

std::string formatKeyValue(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);  // the shortest exact form
  std::string text(buffer, result.ptr);
  // "1e-08" -> "1e-8", "1e+30" -> "1e30"
  const auto e = text.find('e');
  if (e != std::string::npos) {
    std::string mantissa = text.substr(0, e), exponent = text.substr(e + 1);
    std::string sign;
    if (exponent[0] == '-' || exponent[0] == '+') {
      if (exponent[0] == '-') sign = "-";
      exponent = exponent.substr(1);
    }
    while (exponent.size() > 1 && exponent[0] == '0') exponent = exponent.substr(1);
    text = mantissa + "e" + sign + exponent;
  }
  return text;
}

namespace {

template <class Section>
std::string formatDefault(const KeySpec<Section>& spec) {
  if (spec.defaultText) return spec.defaultText;
  if (spec.required) return "required";
  [[maybe_unused]] static const Section defaults{};  // GCC misses its use in the generic lambda below
  return std::visit(
      [&](auto member) -> std::string {
        const auto& value = defaults.*member;
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, double>) return formatKeyValue(value);
        else if constexpr (std::is_same_v<T, int>) return std::to_string(value);
        else if constexpr (std::is_same_v<T, bool>) return value ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return "\"" + value + "\"";
        else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
          std::string list;
          for (const auto& item : value) list += (list.empty() ? "" : ", ") + ("\"" + item + "\"");
          return "[" + list + "]";
        } else
          return "[" + formatKeyValue(value[0]) + ", " + formatKeyValue(value[1]) + ", " + formatKeyValue(value[2]) +
                 "]";
      },
      spec.field);
}

template <class Section>
std::string formatRange(const KeySpec<Section>& spec) {
  if (spec.allowed.empty()) return spec.range;
  std::string list;
  for (const auto& a : spec.allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  return list;
}

}  // namespace

template <class Section>
std::string markdownKeyTable(const std::vector<KeySpec<Section>>& keys) {
  std::string out = "| key | unit | default | range | meaning |\n|---|---|---|---|---|\n";
  for (const auto& k : keys)
    out += std::string("| `") + k.key + "` | " + k.unit + " | " + formatDefault(k) + " | " + formatRange(k) + " | " +
           k.doc + " |\n";
  return out;
}

template <class Section>
OrderedJson keysToJson(const std::vector<KeySpec<Section>>& keys, const Section& section, bool sand) {
  OrderedJson out = OrderedJson::object();
  for (const auto& k : keys) {
    if (k.sandOnly && !sand) continue;
    std::visit(
        [&](auto member) {
          const auto& value = section.*member;
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, Vec3d>) out[k.key] = OrderedJson::array({value[0], value[1], value[2]});
          else out[k.key] = value;
        },
        k.field);
  }
  return out;
}

#define SILT_SCHEMA_SECTION(Section)                                                   \
  template std::string markdownKeyTable(const std::vector<KeySpec<Section>>&); \
  template OrderedJson keysToJson(const std::vector<KeySpec<Section>>&, const Section&, bool);
SILT_SCHEMA_SECTION(SimulationSpec)
SILT_SCHEMA_SECTION(MaterialSpec)
SILT_SCHEMA_SECTION(BoundarySpec)
SILT_SCHEMA_SECTION(BodySpec)
SILT_SCHEMA_SECTION(EmitterSpec)
SILT_SCHEMA_SECTION(OutputSpec)
SILT_SCHEMA_SECTION(CameraSpec)
SILT_SCHEMA_SECTION(BoxSpec)
SILT_SCHEMA_SECTION(ShapeSpec)
SILT_SCHEMA_SECTION(Transform)
#undef SILT_SCHEMA_SECTION

}  // namespace silt
