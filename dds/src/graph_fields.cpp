#include "graph_fields.h"

#include <algorithm>
#include <cmath>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"

namespace cairn::dds::detail {
namespace {

const std::string kWhat = "SupportGraph: ";
constexpr std::int64_t kNsPerSecond = 1'000'000'000;

void checkHeaderString(std::string_view s, const char* field, const MessageLimits& limits) {
  throwInputErrorUnless(s.size() <= limits.max_string, [&] {
    return std::string("header.") + field + ": " + std::to_string(s.size()) +
           " characters, more than the limit " + std::to_string(limits.max_string);
  });
}

bool allFinite(DoubleSpan v) {
  for (std::size_t k = 0; k < v.size; ++k) {
    if (!std::isfinite(v[k])) return false;
  }
  return true;
}

bool sortedContains(const std::vector<int>& ids, int id) {
  return std::binary_search(ids.begin(), ids.end(), id);
}

template <class FieldFn>
Primitive primitiveFromView(const PrimitiveView& m, FieldFn&& field) {
  throwInputErrorUnless(m.type < kPrimitiveTypeCount, [&] {
    return field() + ".type: unknown primitive type " + std::to_string(m.type) +
           " (0 box, 1 cylinder, 2 sphere)";
  });
  const PrimitiveType type = static_cast<PrimitiveType>(m.type);
  const std::size_t dim = static_cast<std::size_t>(stateDimension(type));
  throwInputErrorUnless(m.state.size == dim, [&] {
    return field() + ".state: " + std::to_string(m.state.size) + " values, a " + toString(type) +
           " has " + std::to_string(dim);
  });
  throwInputErrorUnless(allFinite(m.state),
                        [&] { return field() + ".state: a value is not finite"; });
  Eigen::VectorXd state(static_cast<Eigen::Index>(dim));
  m.state.copyTo(state.data());
  try {
    return Primitive::fromState(type, state);
  } catch (const InputError& e) {
    throw InputError(field() + ": " + e.what());
  }
}

// The number of values of a packed symmetric n x n matrix (its upper triangle).
constexpr std::size_t packedSize(std::size_t n) { return n * (n + 1) / 2; }

// Cheap necessary conditions for positive semi-definiteness of a symmetric matrix (see
// readGaussians), relative to the largest magnitude like PrimitiveDistribution's own tolerance
// (eigenvalues >= -1e-9 scale), and no stricter than it: what it accepts passes here.
bool covariancePassesQuickChecks(const Eigen::MatrixXd& c) {
  const Eigen::Index n = c.rows();
  const double scale = std::max(1e-300, c.cwiseAbs().maxCoeff());
  const double tol = 1e-9 * scale;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (c(i, i) < -tol) return false;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const double di = std::max(c(i, i), 0.0);
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double dj = std::max(c(j, j), 0.0);
      const double off = c(i, j);
      // Accepted by the full test => C + tol I is PSD => its 2x2 minors are >= 0.
      if (off * off > (di + tol) * (dj + tol)) return false;
    }
  }
  return true;
}

// Reads the Gaussians of object `m` into *gaussians (scratch; a type absent from the sample is
// reset), checking each in the sample's order. `full_checks` adds the checks that
// PrimitiveDistribution repeats (finite mean and covariance) and the O(n^2) necessary
// conditions for positive semi-definiteness (see covariancePassesQuickChecks): only for the
// error message, after PrimitiveDistribution (the full test) has rejected the object.
// The packed upper triangle of an n x n symmetric matrix into *c: row by row, it is the lower
// triangle column by column (the column-major storage's order from each diagonal entry down);
// each value also goes to its mirror. Symmetric by construction.
void unpackCovariance(DoubleSpan packed_values, Eigen::Index n, Eigen::MatrixXd* out) {
  out->resize(n, n);
  double* c = out->data();
  std::size_t packed = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) {
      const double v = packed_values[packed++];
      c[j * n + i] = v;  // (i, j)
      c[i * n + j] = v;  // (j, i)
    }
  }
}

