#pragma once
/// @file
/// SupportGraph (with its ProbabilisticScene) <-> cairn_msgs/SupportGraph.
///
/// The message carries everything the removal planner needs: the scene's distributions (see
/// scene_conversion.h), the edges with their counts and every sample's edge set, flattened as
/// indices into the edge list (sample_edge_offsets / sample_edge_indices).

#include "cairn/dds/message_header.h"
#include "cairn/dds/message_limits.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn_msgs/msg/SupportGraph.h"

namespace cairn::dds {

/// A received graph with its header; graph.scene.source is the header's source.
struct GraphMessage {
  MessageHeader header;
  reasoning::SupportGraph graph;
};

/// The message of `graph` for the scene of `header`. Per-sample edges are included when the
/// graph has them.
/// The sample edge sets go over as they are (the library keeps them as indices into the edge
/// list, the message's layout).
/// @throws InputError when a sample's edge index is outside graph.edges or the sets are not
///         one per sample (an inconsistent graph), or as toMsg(MessageHeader).
cairn_msgs::msg::SupportGraph toMsg(const reasoning::SupportGraph& graph,
                                    const MessageHeader& header);
/// The same written into `*msg`, reusing its storage (a writer's message kept between writes:
/// no allocation once its capacity fits). On InputError *msg is left unchanged.
void toMsg(const reasoning::SupportGraph& graph, const MessageHeader& header,
           cairn_msgs::msg::SupportGraph* msg);

/// The graph of a received message.
/// @throws InputError naming the field when the sample is unusable: as sceneFromMsg; an unknown
///         method; samples > limits.max_samples or failed_samples > samples; more than
///         limits.max_edges edges; object_ids not ascending or naming an object that is not a
///         fitted object of the scene (unknown id); an edge from an unknown supporter or into
///         an unknown object or the table, a self edge, edges not sorted or repeated, a
///         probability not finite or outside [0, 1], count > samples; sample offsets neither
///         empty nor samples + 1 non-decreasing offsets from 0 to the index count, an index
///         outside the edge list, an index repeated within a sample (a sample's indices in
///         another order are sorted, SampleEdgeSets::assign), or a string longer than
///         limits.max_string.
GraphMessage fromMsg(const cairn_msgs::msg::SupportGraph& msg, const MessageLimits& limits);
/// The same written into `*out`, reusing its storage (a reader's graph kept between samples).
/// Every field of *out is overwritten; on InputError *out is valid but unspecified.
void fromMsg(const cairn_msgs::msg::SupportGraph& msg, const MessageLimits& limits,
             GraphMessage* out);

}  // namespace cairn::dds
