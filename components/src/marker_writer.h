#pragma once
// The components' marker publisher: a visualization_msgs/MarkerArray writer on one topic with
// the marker QoS profile (cairn_marker_writer), made only when markers are enabled. Private to
// dds/src.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "cairn/components/log.h"
#include "cairn/dds/dds_settings.h"
#include "cairn/dds/marker_conversion.h"
#include "cairn/dds/participant.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace cairn::components::detail {

class MarkerWriter {
 public:
  /// The writer on dds.topic(topic), or null when `options.enabled` is false.
  /// @throws InputError for invalid options; DdsError when DDS refuses.
  static std::unique_ptr<MarkerWriter> make(dds::Participant& participant,
                                            const dds::DdsSettings& dds, const char* topic,
                                            const dds::MarkerOptions& options, const Logger& log);
  /// Publishes what `markers` makes; a conversion error or a refused write is logged
  /// ("markers_failed", with `scene_seq`), never thrown: markers never stop the component.
  void publish(const std::function<visualization_msgs::msg::MarkerArray()>& markers,
               std::uint64_t scene_seq);

  MarkerWriter(dds::Participant& participant, const std::string& topic, const Logger& log);

 private:
  const Logger& log_;
  dds::Writer<visualization_msgs::msg::MarkerArrayPubSubType> writer_;
};

}  // namespace cairn::components::detail