template <class FieldFn>
void readGaussians(
    const ObjectView& m, const FieldFn& field, bool full_checks,
    std::array<std::optional<perception::TypeGaussian>, kPrimitiveTypeCount>* gaussians,
    std::array<std::optional<perception::TypeGaussian>, kPrimitiveTypeCount>* reach) {
  std::array<bool, kPrimitiveTypeCount> present{};
  const std::size_t viewed = std::min(m.gaussian_count, ObjectView::kMaxGaussianViews);
  for (std::size_t k = 0; k < viewed; ++k) {
    const GaussianView& gm = m.gaussians[k];
    throwInputErrorUnless(gm.type < kPrimitiveTypeCount, [&] {
      return field() + ".gaussians.type: unknown primitive type " + std::to_string(gm.type) +
             " (0 box, 1 cylinder, 2 sphere)";
    });
    const PrimitiveType type = static_cast<PrimitiveType>(gm.type);
    const auto gfield = [&] { return field() + "." + toString(type); };
    throwInputErrorUnless(!present[gm.type], [&] { return gfield() + ": the type appears twice"; });
    const std::uint32_t dim = static_cast<std::uint32_t>(stateDimension(type));
    throwInputErrorUnless(gm.dimension == dim, [&] {
      return gfield() + ".dimension: " + std::to_string(gm.dimension) + ", a " + toString(type) +
             " state has " + std::to_string(dim);
    });
    throwInputErrorUnless(gm.mean.size == dim, [&] {
      return gfield() + ".mean: " + std::to_string(gm.mean.size) + " values for dimension " +
             std::to_string(dim);
    });
    throwInputErrorUnless(gm.covariance.size == packedSize(dim), [&] {
      return gfield() + ".covariance: " + std::to_string(gm.covariance.size) +
             " values for dimension " + std::to_string(dim) + " (need the upper triangle, " +
             std::to_string(packedSize(dim)) + ")";
    });
    throwInputErrorUnless(!full_checks || allFinite(gm.mean),
                          [&] { return gfield() + ".mean: a value is not finite"; });
    throwInputErrorUnless(!full_checks || allFinite(gm.covariance),
                          [&] { return gfield() + ".covariance: a value is not finite"; });
    throwInputErrorUnless(std::isfinite(gm.effective_samples) && gm.effective_samples >= 0, [&] {
      return gfield() + ".effective_samples: not a finite non-negative number";
    });
    throwInputErrorUnless(gm.hypotheses >= 0, [&] { return gfield() + ".hypotheses: negative"; });
    present[gm.type] = true;
    if (!(*gaussians)[gm.type]) (*gaussians)[gm.type].emplace();
    perception::TypeGaussian& g = *(*gaussians)[gm.type];
    g.type = type;
    g.mean.resize(dim);
    gm.mean.copyTo(g.mean.data());
    unpackCovariance(gm.covariance, dim, &g.covariance);
    // O(n^2) necessary conditions for a positive semi-definite matrix: a non-negative
    // diagonal and |c_ij| <= sqrt(c_ii c_jj) (every 2x2 principal minor >= 0), within the same
    // relative tolerance as the full test (PrimitiveDistribution's), which rejects whatever
    // fails them; they give the more specific message.
    throwInputErrorUnless(!full_checks || covariancePassesQuickChecks(g.covariance), [&] {
      return gfield() +
             ": the covariance is not positive semi-definite (a negative diagonal "
             "entry or an off-diagonal entry beyond its 2x2 minor)";
    });
    g.hypotheses = gm.hypotheses;
    g.effective_samples = gm.effective_samples;
    // The reach Gaussian: none (both empty) or the type's dimension like the Gaussian; the
    // rest (a sphere has none, positive semi-definite) is PrimitiveDistribution's check.
    throwInputErrorUnless(gm.reach_mean.size == 0 ? gm.reach_covariance.size == 0
                                                  : gm.reach_mean.size == dim &&
                                                        gm.reach_covariance.size ==
                                                            packedSize(dim),
                          [&] {
                            return gfield() + ".reach: " + std::to_string(gm.reach_mean.size) +
                                   " mean and " + std::to_string(gm.reach_covariance.size) +
                                   " covariance values (none, or " + std::to_string(dim) +
                                   " and " + std::to_string(packedSize(dim)) + ")";
                          });
    if (gm.reach_mean.size == 0) {
      (*reach)[gm.type].reset();
      continue;
    }
    throwInputErrorUnless(!full_checks || (allFinite(gm.reach_mean) &&
                                           allFinite(gm.reach_covariance)),
                          [&] { return gfield() + ".reach: a value is not finite"; });
    if (!(*reach)[gm.type]) (*reach)[gm.type].emplace();
    perception::TypeGaussian& r = *(*reach)[gm.type];
    r.type = type;
    r.mean.resize(dim);
    gm.reach_mean.copyTo(r.mean.data());
    unpackCovariance(gm.reach_covariance, dim, &r.covariance);
    throwInputErrorUnless(!full_checks || covariancePassesQuickChecks(r.covariance), [&] {
      return gfield() + ".reach: the covariance is not positive semi-definite";
    });
    r.hypotheses = gm.hypotheses;
    r.effective_samples = gm.effective_samples;
  }
  // Not reached with more than kMaxGaussianViews Gaussians: the last viewed one repeats a type
  // or has an unknown one.
  throwInputErrorUnless(m.gaussian_count <= ObjectView::kMaxGaussianViews,
                        [&] { return field() + ".gaussians: more than one per type"; });
  for (int k = 0; k < kPrimitiveTypeCount; ++k) {
    if (!present[k]) {
      (*gaussians)[k].reset();
      (*reach)[k].reset();
    }
  }
}

}  // namespace

