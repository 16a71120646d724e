#include "cairn/dds/marker_conversion.h"

#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "cairn/core/error.h"

namespace cairn::dds {
namespace {

using visualization_msgs::msg::Marker;
using visualization_msgs::msg::MarkerArray;
namespace K = visualization_msgs::msg::Marker_Constants;

// The frame the markers are written in: X maps frame-C points into it.
struct Frame {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std_msgs::msg::Header header;
};

Frame frameOf(const Table& table, const MessageHeader& header, const MarkerOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("markers: " + why);
  Frame f;
  MessageHeader h = header;
  if (options.frame == MarkerFrame::kTable) {
    f.X = tableFrameOf(table);
    h.frame_id = options.table_frame_id;
  }
  f.header = toStdHeader(h);
  return f;
}

geometry_msgs::msg::Point point(const Eigen::Vector3d& p) {
  geometry_msgs::msg::Point m;
  m.x(p.x());
  m.y(p.y());
  m.z(p.z());
  return m;
}

geometry_msgs::msg::Pose pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  geometry_msgs::msg::Pose m;
  m.position(point(p));
  const Eigen::Quaterniond u = q.normalized();
  m.orientation().w(u.w());
  m.orientation().x(u.x());
  m.orientation().y(u.y());
  m.orientation().z(u.z());
  return m;
}

std_msgs::msg::ColorRGBA colour(double r, double g, double b, double a) {
  std_msgs::msg::ColorRGBA c;
  c.r(static_cast<float>(r));
  c.g(static_cast<float>(g));
  c.b(static_cast<float>(b));
  c.a(static_cast<float>(a));
  return c;
}

// The k-th object's colour: golden-angle hues (as the report pages).
std_msgs::msg::ColorRGBA objectColour(std::size_t k, double alpha) {
  const double h = std::fmod(k * 137.508 + 20.0, 360.0) / 360.0, s = 0.75, l = 0.55;
  auto f = [&](double n) {
    const double t = std::fmod(n + h * 12.0, 12.0);
    return l - s * std::min(l, 1 - l) * std::max(-1.0, std::min({t - 3.0, 9.0 - t, 1.0}));
  };
  return colour(f(0), f(8), f(4), alpha);
}

Marker marker(const Frame& f, const char* ns, int id, std::int32_t type) {
  Marker m;
  m.header(f.header);
  m.ns(ns);
  m.id(id);
  m.type(type);
  m.action(K::ADD);
  m.pose().orientation().w(1.0);
  return m;
}

Marker deleteAll(const Frame& f) {
  Marker m;
  m.header(f.header);
  m.action(K::DELETEALL);
  m.pose().orientation().w(1.0);
  return m;
}

// The primitive as a CUBE, CYLINDER or SPHERE marker in frame f (sizes grown by `grow`).
Marker primitiveMarker(const Frame& f, const char* ns, int id, const Primitive& p_C, double grow,
                       const std_msgs::msg::ColorRGBA& c) {
  const Primitive p = p_C.transformed(f.X);
  Marker m = marker(f, ns, id, K::CUBE);
  Eigen::Vector3d scale;
  if (const Box* b = p.box()) {
    m.pose(pose(b->center, b->R_CB));
    scale = b->size;
  } else if (const Cylinder* y = p.cylinder()) {
    m.type(K::CYLINDER);
    m.pose(pose(y->center, Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), y->axis)));
    scale = Eigen::Vector3d(2 * y->radius, 2 * y->radius, y->height);
  } else {
    const Sphere* s = p.sphere();
    m.type(K::SPHERE);
    m.pose(pose(s->center, Eigen::Quaterniond::Identity()));
    scale = Eigen::Vector3d::Constant(2 * s->radius);
  }
  scale *= grow;
  m.scale().x(scale.x());
  m.scale().y(scale.y());
  m.scale().z(scale.z());
  m.color(c);
  return m;
}

Marker textMarker(const Frame& f, const char* ns, int id, const Eigen::Vector3d& at_C,
                  const std::string& text, const std_msgs::msg::ColorRGBA& c) {
  Marker m = marker(f, ns, id, K::TEXT_VIEW_FACING);
  m.pose(pose(f.X * at_C, Eigen::Quaterniond::Identity()));
  m.scale().z(0.02);  // text height, m
  m.color(c);
  m.text(text);
  return m;
}

// The most likely primitive of every fitted object of the graph, by id.
std::map<int, Primitive> fittedPrimitives(const reasoning::SupportGraph& graph) {
  std::map<int, Primitive> out;
  for (const perception::ObjectDistribution& o : graph.scene.objects) {
    if (o.fit && !o.distribution.empty()) out.emplace(o.id, o.distribution.mostLikely());
  }
  return out;
}

