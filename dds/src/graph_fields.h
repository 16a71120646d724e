#pragma once
// The checks and conversions of a received support graph, field by field in the wire order,
// shared by the two ways a graph arrives: fromMsg / sceneFromMsg (a generated
// cairn_msgs::msg::SupportGraph, graph_conversion.cpp, scene_conversion.cpp) and the wire type
// (graph_wire.cpp, straight from the CDR payload). Each path reads a field's values into the
// small views below (pointers into the message or the payload, nothing copied) and hands them
// to the same function here, so both accept and reject the same samples with the same messages.
// Also the few derived values both writers need (toMsg and the wire type). Private to dds/src.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/message_header.h"
#include "cairn/dds/message_limits.h"

namespace cairn::dds::detail {

/// A run of `size` values of T stored without alignment guarantees (in a CDR payload, or a
/// vector's data): read with memcpy.
template <class T>
struct PodSpan {
  const unsigned char* data = nullptr;
  std::size_t size = 0;

  PodSpan() = default;
  PodSpan(const unsigned char* d, std::size_t n) : data(d), size(n) {}
  explicit PodSpan(const std::vector<T>& v)
      : data(reinterpret_cast<const unsigned char*>(v.data())), size(v.size()) {}
  T operator[](std::size_t k) const {
    T v;
    std::memcpy(&v, data + k * sizeof(T), sizeof(T));
    return v;
  }
  void copyTo(T* out) const {
    if (size) std::memcpy(out, data, size * sizeof(T));
  }
};
using DoubleSpan = PodSpan<double>;

/// One cairn_msgs/TypeGaussian.
struct GaussianView {
  std::uint8_t type = 0;
  std::uint32_t dimension = 0;
  DoubleSpan mean;
  DoubleSpan covariance;  // packed upper triangle
  std::int32_t hypotheses = 0;
  double effective_samples = 0.0;
  DoubleSpan reach_mean;        // empty: no reach Gaussian
  DoubleSpan reach_covariance;  // packed upper triangle
};

/// One cairn_msgs/Primitive.
struct PrimitiveView {
  std::uint8_t type = 0;
  DoubleSpan state;
};

/// One cairn_msgs/ObjectDistribution. At most kMaxGaussianViews Gaussians are viewed: a fourth
/// one is always rejected (its type is unknown or repeats), so the first four decide.
struct ObjectView {
  static constexpr std::size_t kMaxGaussianViews = 4;
  std::int32_t id = 0;
  std::string_view label;
  std::uint32_t point_count = 0;
  bool fit = false;
  std::string_view problem;
  std::array<double, 3> type_probability{};
  std::size_t gaussian_count = 0;  ///< as in the sample (gaussians holds the first four)
  std::array<GaussianView, kMaxGaussianViews> gaussians;
  std::size_t best_count = 0;  ///< as in the sample (best holds the first)
  PrimitiveView best;
};

/// The header: fromMsg(cairn_msgs::msg::Header)'s checks (string lengths, nanosec < 1e9) into
/// *out. @throws InputError.
void readHeader(std::int32_t sec, std::uint32_t nanosec, std::string_view frame_id,
                std::uint64_t scene_seq, std::string_view source, const MessageLimits& limits,
                MessageHeader* out);

/// The scene fields, in order (sceneFromMsg): the hull's size, then the table (normal, offset
/// and hull already in scene->table), gravity, the object count, then each object.
void checkHullSize(std::size_t points, const MessageLimits& limits);
void checkTable(const perception::ProbabilisticScene& scene);
void readGravity(const Eigen::Vector3d& gravity, perception::ProbabilisticScene* scene);
void checkObjectCount(std::size_t objects, const MessageLimits& limits);

/// Reads the objects of one scene in order: ids ascending from 2, each object's fields and its
/// PrimitiveDistribution (moved in from kept scratch Gaussians).
class ObjectReader {
 public:
  explicit ObjectReader(const MessageLimits& limits) : limits_(limits) {}
  /// The next object into *o (every field overwritten). @throws InputError naming the object.
  void read(const ObjectView& m, perception::ObjectDistribution* o);

 private:
  const MessageLimits& limits_;
  int previous_id_ = kTableId;
  std::array<std::optional<perception::TypeGaussian>, kPrimitiveTypeCount> gaussians_, reach_;
};

/// The graph fields after the scene, in order (fromMsg): object_ids (against the scene's fitted
/// objects) into g->objects; then the summary (method, samples and the counters).
void readObjectIds(PodSpan<std::int32_t> ids, const MessageLimits& limits,
                   reasoning::SupportGraph* g);
void readSummary(bool probabilistic, std::string_view method, std::uint32_t samples,
                 std::uint64_t seed, std::uint32_t failed_samples, std::uint32_t lp_failures,
                 const MessageLimits& limits, reasoning::SupportGraph* g);

/// The edges: the count, then each edge in order (appended to g->edges, cleared and reserved
/// by checkEdgeCount; g->objects and g->samples already read).
void beginEdges(std::size_t edges, const MessageLimits& limits, reasoning::SupportGraph* g);
void readEdge(std::size_t k, std::int32_t supporter, std::int32_t supported, double probability,
              std::uint32_t count, reasoning::SupportGraph* g);

/// The sample edge sets (g->edges and g->samples already read).
void readSampleEdges(const std::vector<std::uint32_t>& offsets,
                     const std::vector<std::uint32_t>& indices, reasoning::SupportGraph* g);

/// The warnings: the count, then each line.
void checkWarningCount(std::size_t lines, const MessageLimits& limits);
void checkWarning(std::string_view line, const MessageLimits& limits);

/// The standing-scene fields (SupportGraph.idl, after the warnings; g->objects, g->samples and
/// g->probabilistic already read) into *g: the counters (stood <= drawn, ...), sample_draws
/// (empty or one ascending draw index below `drawn` per sample) and the per-sample redraws
/// (empty, or m + 1 offsets over objects / attempts of equal length; per sample fitted object
/// ids ascending, attempts >= 1; only in a conditioned graph). The paper's posterior
/// (`standing` false) has none of them. @throws InputError naming the field.
struct StandingView {
  bool standing = false;
  bool conditioned = false;
  std::uint32_t drawn = 0, stood = 0, stood_as_drawn = 0, redraws = 0, repair_analyses = 0;
  PodSpan<std::uint32_t> sample_draws;
  PodSpan<std::uint32_t> redraw_offsets;
  PodSpan<std::int32_t> redraw_objects;
  PodSpan<std::uint32_t> redraw_attempts;
};
void readStanding(const StandingView& v, reasoning::SupportGraph* g);
/// The per-sample redraws of `graph` flattened as SupportGraph.idl sends them (empty when no
/// sample has one).
void flattenRedraws(const reasoning::SupportGraph& graph, std::vector<std::uint32_t>* offsets,
                    std::vector<std::int32_t>* objects, std::vector<std::uint32_t>* attempts);

// ---- writing (toMsg and the wire type)

/// toMsg's checks of a graph before anything is written: one sample edge set per sample (or
/// none) and every index inside the edge list. @throws InputError.
void checkGraphToWrite(const reasoning::SupportGraph& graph);
/// An object's label on the wire: its most likely type, or "unfit".
const char* objectLabel(const perception::ObjectDistribution& o);
/// A count or id field written as uint32: negative values as 0.
inline std::uint32_t nonNegative(int v) { return static_cast<std::uint32_t>(v < 0 ? 0 : v); }

}  // namespace cairn::dds::detail
