#include "primitive_json.h"

#include "html.h"

namespace cairn::report {
namespace {

nlohmann::json vec4(const Eigen::Vector3d& v) {
  return nlohmann::json::array({rounded(v.x(), 4), rounded(v.y(), 4), rounded(v.z(), 4)});
}

}  // namespace

nlohmann::json primitiveJson(const Primitive& primitive) {
  nlohmann::json j = {{"type", toString(primitive.type())}, {"c", vec4(primitive.center())}};
  if (const Box* b = primitive.box()) {
    const Eigen::Quaterniond q = b->R_CB.normalized();
    j["q"] = {rounded(q.w(), 5), rounded(q.x(), 5), rounded(q.y(), 5), rounded(q.z(), 5)};
    j["s"] = vec4(b->size);
  } else if (const Cylinder* c = primitive.cylinder()) {
    j["axis"] = {rounded(c->axis.x(), 5), rounded(c->axis.y(), 5), rounded(c->axis.z(), 5)};
    j["r"] = rounded(c->radius, 4);
    j["h"] = rounded(c->height, 4);
  } else if (const Sphere* s = primitive.sphere()) {
    j["r"] = rounded(s->radius, 4);
  }
  return j;
}

}  // namespace cairn::report
