#include "silt/scene/scene.h"

#include <Eigen/Geometry>

namespace silt {

Vec3d Transform::apply(const Vec3d& p) const {
  const double toRad = kPi / 180.0;
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(rotateDegrees[2] * toRad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(rotateDegrees[1] * toRad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rotateDegrees[0] * toRad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return rotation * p.cwiseProduct(scale) + translate;
}

namespace {
OrderedJson vec(const Vec3d& v) { return OrderedJson::array({v[0], v[1], v[2]}); }

void writeShape(OrderedJson& out, const ShapeSpec& s) {
  switch (s.kind) {
    case ShapeSpec::Kind::Box: out["box"] = {{"min", vec(s.min)}, {"max", vec(s.max)}}; break;
    case ShapeSpec::Kind::Sphere: out["sphere"] = {{"center", vec(s.center)}, {"radius", s.radius}}; break;
    case ShapeSpec::Kind::Plane: out["plane"] = {{"point", vec(s.point)}, {"normal", vec(s.normal)}}; break;
    case ShapeSpec::Kind::Mesh:
      out["mesh"] = s.meshPath;  // absolute, so run.json loads from anywhere
      out["scale"] = vec(s.transform.scale);
      out["rotate"] = vec(s.transform.rotateDegrees);
      out["translate"] = vec(s.transform.translate);
      break;
  }
}
}  // namespace

OrderedJson sceneToJson(const Scene& scene) {
  OrderedJson j;
  const SimulationSpec& s = scene.simulation;
  j["simulation"] = {{"particleSpacing", s.particleSpacing}, {"endTime", s.endTime},
                     {"gravity", vec(s.gravity)},          {"maxTimeStep", s.maxTimeStep},
                     {"minTimeStep", s.minTimeStep}, {"maxDensityError", s.maxDensityError},       {"cfl", s.cfl},
                     {"pressureSolver", s.pressureSolver}, {"densityTolerance", s.densityTolerance},
                     {"divergenceTolerance", s.divergenceTolerance},
                     {"maxPressureIterations", s.maxPressureIterations},
                     {"viscositySolver", s.viscositySolver}, {"viscosityTolerance", s.viscosityTolerance},
                     {"maxViscosityIterations", s.maxViscosityIterations},
                     {"speedOfSound", s.speedOfSound},     {"expectedMaxSpeed", s.expectedMaxSpeed},
                     {"xsph", s.xsph}, {"artificialViscosity", s.artificialViscosity},                     {"seed", s.seed},
                     {"reorderEvery", s.reorderEvery},     {"minFluidMass", s.minFluidMass}};
  j["domain"] = {{"min", vec(scene.domainMin)}, {"max", vec(scene.domainMax)}};
  OrderedJson materials = OrderedJson::object();
  for (const auto& m : scene.materials)
    if (m.type == "sand") {
      materials[m.name] = {{"type", m.type},           {"density", m.density},   {"viscosity", m.viscosity},
                           {"frictionAngle", m.frictionAngle}, {"cohesionDry", m.cohesionDry},
                           {"cohesionWet", m.cohesionWet}, {"idealSaturation", m.idealSaturation},
                           {"porosity", m.porosity}, {"permeability", m.permeability},
                           {"capillaryPressure", m.capillaryPressure}, {"mudViscosity", m.mudViscosity},
                           {"oversaturationPressure", m.oversaturationPressure},
                           {"emissionThreshold", m.emissionThreshold}, {"absorptionRate", m.absorptionRate}, {"clusterRange", m.clusterRange}};
      if (m.absorptionSpeed > 0) {  // echo the key the scene gave, not both (they exclude each other)
        materials[m.name].erase("absorptionRate");
        materials[m.name]["absorptionSpeed"] = m.absorptionSpeed;
      }
    } else
      materials[m.name] = {{"type", m.type}, {"density", m.density}, {"viscosity", m.viscosity}};
  j["materials"] = materials;
  OrderedJson bodies = OrderedJson::array();
  for (const auto& b : scene.bodies) {
    OrderedJson o;
    o["material"] = scene.materials[b.material].name;
    writeShape(o, b.shape);
    o["velocity"] = vec(b.velocity);
    if (scene.materials[b.material].type == "sand") o["saturation"] = b.saturation;
    bodies.push_back(o);
  }
  j["bodies"] = bodies;
  OrderedJson emitters = OrderedJson::array();
  for (const auto& e : scene.emitters) {
    OrderedJson o;
    o["material"] = scene.materials[e.material].name;
    if (e.kind == EmitterSpec::Kind::Jet) {
      o["type"] = "jet";
      o["center"] = vec(e.center);
      o["direction"] = vec(e.direction);
      o["radius"] = e.radius;
      o["speed"] = e.speed;
    } else {
      o["type"] = "rain";
      o["box"] = {{"min", vec(e.boxMin)}, {"max", vec(e.boxMax)}};
      o["rate"] = e.rate;
      o["dropRadius"] = e.dropRadius;
      o["velocity"] = vec(e.dropVelocity);
    }
    o["start"] = e.start;
    o["end"] = e.end;
    emitters.push_back(o);
  }
  j["emitters"] = emitters;
  OrderedJson boundaries = OrderedJson::array();
  for (const auto& b : scene.boundaries) {
    OrderedJson o;
    writeShape(o, b.shape);
    if (b.shape.kind == ShapeSpec::Kind::Box) {
      o["open"] = b.openFaces;
      o["slipFaces"] = b.slipFaces;
    }
    o["friction"] = b.friction;
    o["sandFriction"] = b.sandFriction;
    o["stickiness"] = b.stickiness;
    boundaries.push_back(o);
  }
  j["boundaries"] = boundaries;
  j["output"] = {{"fps", scene.output.fps},
                 {"formats", scene.output.formats},
                 {"checkpointEvery", scene.output.checkpointEvery},
                 {"surfaces", scene.output.surfaces},
                 {"surfaceFormats", scene.output.surfaceFormats},
                 {"surfaceVoxel", scene.output.surfaceVoxel},
                 {"surfaceSmoothing", scene.output.surfaceSmoothing},
                 {"grainsPerParticle", scene.output.grainsPerParticle},
                 {"preview", scene.output.preview}};
  if (scene.camera.given)
    j["camera"] = {{"position", {scene.camera.position.x(), scene.camera.position.y(), scene.camera.position.z()}},
                   {"lookAt", {scene.camera.lookAt.x(), scene.camera.lookAt.y(), scene.camera.lookAt.z()}},
                   {"fov", scene.camera.fov}};
  return j;
}

}  // namespace silt