// A point above the object (along the table's normal), for its label, frame C.
Eigen::Vector3d above(const Primitive& p, const Table& table) {
  return p.center() + table.normal * (0.5 * p.bounds().sizes().norm() + 0.02);
}

}  // namespace

Eigen::Isometry3d tableFrameOf(const Table& table) {
  const std::string problem = table.problem();
  throwInputErrorUnless(problem.empty(), "markers: unusable table: " + problem);
  const Eigen::Vector3d z = table.normal.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitZ() - z.z() * z;
  x.normalize();
  Eigen::Matrix3d R_CT;
  R_CT << x, z.cross(x), z;
  const Eigen::Vector3d o_C = table.project(Eigen::Vector3d::Zero());
  Eigen::Isometry3d X_CT = Eigen::Isometry3d::Identity();
  X_CT.linear() = R_CT;
  X_CT.translation() = o_C;
  return X_CT.inverse();
}

MarkerArray sceneMarkers(const reasoning::SupportGraph& graph, const MessageHeader& header,
                         const MarkerOptions& options) {
  const Table& table = graph.scene.table;
  const Frame f = frameOf(table, header, options);
  MarkerArray out;
  out.markers().push_back(deleteAll(f));
  const std::map<int, Primitive> prims = fittedPrimitives(graph);
  std::size_t k = 0;
  for (const perception::ObjectDistribution& o : graph.scene.objects) {
    const auto it = prims.find(o.id);
    if (it != prims.end()) {
      out.markers().push_back(
          primitiveMarker(f, "cairn/primitives", o.id, it->second, 1.0, objectColour(k, 0.6)));
    }
    ++k;
  }
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    const reasoning::SupportGraphEdge& edge = graph.edges[e];
    const auto b = prims.find(edge.supported);
    const auto a = prims.find(edge.supporter);
    if (b == prims.end() || (edge.supporter != kTableId && a == prims.end())) continue;
    const Eigen::Vector3d to = b->second.center();
    const Eigen::Vector3d from = edge.supporter == kTableId ? table.project(to) : a->second.center();
    const double p = edge.probability;
    const bool uncertain = p > 0.2 && p < 0.8;
    const auto c = uncertain ? colour(1.0, 0.55, 0.0, 0.9) : colour(0.2, 0.65, 0.35, 0.9);
    Marker arrow = marker(f, "cairn/support", static_cast<int>(e), K::ARROW);
    arrow.points().push_back(point(f.X * from));
    arrow.points().push_back(point(f.X * to));
    arrow.scale().x(0.004 + 0.01 * p);        // shaft diameter
    arrow.scale().y(2.0 * (0.004 + 0.01 * p));  // head diameter
    arrow.scale().z(0.015);                   // head length
    arrow.color(c);
    out.markers().push_back(arrow);
    std::ostringstream text;
    text << "P=" << std::fixed << std::setprecision(2) << p;
    out.markers().push_back(
        textMarker(f, "cairn/support_p", static_cast<int>(e), 0.5 * (from + to), text.str(), c));
  }
  return out;
}

MarkerArray planMarkers(const reasoning::RemovalPlan& plan, const reasoning::SupportGraph& graph,
                        const MessageHeader& header, const MarkerOptions& options) {
  const Table& table = graph.scene.table;
  const Frame f = frameOf(table, header, options);
  MarkerArray out;
  out.markers().push_back(deleteAll(f));
  const std::map<int, Primitive> prims = fittedPrimitives(graph);
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const reasoning::RemovalStep& s = plan.steps[k];
    const auto it = prims.find(s.remove);
    if (it == prims.end()) continue;
    out.markers().push_back(textMarker(f, "cairn/plan_order", s.remove,
                                       above(it->second, table),
                                       std::to_string(k + 1) + " remove",
                                       colour(0.1, 0.1, 0.1, 1.0)));
  }
  if (!plan.steps.empty()) {
    const reasoning::RemovalStep& first = plan.steps.front();
    if (const auto it = prims.find(first.remove); it != prims.end()) {
      out.markers().push_back(primitiveMarker(f, "cairn/plan_remove", first.remove, it->second,
                                              1.05, colour(0.87, 0.0, 0.0, 0.8)));
    }
    for (int b : first.brace) {
      if (const auto it = prims.find(b); it != prims.end()) {
        out.markers().push_back(primitiveMarker(f, "cairn/plan_brace", b, it->second, 1.05,
                                                colour(0.0, 0.4, 0.8, 0.8)));
      }
    }
  }
  return out;
}

}  // namespace cairn::dds
