#include "cairn/dds/graph_wire.h"

#include <fastcdr/Cdr.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>

#include "cairn/core/error.h"
#include "cairn_msgs/msg/SupportGraph.h"
#include "encapsulation.h"
#include "graph_fields.h"

namespace cairn::dds {
namespace {

// The CDR encapsulation header: representation identifier (2 bytes, big-endian) and options.
constexpr std::size_t kEncapsulation = 4;
constexpr unsigned char kCdrLe[kEncapsulation] = {0x00, 0x01, 0x00, 0x00};
const std::string kPayload = "SupportGraph payload: ";

// ---- writing: one walk over the graph (emit) into one of two sinks, the size or the bytes.
// Positions are relative to the CDR origin (after the encapsulation header), where every value
// is aligned to its size (XCDR1); a sequence's elements are aligned only when there are any,
// as the generated code does.

constexpr std::size_t alignUp(std::size_t pos, std::size_t a) { return (pos + a - 1) & ~(a - 1); }

// Counts the bytes.
struct SizeSink {
  std::size_t pos = 0;
  template <class T>
  void put(T) {
    pos = alignUp(pos, sizeof(T)) + sizeof(T);
  }
  void boolean(bool) { pos += 1; }
  // Strings are written as the generated code does: length (with the NUL) and the bytes up to
  // the first NUL, then a NUL.
  void str(const char* s) {
    put<std::uint32_t>(0);
    pos += std::strlen(s) + 1;
  }
  void str(const std::string& s) { str(s.c_str()); }
  // A sequence's length, then its elements are aligned to `element` bytes if there are any.
  void length(std::size_t n, std::size_t element) {
    put<std::uint32_t>(0);
    if (n) pos = alignUp(pos, element);
  }
  // Values already aligned (after length() or a value of the same size).
  void raw(const void*, std::size_t bytes) { pos += bytes; }
};

// Writes the bytes into a buffer of at least SizeSink's size (no bounds checks here).
struct WriteSink {
  unsigned char* origin;
  std::size_t pos = 0;
  void pad(std::size_t a) {
    const std::size_t to = alignUp(pos, a);
    while (pos < to) origin[pos++] = 0;
  }
  template <class T>
  void put(T v) {
    pad(sizeof(T));
    std::memcpy(origin + pos, &v, sizeof(T));
    pos += sizeof(T);
  }
  void boolean(bool b) { origin[pos++] = b ? 1 : 0; }
  void str(const char* s) {
    const std::size_t n = std::strlen(s);
    put<std::uint32_t>(static_cast<std::uint32_t>(n + 1));
    std::memcpy(origin + pos, s, n);
    origin[pos + n] = 0;
    pos += n + 1;
  }
  void str(const std::string& s) { str(s.c_str()); }
  void length(std::size_t n, std::size_t element) {
    put<std::uint32_t>(static_cast<std::uint32_t>(n));
    if (n) pad(element);
  }
  void raw(const void* p, std::size_t bytes) {
    if (bytes) std::memcpy(origin + pos, p, bytes);
    pos += bytes;
  }
};

template <class Sink>
void vec3(Sink& s, const Eigen::Vector3d& v) {
  s.template put<double>(v.x());
  s.raw(v.data() + 1, 2 * sizeof(double));
}

// The graph in the order and layout of SupportGraph.idl, with toMsg's values (setSceneFields:
// labels, zero type probabilities and no Gaussians for an unfit object, packed covariances).
// The graph was checked (detail::checkGraphToWrite) and its stamp split (toTimeMsg).
template <class Sink>
void emit(const reasoning::SupportGraph& graph, const MessageHeader& header, std::int32_t sec,
          std::uint32_t nanosec, Sink& s) {
  // header
  s.template put<std::int32_t>(sec);
  s.template put<std::uint32_t>(nanosec);
  s.str(header.frame_id);
  s.template put<std::uint64_t>(header.scene_seq);
  s.str(header.source);
  // table, gravity
  const perception::ProbabilisticScene& scene = graph.scene;
  vec3(s, scene.table.normal);
  s.template put<double>(scene.table.offset);
  s.length(scene.table.hull.size(), sizeof(double));
  for (const Eigen::Vector3d& p : scene.table.hull) s.raw(p.data(), 3 * sizeof(double));
  vec3(s, scene.gravity);
  // objects
  s.template put<std::uint32_t>(static_cast<std::uint32_t>(scene.objects.size()));
  for (const perception::ObjectDistribution& o : scene.objects) {
    s.template put<std::int32_t>(o.id);
    s.str(detail::objectLabel(o));
    s.template put<std::uint32_t>(detail::nonNegative(o.point_count));
    s.boolean(o.fit);
    s.str(o.problem);
    const bool has_distribution = o.fit && !o.distribution.empty();
    static constexpr std::array<double, kPrimitiveTypeCount> kNone{};
    const auto& p = has_distribution ? o.distribution.probabilities() : kNone;
    s.template put<double>(p[0]);
    s.raw(p.data() + 1, 2 * sizeof(double));
    std::uint32_t count = 0;
    for (int t = 0; has_distribution && t < kPrimitiveTypeCount; ++t) {
      if (o.distribution.gaussian(static_cast<PrimitiveType>(t))) ++count;
    }
    s.template put<std::uint32_t>(count);
    for (int t = 0; has_distribution && t < kPrimitiveTypeCount; ++t) {
      const auto& g = o.distribution.gaussian(static_cast<PrimitiveType>(t));
      if (!g) continue;
      const std::size_t n = static_cast<std::size_t>(g->mean.size());
      s.template put<std::uint8_t>(static_cast<std::uint8_t>(t));
      s.template put<std::uint32_t>(static_cast<std::uint32_t>(n));
      s.length(n, sizeof(double));
      s.raw(g->mean.data(), n * sizeof(double));
      // The upper triangle row by row (TypeGaussian.idl). The covariance is symmetric
      // (PrimitiveDistribution symmetrizes it, exactly), so row i from the diagonal on is
      // column i from the diagonal down: contiguous in the column-major storage.
      const std::size_t c = static_cast<std::size_t>(g->covariance.rows());
      s.length(c * (c + 1) / 2, sizeof(double));
      const double* cov = g->covariance.data();
      for (std::size_t i = 0; i < c; ++i) s.raw(cov + i * c + i, (c - i) * sizeof(double));
      s.template put<std::int32_t>(g->hypotheses);
      s.template put<double>(g->effective_samples);
      const auto& reach = o.distribution.reachGaussian(static_cast<PrimitiveType>(t));
      s.length(reach ? n : 0, sizeof(double));
      if (reach) s.raw(reach->mean.data(), n * sizeof(double));
      s.length(reach ? c * (c + 1) / 2 : 0, sizeof(double));
      if (reach) {  // symmetric like the covariance (PrimitiveDistribution checks it)
        const double* rc = reach->covariance.data();
        for (std::size_t i = 0; i < c; ++i) s.raw(rc + i * c + i, (c - i) * sizeof(double));
      }
    }
    s.template put<std::uint32_t>(o.best ? 1u : 0u);
    if (o.best) {
      s.template put<std::uint8_t>(static_cast<std::uint8_t>(o.best->type()));
      const Eigen::VectorXd state = o.best->state();
      s.length(static_cast<std::size_t>(state.size()), sizeof(double));
      s.raw(state.data(), static_cast<std::size_t>(state.size()) * sizeof(double));
    }
  }
  // object_ids (int is int32 on every platform cairn builds on)
  static_assert(sizeof(int) == sizeof(std::int32_t), "object ids are written as int32");
  s.length(graph.objects.size(), sizeof(std::int32_t));
  s.raw(graph.objects.data(), graph.objects.size() * sizeof(std::int32_t));
  s.boolean(graph.probabilistic);
  s.str(toString(graph.method));
  s.template put<std::uint32_t>(detail::nonNegative(graph.samples));
  s.template put<std::uint64_t>(graph.seed);
  s.template put<std::uint32_t>(detail::nonNegative(graph.failed_samples));
  s.template put<std::uint32_t>(detail::nonNegative(graph.lp_failures));
  s.template put<std::uint32_t>(static_cast<std::uint32_t>(graph.edges.size()));
  for (const reasoning::SupportGraphEdge& e : graph.edges) {
    s.template put<std::int32_t>(e.supporter);
    s.template put<std::int32_t>(e.supported);
    s.template put<double>(e.probability);
    s.template put<std::uint32_t>(detail::nonNegative(e.count));
  }
  const auto& offsets = graph.sample_edges.offsets();
  const auto& indices = graph.sample_edges.indices();
  s.length(offsets.size(), sizeof(std::uint32_t));
  s.raw(offsets.data(), offsets.size() * sizeof(std::uint32_t));
  s.length(indices.size(), sizeof(std::uint32_t));
  s.raw(indices.data(), indices.size() * sizeof(std::uint32_t));
  s.template put<std::uint32_t>(static_cast<std::uint32_t>(graph.warnings.size()));
  for (const std::string& w : graph.warnings) s.str(w);
  // the standing-scene fields
  s.boolean(graph.standing);
  s.boolean(graph.conditioned);
  s.template put<std::uint32_t>(detail::nonNegative(graph.drawn));
  s.template put<std::uint32_t>(detail::nonNegative(graph.stood));
  s.template put<std::uint32_t>(detail::nonNegative(graph.stood_as_drawn));
  s.template put<std::uint32_t>(detail::nonNegative(graph.redraws));
  s.template put<std::uint32_t>(detail::nonNegative(graph.repair_analyses));
  s.length(graph.sample_draws.size(), sizeof(std::uint32_t));
  for (int d : graph.sample_draws) s.template put<std::uint32_t>(detail::nonNegative(d));
  // sample_redraws flattened (offsets, objects, attempts), without a copy
  const auto& redraws = graph.sample_redraws;
  std::size_t total = 0;
  for (const auto& one : redraws) total += one.size();
  s.length(redraws.empty() ? 0 : redraws.size() + 1, sizeof(std::uint32_t));
  if (!redraws.empty()) {
    std::uint32_t offset = 0;
    s.template put<std::uint32_t>(offset);
    for (const auto& one : redraws) {
      offset += static_cast<std::uint32_t>(one.size());
      s.template put<std::uint32_t>(offset);
    }
  }
  s.length(total, sizeof(std::int32_t));
  for (const auto& one : redraws) {
    for (const reasoning::ObjectRedraw& r : one) s.template put<std::int32_t>(r.object);
  }
  s.length(total, sizeof(std::uint32_t));
  for (const auto& one : redraws) {
    for (const reasoning::ObjectRedraw& r : one)
      s.template put<std::uint32_t>(detail::nonNegative(r.attempt));
  }
}

struct Prepared {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  std::size_t size = 0;  // with the encapsulation header
};

// toMsg's checks, the stamp and the size. @throws InputError as toMsg.
Prepared prepare(const reasoning::SupportGraph& graph, const MessageHeader& header) {
  detail::checkGraphToWrite(graph);
  Prepared p;
  toTimeMsg(header.stamp_ns, &p.sec, &p.nanosec);
  SizeSink size;
  emit(graph, header, p.sec, p.nanosec, size);
  p.size = kEncapsulation + size.pos;
  return p;
}

std::size_t write(const reasoning::SupportGraph& graph, const MessageHeader& header,
                  const Prepared& p, unsigned char* out, std::size_t capacity) {
  if (capacity < p.size) return 0;
  std::memcpy(out, kCdrLe, kEncapsulation);
  WriteSink sink{out + kEncapsulation};
  emit(graph, header, p.sec, p.nanosec, sink);
  return kEncapsulation + sink.pos;
}

// ---- reading

// Reads CDR values from the payload, bounds-checked: every read names its field, and a read
// past the end throws InputError (nothing is read outside [data, data + length)).
class Cursor {
 public:
  Cursor(const unsigned char* origin, std::size_t size) : origin_(origin), size_(size) {}