void readHeader(std::int32_t sec, std::uint32_t nanosec, std::string_view frame_id,
                std::uint64_t scene_seq, std::string_view source, const MessageLimits& limits,
                MessageHeader* out) {
  checkHeaderString(frame_id, "frame_id", limits);
  checkHeaderString(source, "source", limits);
  throwInputErrorUnless(nanosec < kNsPerSecond, [&] {
    return "header.stamp.nanosec: " + std::to_string(nanosec) + " is not below 1e9";
  });
  out->stamp_ns =
      static_cast<std::int64_t>(sec) * kNsPerSecond + static_cast<std::int64_t>(nanosec);
  out->frame_id.assign(frame_id.data(), frame_id.size());
  out->scene_seq = scene_seq;
  out->source.assign(source.data(), source.size());
}

void checkHullSize(std::size_t points, const MessageLimits& limits) {
  throwInputErrorUnless(points <= limits.max_hull_points, [&] {
    return kWhat + "table.hull: " + std::to_string(points) + " points, more than the limit " +
           std::to_string(limits.max_hull_points);
  });
}

void checkTable(const perception::ProbabilisticScene& scene) {
  const std::string table_problem = scene.table.problem();
  throwInputErrorUnless(table_problem.empty(), [&] { return kWhat + "table: " + table_problem; });
}

void readGravity(const Eigen::Vector3d& gravity, perception::ProbabilisticScene* scene) {
  scene->gravity = gravity;
  throwInputErrorUnless(gravity.allFinite() && gravity.norm() > 0.0,
                        [&] { return kWhat + "gravity: not a finite non-zero vector"; });
}

void checkObjectCount(std::size_t objects, const MessageLimits& limits) {
  throwInputErrorUnless(objects <= limits.max_objects, [&] {
    return kWhat + std::to_string(objects) + " objects, more than the limit " +
           std::to_string(limits.max_objects);
  });
}

