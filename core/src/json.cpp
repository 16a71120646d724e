#include "cairn/core/json.h"

#include <cmath>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/core/json_read.h"
#include "cairn/core/limits.h"

namespace cairn {
namespace {

double number(const nlohmann::json& j, const std::string& what) {
  throwInputErrorUnless(j.is_number(), what + " is not a number");
  const double v = j.get<double>();
  throwInputErrorUnless(std::isfinite(v), what + " is not finite");
  return v;
}

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

const nlohmann::json& jsonField(const nlohmann::json& j, const char* name, const std::string& what) {
  throwInputErrorUnless(j.is_object(), what + " is not a JSON object");
  auto it = j.find(name);
  throwInputErrorUnless(it != j.end(), what + " has no field \"" + name + "\"");
  return *it;
}

nlohmann::json toJson(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

nlohmann::json toJson(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) j.push_back(toJson(Eigen::VectorXd(m.row(r))));
  return j;
}

nlohmann::json toJson(const Primitive& primitive) {
  nlohmann::json j;
  j["type"] = toString(primitive.type());
  j["state"] = toJson(primitive.state());
  if (const Box* b = primitive.box()) {
    j["center"] = vec3(b->center);
    j["quaternion"] = {b->R_CB.w(), b->R_CB.x(), b->R_CB.y(), b->R_CB.z()};
    j["size"] = vec3(b->size);
  } else if (const Cylinder* c = primitive.cylinder()) {
    j["center"] = vec3(c->center);
    j["axis"] = vec3(c->axis);
    j["radius"] = c->radius;
    j["height"] = c->height;
  } else {
    j["center"] = vec3(primitive.sphere()->center);
    j["radius"] = primitive.sphere()->radius;
  }
  return j;
}

nlohmann::json toJson(const Table& table) {
  nlohmann::json hull = nlohmann::json::array();
  for (const auto& v : table.hull) hull.push_back(vec3(v));
  return {{"normal", vec3(table.normal)}, {"offset", table.offset}, {"hull", hull}};
}

nlohmann::json toJson(const Scene& scene) {
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& o : scene.objects) {
    objects.push_back({{"id", o.id}, {"primitive", toJson(o.primitive)}});
  }
  return {{"table", toJson(scene.table)}, {"gravity", vec3(scene.gravity)}, {"objects", objects}};
}

Eigen::VectorXd vectorFromJson(const nlohmann::json& j, const std::string& what, int size) {
  throwInputErrorUnless(j.is_array(), what + " is not an array");
  if (size >= 0 && static_cast<int>(j.size()) != size) {
    std::ostringstream msg;
    msg << what << " has " << j.size() << " values, expected " << size;
    throw InputError(msg.str());
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (size_t i = 0; i < j.size(); ++i) {
    v[static_cast<Eigen::Index>(i)] = number(j[i], what + "[" + std::to_string(i) + "]");
  }
  return v;
}

Eigen::MatrixXd matrixFromJson(const nlohmann::json& j, const std::string& what, int rows,
                               int cols) {
  throwInputErrorUnless(j.is_array() && static_cast<int>(j.size()) == rows,
                        what + " must have " + std::to_string(rows) + " rows");
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    m.row(r) = vectorFromJson(j[r], what + "[" + std::to_string(r) + "]", cols).transpose();
  }
  return m;
}

Primitive primitiveFromJson(const nlohmann::json& j) {
  const auto& type_j = jsonField(j, "type", "primitive");
  throwInputErrorUnless(type_j.is_string(), "primitive type is not a string");
  const auto type = primitiveTypeFromString(type_j.get<std::string>());
  throwInputErrorUnless(type.has_value(),
                        "unknown primitive type \"" + type_j.get<std::string>() + "\"");
  return Primitive::fromState(
      *type, vectorFromJson(jsonField(j, "state", "primitive"), "primitive state",
                            stateDimension(*type)));
}

Table tableFromJson(const nlohmann::json& j) {
  Table t;
  t.normal = vectorFromJson(jsonField(j, "normal", "table"), "table normal", 3);
  t.offset = number(jsonField(j, "offset", "table"), "table offset");
  if (j.contains("hull")) {
    const auto& hull = j["hull"];
    throwInputErrorUnless(hull.is_array(), "table hull is not an array");
    for (size_t i = 0; i < hull.size(); ++i) {
      t.hull.emplace_back(vectorFromJson(hull[i], "table hull vertex", 3));
    }
  }
  throwInputErrorUnless(t.normal.norm() > 1e-9, "table normal has zero norm");
  // A normal written as a unit vector is kept as written: normalizing it again can change its
  // last bit, and reading a written scene must reproduce it exactly.
  if (std::abs(t.normal.norm() - 1.0) > 1e-12) t.normal.normalize();
  const std::string why = t.problem();
  throwInputErrorUnless(why.empty(), why);
  return t;
}

Scene sceneFromJson(const nlohmann::json& j) {
  Scene s;
  s.table = tableFromJson(jsonField(j, "table", "scene"));
  s.gravity = vectorFromJson(jsonField(j, "gravity", "scene"), "scene gravity", 3);
  const auto& objects = jsonField(j, "objects", "scene");
  throwInputErrorUnless(objects.is_array(), "scene objects is not an array");
  requireJsonSizeAtMost(objects, limits::kMaxObjects, "kMaxObjects", "scene objects");
  for (const auto& o : objects) {
    SceneObject obj;
    const auto& id = jsonField(o, "id", "scene object");
    obj.id = static_cast<int>(jsonInteger(id, "scene object id", 0, limits::kMaxObjectId));
    throwInputErrorUnless(obj.id != kTableId && obj.id >= 0,
                          "scene object id " + std::to_string(obj.id) + " is reserved");
    throwInputErrorUnless(s.indexOf(obj.id) < 0,
                          "scene object id " + std::to_string(obj.id) + " appears twice");
    obj.primitive = primitiveFromJson(jsonField(o, "primitive", "scene object"));
    s.objects.push_back(obj);
  }
  return s;
}

}  // namespace cairn
