#pragma once
/// @file
/// Live markers for RViz 2 and Foxglove: a support graph and a removal plan as
/// visualization_msgs/MarkerArray (ROS 2's type, visualization_msgs::msg::dds_::MarkerArray_ on
/// the wire). cairn-perception publishes the scene markers on rt/<prefix>/markers/scene, and
/// cairn-reasoning the plan markers on rt/<prefix>/markers/plan (RELIABLE, TRANSIENT_LOCAL,
/// KEEP_LAST 1: RViz 2's default reliable, volatile marker subscription matches, and a late
/// display still gets the last array).
///
/// Every array begins with one DELETEALL marker, so the markers of an earlier scene vanish.
/// Scene markers (the graph's fitted objects and edges):
///  - ns "cairn/primitives", id = object id: the most likely primitive; CUBE (pose = centre and
///    box rotation, scale = edge lengths), CYLINDER (pose = centre, local z along the axis,
///    scale = 2r, 2r, h) or SPHERE (scale = 2r); colour per object, alpha 0.6;
///  - ns "cairn/support", id = edge index: an ARROW from the supporter's centre (the table: the
///    supported object's centre projected onto the table plane) to the supported one's centre,
///    shaft diameter 4 + 10 P mm; orange when uncertain (0.2 < P < 0.8), else green;
///  - ns "cairn/support_p", id = edge index: TEXT_VIEW_FACING "P=0.87" at the arrow's middle.
/// Plan markers (a plan and the graph it was made from):
///  - ns "cairn/plan_order", id = object id: TEXT_VIEW_FACING "k remove" above the object
///    removed in step k (1-based);
///  - ns "cairn/plan_remove", id = object id: the first step's removed object, red;
///  - ns "cairn/plan_brace", id = object id: the objects the first step braces, blue.
///
/// Frames: MarkerFrame::kCamera keeps frame C (header.frame_id as given, normally the camera's).
/// MarkerFrame::kTable expresses everything in the table frame T (frame_id = table_frame_id):
/// z along the table's upward normal, origin where the camera's optical centre projects onto the
/// plane, x along the camera's x axis projected onto the plane. Metres everywhere.

#include "cairn/core/table.h"
#include "cairn/dds/marker_options.h"
#include "cairn/dds/message_header.h"
#include "cairn/reasoning/removal_plan.h"
#include "cairn/reasoning/support_graph.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace cairn::dds {

/// The rigid transform X_TC from frame C to the table frame T (see the file comment).
/// @throws InputError for an unusable table.
Eigen::Isometry3d tableFrameOf(const Table& table);

/// The scene markers of `graph` (see the file comment), stamped with header's stamp.
/// @throws InputError for invalid options or an unusable table.
visualization_msgs::msg::MarkerArray sceneMarkers(const reasoning::SupportGraph& graph,
                                                  const MessageHeader& header,
                                                  const MarkerOptions& options = {});

/// The plan markers of `plan` on `graph` (see the file comment). Steps naming objects the graph
/// has not fitted are skipped.
/// @throws InputError for invalid options or an unusable table.
visualization_msgs::msg::MarkerArray planMarkers(const reasoning::RemovalPlan& plan,
                                                 const reasoning::SupportGraph& graph,
                                                 const MessageHeader& header,
                                                 const MarkerOptions& options = {});

}  // namespace cairn::dds
