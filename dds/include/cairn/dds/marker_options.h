#pragma once
/// @file
/// The marker settings of the components (config section "markers", read by cairn-perception and
/// cairn-reasoning): whether they publish visualization_msgs/MarkerArray at all, and in which
/// frame (see marker_conversion.h).
/// ```
/// "markers": {"enabled": true, "frame": "camera" | "table", "table_frame_id": "cairn_table"}
/// ```

#include <string>

namespace cairn::dds {

/// The frame markers are expressed in.
enum class MarkerFrame { kCamera, kTable };

/// Options of the marker conversions and of the components that publish them.
struct MarkerOptions {
  bool enabled = true;                      ///< false: the components publish no markers
  MarkerFrame frame = MarkerFrame::kCamera;
  std::string table_frame_id = "cairn_table";  ///< frame_id with MarkerFrame::kTable
  /// True when usable (a non-empty table frame id); otherwise false with the reason in `*why`.
  bool isValid(std::string* why) const;
};

/// "camera" or "table".
const char* toString(MarkerFrame frame);
/// @throws InputError for another name.
MarkerFrame markerFrameFromString(const std::string& name);

}  // namespace cairn::dds
