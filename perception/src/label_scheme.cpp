#include "cairn/core/error.h"
#include "cairn/perception/point_cloud_scene.h"

namespace cairn::perception {

const char* toString(LabelScheme scheme) {
  switch (scheme) {
    case LabelScheme::kMosd:
      return "mosd";
    case LabelScheme::kPlain:
      return "plain";
    case LabelScheme::kNone:
      return "none";
  }
  return "?";
}

LabelScheme labelSchemeFromString(const std::string& name) {
  if (name == "mosd") return LabelScheme::kMosd;
  if (name == "plain") return LabelScheme::kPlain;
  if (name == "none") return LabelScheme::kNone;
  throw InputError("unknown label scheme '" + name + "' (expected mosd, plain or none)");
}

}  // namespace cairn::perception