void ObjectReader::read(const ObjectView& m, perception::ObjectDistribution* out) {
  // Error messages are built only on failure (throwInputErrorUnless with a message function):
  // this runs per object and per Gaussian on every received graph.
  const auto field = [&] { return kWhat + "object " + std::to_string(m.id); };
  throwInputErrorUnless(m.id > kTableId, [&] { return field() + ": id must be >= 2"; });
  throwInputErrorUnless(m.id > previous_id_, [&] {
    return field() + ": ids repeat or are not sorted (after " + std::to_string(previous_id_) + ")";
  });
  previous_id_ = m.id;
  throwInputErrorUnless(
      m.label.size() <= limits_.max_string && m.problem.size() <= limits_.max_string,
      [&] { return field() + ": label or problem longer than the limit"; });
  throwInputErrorUnless(m.point_count <= limits_.max_points,
                        [&] { return field() + ": point_count beyond the cloud limit"; });
  perception::ObjectDistribution& o = *out;
  o.id = m.id;
  o.point_count = static_cast<int>(m.point_count);
  o.fit = m.fit;
  o.problem.assign(m.problem.data(), m.problem.size());
  std::array<double, kPrimitiveTypeCount> p{};
  for (int k = 0; k < kPrimitiveTypeCount; ++k) {
    p[k] = m.type_probability[k];
    throwInputErrorUnless(std::isfinite(p[k]),
                          [&] { return field() + ".type_probability: not finite"; });
  }
  const bool any_probability = p[0] != 0.0 || p[1] != 0.0 || p[2] != 0.0;
  try {
    readGaussians(m, field, false, &gaussians_, &reach_);
    if (o.fit) {
      try {
        o.distribution =
            perception::PrimitiveDistribution(p, std::move(gaussians_), std::move(reach_));
      } catch (const InputError& e) {
        throw InputError(field() + ": " + e.what());
      }
    } else {
      throwInputErrorUnless(!any_probability && m.gaussian_count == 0,
                            [&] { return field() + ": unfit but has a type distribution"; });
      o.distribution = perception::PrimitiveDistribution();
    }
  } catch (const InputError&) {
    // Rejected: the Gaussians' checks again, now all of them, in the sample's order, so that
    // the first failing check names the problem (as when each Gaussian was checked in full
    // before the next one); else the first error stands.
    readGaussians(m, field, true, &gaussians_, &reach_);
    throw;
  }
  throwInputErrorUnless(m.best_count <= 1,
                        [&] { return field() + ".best: more than one primitive"; });
  if (m.best_count == 0) {
    o.best.reset();
  } else {
    o.best = primitiveFromView(m.best, [&] { return field() + ".best"; });
  }
}

void readObjectIds(PodSpan<std::int32_t> ids, const MessageLimits& limits,
                   reasoning::SupportGraph* g) {
  // The scene's objects are sorted by id (ObjectReader checks it) and object_ids must be
  // ascending: one merge walk finds each id among the fitted objects.
  throwInputErrorUnless(ids.size <= limits.max_objects,
                        [&] { return kWhat + "object_ids: more than the object limit"; });
  int previous = kTableId;
  auto object = g->scene.objects.begin();
  g->objects.resize(ids.size);
  for (std::size_t k = 0; k < ids.size; ++k) {
    const int id = ids[k];
    throwInputErrorUnless(id > previous, [&] {
      return kWhat + "object_ids: not ascending at " + std::to_string(id);
    });
    while (object != g->scene.objects.end() && object->id < id) ++object;
    throwInputErrorUnless(object != g->scene.objects.end() && object->id == id && object->fit, [&] {
      return kWhat + "object_ids: unknown id " + std::to_string(id) +
             " (not a fitted object of the scene)";
    });
    previous = id;
    g->objects[k] = id;
  }
}

