#include "cairn/dds/graph_conversion.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "cairn/core/error.h"
#include "cairn/dds/scene_conversion.h"
#include "graph_fields.h"

namespace cairn::dds {

cairn_msgs::msg::SupportGraph toMsg(const reasoning::SupportGraph& graph,
                                    const MessageHeader& header) {
  cairn_msgs::msg::SupportGraph msg;
  toMsg(graph, header, &msg);
  return msg;
}

void toMsg(const reasoning::SupportGraph& graph, const MessageHeader& header,
           cairn_msgs::msg::SupportGraph* out) {
  cairn_msgs::msg::SupportGraph& msg = *out;
  // Checked first, so that a failure leaves *out as it was.
  detail::checkGraphToWrite(graph);
  msg.header(toMsg(header));
  setSceneFields(graph.scene, &msg);
  msg.object_ids().assign(graph.objects.begin(), graph.objects.end());
  msg.probabilistic(graph.probabilistic);
  msg.method() = toString(graph.method);
  msg.samples(detail::nonNegative(graph.samples));
  msg.seed(graph.seed);
  msg.failed_samples(detail::nonNegative(graph.failed_samples));
  msg.lp_failures(detail::nonNegative(graph.lp_failures));
  auto& edges = msg.edges();
  edges.resize(graph.edges.size());
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const reasoning::SupportGraphEdge& e = graph.edges[k];
    edges[k].supporter(e.supporter);
    edges[k].supported(e.supported);
    edges[k].probability(e.probability);
    edges[k].count(detail::nonNegative(e.count));
  }
  // The library keeps the sample edge sets in the message's layout: indices into the edge list.
  msg.sample_edge_offsets() = graph.sample_edges.offsets();
  msg.sample_edge_indices() = graph.sample_edges.indices();
  msg.warnings() = graph.warnings;
  msg.standing(graph.standing);
  msg.conditioned(graph.conditioned);
  msg.drawn(detail::nonNegative(graph.drawn));
  msg.stood(detail::nonNegative(graph.stood));
  msg.stood_as_drawn(detail::nonNegative(graph.stood_as_drawn));
  msg.redraws(detail::nonNegative(graph.redraws));
  msg.repair_analyses(detail::nonNegative(graph.repair_analyses));
  msg.sample_draws().resize(graph.sample_draws.size());
  for (std::size_t i = 0; i < graph.sample_draws.size(); ++i) {
    msg.sample_draws()[i] = detail::nonNegative(graph.sample_draws[i]);
  }
  detail::flattenRedraws(graph, &msg.sample_redraw_offsets(), &msg.sample_redraw_objects(),
                         &msg.sample_redraw_attempts());
}

GraphMessage fromMsg(const cairn_msgs::msg::SupportGraph& msg, const MessageLimits& limits) {
  GraphMessage out;
  fromMsg(msg, limits, &out);
  return out;
}

void fromMsg(const cairn_msgs::msg::SupportGraph& msg, const MessageLimits& limits,
             GraphMessage* result) {
  // Every check is detail's (graph_fields.h), in the wire order, shared with the wire type
  // (graph_wire.h).
  GraphMessage& out = *result;
  const auto& h = msg.header();
  detail::readHeader(h.stamp().sec(), h.stamp().nanosec(), h.frame_id(), h.scene_seq(),
                     h.source(), limits, &out.header);
  reasoning::SupportGraph& g = out.graph;
  sceneFromMsg(msg, limits, &g.scene);
  g.scene.source = out.header.source;
  detail::readObjectIds(detail::PodSpan<std::int32_t>(msg.object_ids()), limits, &g);
  detail::readSummary(msg.probabilistic(), msg.method(), msg.samples(), msg.seed(),
                      msg.failed_samples(), msg.lp_failures(), limits, &g);
  detail::beginEdges(msg.edges().size(), limits, &g);
  for (std::size_t k = 0; k < msg.edges().size(); ++k) {
    const auto& m = msg.edges()[k];
    detail::readEdge(k, m.supporter(), m.supported(), m.probability(), m.count(), &g);
  }
  detail::readSampleEdges(msg.sample_edge_offsets(), msg.sample_edge_indices(), &g);
  detail::checkWarningCount(msg.warnings().size(), limits);
  for (const std::string& w : msg.warnings()) detail::checkWarning(w, limits);
  g.warnings = msg.warnings();
  detail::StandingView st;
  st.standing = msg.standing();
  st.conditioned = msg.conditioned();
  st.drawn = msg.drawn();
  st.stood = msg.stood();
  st.stood_as_drawn = msg.stood_as_drawn();
  st.redraws = msg.redraws();
  st.repair_analyses = msg.repair_analyses();
  st.sample_draws = detail::PodSpan<std::uint32_t>(msg.sample_draws());
  st.redraw_offsets = detail::PodSpan<std::uint32_t>(msg.sample_redraw_offsets());
  st.redraw_objects = detail::PodSpan<std::int32_t>(msg.sample_redraw_objects());
  st.redraw_attempts = detail::PodSpan<std::uint32_t>(msg.sample_redraw_attempts());
  detail::readStanding(st, &g);
}

}  // namespace cairn::dds
