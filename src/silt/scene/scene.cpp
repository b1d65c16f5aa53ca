#include "silt/scene/scene.h"

#include <Eigen/Geometry>

#include "silt/scene/scene_schema.h"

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

void writeShape(OrderedJson& out, const ShapeSpec& s) {
  switch (s.kind) {
    case ShapeSpec::Kind::Box: out["box"] = keysToJson(boxKeys(), BoxSpec{s.min, s.max}); break;
    case ShapeSpec::Kind::Sphere: out["sphere"] = keysToJson(sphereKeys(), s); break;
    case ShapeSpec::Kind::Plane: out["plane"] = keysToJson(planeKeys(), s); break;
    case ShapeSpec::Kind::Mesh:
      out["mesh"] = s.meshPath;  // absolute, so run.json loads from anywhere
      out.update(keysToJson(meshKeys(), s.transform));
      break;
  }
}
}  // namespace

OrderedJson sceneToJson(const Scene& scene) {
  OrderedJson j;
  j["simulation"] = keysToJson(simulationKeys(), scene.simulation);
  j["domain"] = keysToJson(boxKeys(), BoxSpec{scene.domainMin, scene.domainMax});
  OrderedJson materials = OrderedJson::object();
  for (const auto& m : scene.materials) {
    OrderedJson o = keysToJson(materialKeys(), m, m.type == "sand");
    // Echo the soaking key the scene gave, not both (they exclude each other).
    if (m.type == "sand") o.erase(m.absorptionSpeed > 0 ? "absorptionRate" : "absorptionSpeed");
    materials[m.name] = o;
  }
  j["materials"] = materials;
  OrderedJson bodies = OrderedJson::array();
  for (const auto& b : scene.bodies) {
    OrderedJson o;
    o["material"] = scene.materials[b.material].name;
    writeShape(o, b.shape);
    o.update(keysToJson(bodyKeys(), b, scene.materials[b.material].type == "sand"));
    bodies.push_back(o);
  }
  j["bodies"] = bodies;
  OrderedJson emitters = OrderedJson::array();
  for (const auto& e : scene.emitters) {
    OrderedJson o;
    o["material"] = scene.materials[e.material].name;
    if (e.kind == EmitterSpec::Kind::Jet) {
      o["type"] = "jet";
      o.update(keysToJson(jetKeys(), e));
    } else {
      o["type"] = "rain";
      o["box"] = keysToJson(boxKeys(), BoxSpec{e.boxMin, e.boxMax});
      o.update(keysToJson(rainKeys(), e));
    }
    emitters.push_back(o);
  }
  j["emitters"] = emitters;
  OrderedJson boundaries = OrderedJson::array();
  for (const auto& b : scene.boundaries) {
    OrderedJson o;
    writeShape(o, b.shape);
    OrderedJson keys = keysToJson(boundaryKeys(), b);
    if (b.shape.kind != ShapeSpec::Kind::Box) keys.erase("open"), keys.erase("slipFaces"), keys.erase("drainFaces");  // box faces
    for (const auto& [key, value] : keys.items()) o[key] = value;
    boundaries.push_back(o);
  }
  j["boundaries"] = boundaries;
  j["output"] = keysToJson(outputKeys(), scene.output);
  if (scene.camera.given) j["camera"] = keysToJson(cameraKeys(), scene.camera);
  return j;
}

}  // namespace silt