void readSummary(bool probabilistic, std::string_view method, std::uint32_t samples,
                 std::uint64_t seed, std::uint32_t failed_samples, std::uint32_t lp_failures,
                 const MessageLimits& limits, reasoning::SupportGraph* g) {
  g->probabilistic = probabilistic;
  throwInputErrorUnless(method.size() <= limits.max_string,
                        [&] { return kWhat + "method: too long"; });
  const auto m = reasoning::supportMethodFromString(method);
  throwInputErrorUnless(m.has_value(), [&] {
    return kWhat + "method: unknown '" + std::string(method) + "' (steq, steq-sp)";
  });
  g->method = *m;
  throwInputErrorUnless(samples <= limits.max_samples, [&] {
    return kWhat + "samples: " + std::to_string(samples) + ", more than the limit " +
           std::to_string(limits.max_samples);
  });
  throwInputErrorUnless(failed_samples <= samples && lp_failures <= samples,
                        [&] { return kWhat + "failed_samples / lp_failures exceed samples"; });
  g->samples = static_cast<int>(samples);
  g->seed = seed;
  g->failed_samples = static_cast<int>(failed_samples);
  g->lp_failures = static_cast<int>(lp_failures);
}

void beginEdges(std::size_t edges, const MessageLimits& limits, reasoning::SupportGraph* g) {
  throwInputErrorUnless(edges <= limits.max_edges, [&] {
    return kWhat + std::to_string(edges) + " edges, more than the limit " +
           std::to_string(limits.max_edges);
  });
  g->edges.clear();
  // The count is the sender's: reserve no more than a small graph needs (the edges themselves
  // must still be in the payload; the vector grows with them).
  g->edges.reserve(std::min<std::size_t>(edges, 4096));
}

void readEdge(std::size_t k, std::int32_t supporter, std::int32_t supported, double probability,
              std::uint32_t count, reasoning::SupportGraph* g) {
  const std::vector<int>& known = g->objects;  // ascending (readObjectIds)
  auto field = [&](const std::string& problem) {
    return kWhat + "edges[" + std::to_string(k) + "] " + std::to_string(supporter) + " -> " +
           std::to_string(supported) + ": " + problem;
  };
  throwInputErrorUnless(supporter == kTableId || sortedContains(known, supporter),
                        [&] { return field("unknown supporter id " + std::to_string(supporter)); });
  throwInputErrorUnless(sortedContains(known, supported),
                        [&] { return field("unknown supported id " + std::to_string(supported)); });
  throwInputErrorUnless(supporter != supported, [&] { return field("self edge"); });
  throwInputErrorUnless(g->edges.empty() || std::pair<int, int>(g->edges.back().supporter,
                                                                g->edges.back().supported) <
                                                std::pair<int, int>(supporter, supported),
                        [&] { return field("edges not sorted or repeated"); });
  throwInputErrorUnless(
      std::isfinite(probability) && probability >= 0.0 && probability <= 1.0,
      [&] { return field("probability " + std::to_string(probability) + " is not in [0, 1]"); });
  throwInputErrorUnless(count <= static_cast<std::uint32_t>(g->samples),
                        [&] { return field("count exceeds samples"); });
  reasoning::SupportGraphEdge e;
  e.supporter = supporter;
  e.supported = supported;
  e.probability = probability;
  e.count = static_cast<int>(count);
  g->edges.push_back(e);
}

void readSampleEdges(const std::vector<std::uint32_t>& offsets,
                     const std::vector<std::uint32_t>& indices, reasoning::SupportGraph* g) {
  // O(size), into the graph's own storage: offsets, index range, each sample a set.
  try {
    g->sample_edges.assign(offsets, indices, static_cast<std::size_t>(g->samples), g->edges.size());
  } catch (const InputError& e) {
    throw InputError(kWhat + "sample edges: " + e.what());
  }
}

void checkWarningCount(std::size_t lines, const MessageLimits& limits) {
  throwInputErrorUnless(lines <= limits.max_edges,
                        [&] { return kWhat + "warnings: more than the limit"; });
}

void checkWarning(std::string_view line, const MessageLimits& limits) {
  throwInputErrorUnless(line.size() <= limits.max_string,
                        [&] { return kWhat + "warnings: a line is too long"; });
}

