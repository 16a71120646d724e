#include "marker_writer.h"

#include "cairn/core/error.h"
#include "endpoint_logging.h"

namespace cairn::components::detail {

std::unique_ptr<MarkerWriter> MarkerWriter::make(dds::Participant& participant,
                                                 const dds::DdsSettings& dds, const char* topic,
                                                 const dds::MarkerOptions& options,
                                                 const Logger& log) {
  std::string why;
  if (!options.isValid(&why)) throw InputError(why);
  if (!options.enabled) return nullptr;
  return std::make_unique<MarkerWriter>(participant, dds.topic(topic), log);
}

MarkerWriter::MarkerWriter(dds::Participant& participant, const std::string& topic,
                           const Logger& log)
    : log_(log),
      writer_(participant, topic, dds::kMarkerWriterProfile,
              loggedEndpointEvents(log, "markers", "marker_subscribers")) {}

void MarkerWriter::publish(const std::function<visualization_msgs::msg::MarkerArray()>& markers,
                           std::uint64_t scene_seq) {
  try {
    if (writer_.write(markers())) return;
    log_.error("markers_failed", {{"scene_seq", scene_seq}, {"reason", "write refused"}});
  } catch (const InputError& e) {
    log_.warn("markers_failed", {{"scene_seq", scene_seq}, {"reason", e.what()}});
  }
}

}  // namespace cairn::components::detail
