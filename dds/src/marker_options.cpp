#include "cairn/dds/marker_options.h"

#include "cairn/core/error.h"

namespace cairn::dds {

bool MarkerOptions::isValid(std::string* why) const {
  if (frame == MarkerFrame::kTable && table_frame_id.empty()) {
    if (why) *why = "markers.table_frame_id is empty";
    return false;
  }
  return true;
}

const char* toString(MarkerFrame frame) {
  return frame == MarkerFrame::kTable ? "table" : "camera";
}

MarkerFrame markerFrameFromString(const std::string& name) {
  if (name == "camera") return MarkerFrame::kCamera;
  throwInputErrorUnless(name == "table", "markers.frame: '" + name + "' (camera, table)");
  return MarkerFrame::kTable;
}

}  // namespace cairn::dds