void readStanding(const StandingView& v, reasoning::SupportGraph* g) {
  const std::uint32_t samples = static_cast<std::uint32_t>(g->samples);
  auto field = [](const char* name) { return kWhat + name + ": "; };
  if (!v.standing) {
    throwInputErrorUnless(!v.conditioned && v.stood == 0 && v.stood_as_drawn == 0 &&
                              v.redraws == 0 && v.repair_analyses == 0 &&
                              v.drawn <= samples && v.sample_draws.size == 0 &&
                              v.redraw_offsets.size == 0 && v.redraw_objects.size == 0 &&
                              v.redraw_attempts.size == 0,
                          [&] {
                            return field("standing") +
                                   "false (the paper's posterior), but standing fields are set";
                          });
  } else {
    throwInputErrorUnless(g->probabilistic, [&] {
      return field("standing") + "true for a deterministic graph";
    });
    throwInputErrorUnless(v.drawn >= samples, [&] {
      return field("drawn") + std::to_string(v.drawn) + ", fewer than the " +
             std::to_string(samples) + " samples";
    });
    throwInputErrorUnless(v.stood <= v.drawn && v.stood_as_drawn <= v.stood, [&] {
      return field("stood") + "stood " + std::to_string(v.stood) + " / stood_as_drawn " +
             std::to_string(v.stood_as_drawn) + " exceed drawn " + std::to_string(v.drawn);
    });
    throwInputErrorUnless(!v.conditioned || v.stood >= samples, [&] {
      return field("stood") + std::to_string(v.stood) +
             " standing draws for a conditioned graph of " + std::to_string(samples) + " samples";
    });
  }
  throwInputErrorUnless(v.sample_draws.size == 0 || v.sample_draws.size == samples, [&] {
    return field("sample_draws") + std::to_string(v.sample_draws.size) + " entries for " +
           std::to_string(samples) + " samples (none, or one per sample)";
  });
  g->sample_draws.resize(v.sample_draws.size);
  for (std::size_t i = 0; i < v.sample_draws.size; ++i) {
    const std::uint32_t d = v.sample_draws[i];
    throwInputErrorUnless(d < v.drawn && (i == 0 || d > v.sample_draws[i - 1]), [&] {
      return field("sample_draws") + "entry " + std::to_string(i) + " (" + std::to_string(d) +
             ") is not ascending below drawn " + std::to_string(v.drawn);
    });
    g->sample_draws[i] = static_cast<int>(d);
  }
  g->sample_redraws.clear();
  const std::size_t n = v.redraw_objects.size;
  throwInputErrorUnless(v.redraw_attempts.size == n, [&] {
    return field("sample_redraw_attempts") + std::to_string(v.redraw_attempts.size) +
           " entries for " + std::to_string(n) + " sample_redraw_objects";
  });
  if (v.redraw_offsets.size == 0) {
    throwInputErrorUnless(n == 0, [&] {
      return field("sample_redraw_offsets") + "empty, but there are redrawn objects";
    });
  } else {
    throwInputErrorUnless(v.conditioned, [&] {
      return field("sample_redraw_offsets") + "redraws in a graph not conditioned on standing";
    });
    throwInputErrorUnless(v.redraw_offsets.size == std::size_t{samples} + 1 &&
                              v.redraw_offsets[0] == 0 && v.redraw_offsets[samples] == n,
                          [&] {
                            return field("sample_redraw_offsets") +
                                   std::to_string(v.redraw_offsets.size) +
                                   " offsets (need samples + 1, from 0 to the " +
                                   std::to_string(n) + " redrawn objects)";
                          });
    g->sample_redraws.resize(samples);
    for (std::uint32_t i = 0; i < samples; ++i) {
      const std::uint32_t from = v.redraw_offsets[i], to = v.redraw_offsets[i + 1];
      throwInputErrorUnless(from <= to && to <= n, [&] {
        return field("sample_redraw_offsets") + "not ascending at sample " + std::to_string(i);
      });
      throwInputErrorUnless(to - from <= g->objects.size(), [&] {
        return field("sample_redraw_objects") + "sample " + std::to_string(i) +
               " redraws more objects than the graph has";
      });
      std::vector<reasoning::ObjectRedraw>& one = g->sample_redraws[i];
      one.resize(to - from);
      for (std::uint32_t k = from; k < to; ++k) {
        const std::int32_t id = v.redraw_objects[k];
        const std::uint32_t attempt = v.redraw_attempts[k];
        throwInputErrorUnless(sortedContains(g->objects, id) && (k == from || id > v.redraw_objects[k - 1]), [&] {
          return field("sample_redraw_objects") + "sample " + std::to_string(i) + ": object " +
                 std::to_string(id) + " is not a fitted object in ascending order";
        });
        throwInputErrorUnless(attempt >= 1 && attempt <= 2147483647u, [&] {
          return field("sample_redraw_attempts") + "sample " + std::to_string(i) +
                 ", object " + std::to_string(id) + ": attempt " + std::to_string(attempt) +
                 " (must be >= 1)";
        });
        one[k - from] = reasoning::ObjectRedraw{id, static_cast<int>(attempt)};
      }
    }
  }
  g->standing = v.standing;
  g->conditioned = v.conditioned;
  g->drawn = static_cast<int>(std::min<std::uint32_t>(v.drawn, 2147483647u));
  g->stood = static_cast<int>(std::min<std::uint32_t>(v.stood, 2147483647u));
  g->stood_as_drawn = static_cast<int>(std::min<std::uint32_t>(v.stood_as_drawn, 2147483647u));
  g->redraws = static_cast<int>(std::min<std::uint32_t>(v.redraws, 2147483647u));
  g->repair_analyses = static_cast<int>(std::min<std::uint32_t>(v.repair_analyses, 2147483647u));
}