  template <class T>
  T get(const char* field) {
    pos_ = alignUp(pos_, sizeof(T));
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, origin_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  bool boolean(const char* field) {
    need(1, field);
    const unsigned char b = origin_[pos_++];
    throwInputErrorUnless(b <= 1, [&] {
      return kPayload + field + ": the boolean byte is " + std::to_string(b) +
             " (0 or 1) at byte " + std::to_string(kEncapsulation + pos_ - 1);
    });
    return b == 1;
  }
  // As Fast CDR reads a string: the length counts the bytes with a final NUL, which is dropped.
  std::string_view str(const char* field) {
    const std::uint32_t n = get<std::uint32_t>(field);
    if (n == 0) return {};
    need(n, field);
    const char* s = reinterpret_cast<const char*>(origin_ + pos_);
    pos_ += n;
    return {s, s[n - 1] == '\0' ? n - 1 : n};
  }
  // A sequence of T: its length, then (if any) the values aligned to their size.
  template <class T>
  detail::PodSpan<T> seq(const char* field) {
    const std::uint32_t n = get<std::uint32_t>(field);
    if (n == 0) return {origin_ + pos_, 0};
    pos_ = alignUp(pos_, sizeof(T));
    need(n, sizeof(T), field);
    detail::PodSpan<T> span(origin_ + pos_, n);
    pos_ += static_cast<std::size_t>(n) * sizeof(T);
    return span;
  }
  // `count` values of T at the position, aligned to their size (an array, or after seqLength).
  template <class T>
  detail::PodSpan<T> array(std::size_t count, const char* field) {
    pos_ = alignUp(pos_, sizeof(T));
    need(count, sizeof(T), field);
    detail::PodSpan<T> span(origin_ + pos_, count);
    pos_ += count * sizeof(T);
    return span;
  }
  // Throws (truncated) unless `count` values of at least `size` bytes can follow.
  void room(std::size_t count, std::size_t size, const char* field) { need(count, size, field); }
  Eigen::Vector3d vec3(const char* field) {
    const detail::DoubleSpan v = array<double>(3, field);
    return {v[0], v[1], v[2]};
  }

 private:
  void need(std::size_t bytes, const char* field) { need(bytes, 1, field); }
  // Room for `count` values of `size` bytes at the position (no overflow: divides; `size` is
  // a constant where this is inlined).
  void need(std::size_t count, std::size_t size, const char* field) {
    if (__builtin_expect(pos_ <= size_ && count <= (size_ - pos_) / size, 1)) return;
    truncated(count, size, field);
  }
  [[noreturn]] __attribute__((noinline, cold)) void truncated(std::size_t count, std::size_t size,
                                                              const char* field) const {
    throw InputError(kPayload + "truncated: " + field + " needs " + std::to_string(count) + " x " +
                     std::to_string(size) + " bytes at byte " +
                     std::to_string(kEncapsulation + pos_) + ", the payload has " +
                     std::to_string(kEncapsulation + size_));
  }

  const unsigned char* origin_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

// One object's fields into *v (the first ObjectView::kMaxGaussianViews Gaussians). Returns
// false when there are more (the rest is not read: ObjectReader rejects the object).
bool readObject(Cursor& in, detail::ObjectView* v) {
  v->id = in.get<std::int32_t>("objects.id");
  v->label = in.str("objects.label");
  v->point_count = in.get<std::uint32_t>("objects.point_count");
  v->fit = in.boolean("objects.fit");
  v->problem = in.str("objects.problem");
  const detail::DoubleSpan p = in.array<double>(3, "objects.type_probability");
  v->type_probability = {p[0], p[1], p[2]};
  v->gaussian_count = in.get<std::uint32_t>("objects.gaussians");
  const std::size_t viewed = std::min(v->gaussian_count, detail::ObjectView::kMaxGaussianViews);
  for (std::size_t k = 0; k < viewed; ++k) {
    detail::GaussianView& g = v->gaussians[k];
    g.type = in.get<std::uint8_t>("objects.gaussians.type");
    g.dimension = in.get<std::uint32_t>("objects.gaussians.dimension");
    g.mean = in.seq<double>("objects.gaussians.mean");
    g.covariance = in.seq<double>("objects.gaussians.covariance");
    g.hypotheses = in.get<std::int32_t>("objects.gaussians.hypotheses");
    g.effective_samples = in.get<double>("objects.gaussians.effective_samples");
    g.reach_mean = in.seq<double>("objects.gaussians.reach_mean");
    g.reach_covariance = in.seq<double>("objects.gaussians.reach_covariance");
  }
  if (viewed < v->gaussian_count) {
    v->best_count = 0;
    return false;
  }
  v->best_count = in.get<std::uint32_t>("objects.best");
  // ObjectReader rejects more than one; the rest is not read then.
  if (v->best_count >= 1) {
    v->best.type = in.get<std::uint8_t>("objects.best.type");
    v->best.state = in.seq<double>("objects.best.state");
  }
  return v->best_count <= 1;
}

void copyU32(detail::PodSpan<std::uint32_t> span, std::vector<std::uint32_t>* out) {
  out->resize(span.size);
  span.copyTo(out->data());
}

}  // namespace

std::size_t graphWireSize(const reasoning::SupportGraph& graph, const MessageHeader& header) {
  return prepare(graph, header).size;
}

std::size_t writeGraphWire(const reasoning::SupportGraph& graph, const MessageHeader& header,
                           unsigned char* out, std::size_t capacity) {
  return write(graph, header, prepare(graph, header), out, capacity);
}

void readGraphWire(const unsigned char* data, std::size_t length, const MessageLimits& limits,
                   GraphMessage* result, GraphWireScratch* scratch) {
  throwInputErrorUnless(length >= kEncapsulation, [&] {
    return kPayload + std::to_string(length) +
           " bytes, shorter than the 4-byte encapsulation header";
  });
  const unsigned kind = (static_cast<unsigned>(data[0]) << 8) | data[1];
  throwInputErrorUnless(kind == 0x0001, [&] {
    char hex[8];
    std::snprintf(hex, sizeof(hex), "0x%04x", kind);
    return kPayload + "encapsulation " + hex + " (" + detail::encapsulationName(kind) +
           ") is not supported: only CDR little-endian (0x0001, XCDR1) is read";
  });
  GraphWireScratch local;
  GraphWireScratch& tmp = scratch ? *scratch : local;
  Cursor in(data + kEncapsulation, length - kEncapsulation);
  GraphMessage& out = *result;
  // The order of SupportGraph.idl; each field's checks are detail's, as fromMsg's.
  {
    const auto sec = in.get<std::int32_t>("header.stamp.sec");
    const auto nanosec = in.get<std::uint32_t>("header.stamp.nanosec");
    const std::string_view frame = in.str("header.frame_id");
    const auto seq = in.get<std::uint64_t>("header.scene_seq");
    const std::string_view source = in.str("header.source");
    detail::readHeader(sec, nanosec, frame, seq, source, limits, &out.header);
  }
  reasoning::SupportGraph& g = out.graph;
  perception::ProbabilisticScene& scene = g.scene;
  scene.table.normal = in.vec3("table.normal");
  scene.table.offset = in.get<double>("table.offset");
  const std::uint32_t hull = in.get<std::uint32_t>("table.hull");
  detail::checkHullSize(hull, limits);
  const detail::DoubleSpan points =
      hull ? in.array<double>(3 * std::size_t{hull}, "table.hull") : detail::DoubleSpan();
  scene.table.hull.resize(hull);
  for (std::size_t k = 0; k < hull; ++k) {
    scene.table.hull[k] = {points[3 * k], points[3 * k + 1], points[3 * k + 2]};
  }
  detail::checkTable(scene);
  detail::readGravity(in.vec3("gravity"), &scene);
  const std::uint32_t objects = in.get<std::uint32_t>("objects");
  detail::checkObjectCount(objects, limits);
  // An object takes at least 40 bytes on the wire (id, label, point count, fit, problem, type
  // probabilities, counts): a forged count is refused before the objects are allocated.
  in.room(objects, 40, "objects");
  scene.objects.resize(objects);
  detail::ObjectReader reader(limits);
  detail::ObjectView view;
  for (std::size_t k = 0; k < objects; ++k) {
    const bool complete = readObject(in, &view);
    reader.read(view, &scene.objects[k]);
    // Not reached: ObjectReader rejects what readObject did not read to the end.
    throwInputErrorUnless(complete, [&] { return kPayload + "objects: unreadable object"; });
  }
  scene.source = out.header.source;
  detail::readObjectIds(in.seq<std::int32_t>("object_ids"), limits, &g);
  {
    const bool probabilistic = in.boolean("probabilistic");
    const std::string_view method = in.str("method");
    const auto samples = in.get<std::uint32_t>("samples");
    const auto seed = in.get<std::uint64_t>("seed");
    const auto failed = in.get<std::uint32_t>("failed_samples");
    const auto lp = in.get<std::uint32_t>("lp_failures");
    detail::readSummary(probabilistic, method, samples, seed, failed, lp, limits, &g);
  }
  const std::uint32_t edges = in.get<std::uint32_t>("edges");
  detail::beginEdges(edges, limits, &g);
  for (std::size_t k = 0; k < edges; ++k) {
    const auto supporter = in.get<std::int32_t>("edges.supporter");
    const auto supported = in.get<std::int32_t>("edges.supported");
    const auto probability = in.get<double>("edges.probability");
    const auto count = in.get<std::uint32_t>("edges.count");
    detail::readEdge(k, supporter, supported, probability, count, &g);
  }
  copyU32(in.seq<std::uint32_t>("sample_edge_offsets"), &tmp.offsets);
  copyU32(in.seq<std::uint32_t>("sample_edge_indices"), &tmp.indices);
  detail::readSampleEdges(tmp.offsets, tmp.indices, &g);
  const std::uint32_t warnings = in.get<std::uint32_t>("warnings");
  detail::checkWarningCount(warnings, limits);
  g.warnings.resize(warnings);
  for (std::size_t k = 0; k < warnings; ++k) {
    const std::string_view w = in.str("warnings");
    detail::checkWarning(w, limits);
    g.warnings[k].assign(w.data(), w.size());
  }
  detail::StandingView st;
  st.standing = in.boolean("standing");
  st.conditioned = in.boolean("conditioned");
  st.drawn = in.get<std::uint32_t>("drawn");
  st.stood = in.get<std::uint32_t>("stood");
  st.stood_as_drawn = in.get<std::uint32_t>("stood_as_drawn");
  st.redraws = in.get<std::uint32_t>("redraws");
  st.repair_analyses = in.get<std::uint32_t>("repair_analyses");
  st.sample_draws = in.seq<std::uint32_t>("sample_draws");
  st.redraw_offsets = in.seq<std::uint32_t>("sample_redraw_offsets");
  st.redraw_objects = in.seq<std::int32_t>("sample_redraw_objects");
  st.redraw_attempts = in.seq<std::uint32_t>("sample_redraw_attempts");
  detail::readStanding(st, &g);
}

// ---- the sample and the type

void GraphWireSample::set(const reasoning::SupportGraph& graph, const MessageHeader& header) {
  const Prepared p = prepare(graph, header);
  to_write_ = &graph;
  header_to_write_ = &header;
  size_to_write_ = p.size;
  stamp_sec_to_write_ = p.sec;
  stamp_nanosec_to_write_ = p.nanosec;
}

void GraphWireSample::receive(const unsigned char* data, std::size_t length,
                              const MessageLimits& limits) {
  error_.clear();
  received_.reset();
  // A graph made earlier that only this sample holds now (the reader dropped it): its storage
  // is reused. use_count() is a relaxed load; the fence orders the reads below after the other
  // holders' last use (their release of the count).
  for (const std::shared_ptr<GraphMessage>& made : made_) {
    if (made && made.use_count() == 1) {
      std::atomic_thread_fence(std::memory_order_acquire);
      received_ = made;
      break;
    }
  }
  if (!received_) {
    made_[next_] = std::make_shared<GraphMessage>();
    received_ = made_[next_];
    next_ = (next_ + 1) % made_.size();
  }
  received_->header.scene_seq = 0;
  try {
    readGraphWire(data, length, limits, received_.get(), &scratch_);
  } catch (const InputError& e) {
    error_ = e.what();
  } catch (const std::exception& e) {
    error_ = kPayload + e.what();
  }
  scene_seq_ = received_->header.scene_seq;
  if (!error_.empty()) received_.reset();
}

SupportGraphWireType::SupportGraphWireType(MessageLimits limits) : limits_(std::move(limits)) {
  setName(kTypeName);
  // The generated type's maximum size (it sizes Fast DDS's payload pools the same way).
  std::size_t type_size = cairn_msgs::msg::SupportGraph::getMaxCdrSerializedSize();
  type_size += eprosima::fastcdr::Cdr::alignment(type_size, 4);
  m_typeSize = static_cast<std::uint32_t>(type_size) + 4;
  m_isGetKeyDefined = false;
}

bool SupportGraphWireType::serialize(void* data,
                                     eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  const auto* s = static_cast<const GraphWireSample*>(data);
  if (!s->graphToWrite() || !s->headerToWrite()) return false;
  try {
    Prepared p;  // as set() prepared it
    p.size = s->size_to_write_;
    p.sec = s->stamp_sec_to_write_;
    p.nanosec = s->stamp_nanosec_to_write_;
    const std::size_t n =
        write(*s->graphToWrite(), *s->headerToWrite(), p, payload->data, payload->max_size);
    if (n == 0) return false;
    payload->length = static_cast<std::uint32_t>(n);
    payload->encapsulation = CDR_LE;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

bool SupportGraphWireType::deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload,
                                       void* data) {
  // Always true: a rejected sample reaches the reader with its error (see the file comment).
  static_cast<GraphWireSample*>(data)->receive(payload->data, payload->length, limits_);
  return true;
}

std::function<std::uint32_t()> SupportGraphWireType::getSerializedSizeProvider(void* data) {
  const std::size_t size = static_cast<const GraphWireSample*>(data)->sizeToWrite();
  return [size]() -> std::uint32_t { return static_cast<std::uint32_t>(size); };
}

void* SupportGraphWireType::createData() { return new GraphWireSample(); }

void SupportGraphWireType::deleteData(void* data) { delete static_cast<GraphWireSample*>(data); }

bool SupportGraphWireType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) {
  return false;  // no key (as the generated type: SupportGraph has none)
}

}  // namespace cairn::dds