void flattenRedraws(const reasoning::SupportGraph& graph, std::vector<std::uint32_t>* offsets,
                    std::vector<std::int32_t>* objects, std::vector<std::uint32_t>* attempts) {
  offsets->clear();
  objects->clear();
  attempts->clear();
  if (graph.sample_redraws.empty()) return;
  offsets->reserve(graph.sample_redraws.size() + 1);
  offsets->push_back(0);
  for (const std::vector<reasoning::ObjectRedraw>& one : graph.sample_redraws) {
    for (const reasoning::ObjectRedraw& r : one) {
      objects->push_back(r.object);
      attempts->push_back(nonNegative(r.attempt));
    }
    offsets->push_back(static_cast<std::uint32_t>(objects->size()));
  }
}

void checkGraphToWrite(const reasoning::SupportGraph& graph) {
  const std::size_t samples = static_cast<std::size_t>(std::max(graph.samples, 0));
  throwInputErrorUnless(
      (graph.sample_draws.empty() || graph.sample_draws.size() == samples) &&
          (graph.sample_redraws.empty() || graph.sample_redraws.size() == samples),
      [&] {
        return "support graph: sample draws / redraws for " +
               std::to_string(graph.sample_draws.size()) + " / " +
               std::to_string(graph.sample_redraws.size()) + " samples, but " +
               std::to_string(graph.samples) + " samples";
      });
  throwInputErrorUnless(
      graph.sample_edges.empty() ||
          graph.sample_edges.size() == static_cast<std::size_t>(std::max(graph.samples, 0)),
      [&] {
        return "support graph: per-sample edges for " + std::to_string(graph.sample_edges.size()) +
               " samples, but " + std::to_string(graph.samples) + " samples";
      });
  throwInputErrorUnless(graph.sample_edges.edgeBound() <= graph.edges.size(), [&] {
    return "support graph: a sample has the edge index " +
           std::to_string(graph.sample_edges.edgeBound() - 1) + ", which is not among the " +
           std::to_string(graph.edges.size()) + " edges of the graph";
  });
}

const char* objectLabel(const perception::ObjectDistribution& o) {
  return o.fit && !o.distribution.empty() ? toString(o.distribution.mostLikelyType()) : "unfit";
}

}  // namespace cairn::dds::detail
