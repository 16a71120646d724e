#include "cairn/dds/scene_conversion.h"

#include <algorithm>
#include <cmath>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"

namespace cairn::dds {
namespace {

geometry_msgs::msg::Vector3 toVector3(const Eigen::Vector3d& v) {
  geometry_msgs::msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

geometry_msgs::msg::Point toPoint(const Eigen::Vector3d& v) {
  geometry_msgs::msg::Point m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

Eigen::Vector3d fromVector3(const geometry_msgs::msg::Vector3& m) { return {m.x(), m.y(), m.z()}; }
Eigen::Vector3d fromPoint(const geometry_msgs::msg::Point& m) { return {m.x(), m.y(), m.z()}; }

bool allFinite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

template <class FieldFn>
Primitive primitiveFromMsg(const cairn_msgs::msg::Primitive& m, FieldFn&& field) {
  throwInputErrorUnless(m.type() < kPrimitiveTypeCount, [&] {
    return field() + ".type: unknown primitive type " + std::to_string(m.type()) +
           " (0 box, 1 cylinder, 2 sphere)";
  });
  const PrimitiveType type = static_cast<PrimitiveType>(m.type());
  const std::size_t dim = static_cast<std::size_t>(stateDimension(type));
  throwInputErrorUnless(m.state().size() == dim, [&] {
    return field() + ".state: " + std::to_string(m.state().size()) + " values, a " +
           toString(type) + " has " + std::to_string(dim);
  });
  throwInputErrorUnless(allFinite(m.state()),
                        [&] { return field() + ".state: a value is not finite"; });
  const Eigen::VectorXd state =
      Eigen::Map<const Eigen::VectorXd>(m.state().data(), static_cast<Eigen::Index>(dim));
  try {
    return Primitive::fromState(type, state);
  } catch (const InputError& e) {
    throw InputError(field() + ": " + e.what());
  }
}

// The number of values of a packed symmetric n x n matrix (its upper triangle).
constexpr std::size_t packedSize(std::size_t n) { return n * (n + 1) / 2; }

// Cheap necessary conditions for positive semi-definiteness of a symmetric matrix (see
// sceneFromMsg), relative to the largest magnitude like PrimitiveDistribution's own tolerance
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

// Reads the Gaussians of message object `m` into *gaussians (scratch; a type absent from the
// message is reset), checking each in the message's order. `full_checks` adds the checks that
// PrimitiveDistribution repeats (finite mean and covariance) and the O(n^2) necessary
// conditions for positive semi-definiteness (see covariancePassesQuickChecks): only for the
// error message, after PrimitiveDistribution (the full test) has rejected the object.
template <class FieldFn>
void readGaussians(const cairn_msgs::msg::ObjectDistribution& m, const FieldFn& field,
                   bool full_checks,
                   std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount>* gaussians) {
  std::array<bool, kPrimitiveTypeCount> present{};
  for (const cairn_msgs::msg::TypeGaussian& gm : m.gaussians()) {
    throwInputErrorUnless(gm.type() < kPrimitiveTypeCount, [&] {
      return field() + ".gaussians.type: unknown primitive type " + std::to_string(gm.type()) +
             " (0 box, 1 cylinder, 2 sphere)";
    });
    const PrimitiveType type = static_cast<PrimitiveType>(gm.type());
    const auto gfield = [&] { return field() + "." + toString(type); };
    throwInputErrorUnless(!present[gm.type()],
                          [&] { return gfield() + ": the type appears twice"; });
    const std::uint32_t dim = static_cast<std::uint32_t>(stateDimension(type));
    throwInputErrorUnless(gm.dimension() == dim, [&] {
      return gfield() + ".dimension: " + std::to_string(gm.dimension()) + ", a " + toString(type) +
             " state has " + std::to_string(dim);
    });
    throwInputErrorUnless(gm.mean().size() == dim, [&] {
      return gfield() + ".mean: " + std::to_string(gm.mean().size()) + " values for dimension " +
             std::to_string(dim);
    });
    throwInputErrorUnless(gm.covariance().size() == packedSize(dim), [&] {
      return gfield() + ".covariance: " + std::to_string(gm.covariance().size()) +
             " values for dimension " + std::to_string(dim) + " (need the upper triangle, " +
             std::to_string(packedSize(dim)) + ")";
    });
    throwInputErrorUnless(!full_checks || allFinite(gm.mean()),
                          [&] { return gfield() + ".mean: a value is not finite"; });
    throwInputErrorUnless(!full_checks || allFinite(gm.covariance()),
                          [&] { return gfield() + ".covariance: a value is not finite"; });
    throwInputErrorUnless(
        std::isfinite(gm.effective_samples()) && gm.effective_samples() >= 0,
        [&] { return gfield() + ".effective_samples: not a finite non-negative number"; });
    throwInputErrorUnless(gm.hypotheses() >= 0, [&] { return gfield() + ".hypotheses: negative"; });
    present[gm.type()] = true;
    if (!(*gaussians)[gm.type()]) (*gaussians)[gm.type()].emplace();
    TypeGaussian& g = *(*gaussians)[gm.type()];
    g.type = type;
    g.mean = Eigen::Map<const Eigen::VectorXd>(gm.mean().data(), dim);
    // The packed upper triangle, row by row, is the lower triangle column by column (the
    // column-major storage's order from each diagonal entry down); each value also goes to its
    // mirror. Symmetric by construction.
    const Eigen::Index n = dim;
    g.covariance.resize(n, n);
    double* c = g.covariance.data();
    const double* packed = gm.covariance().data();
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = j; i < n; ++i) {
        const double v = *packed++;
        c[j * n + i] = v;  // (i, j)
        c[i * n + j] = v;  // (j, i)
      }
    }
    // O(n^2) necessary conditions for a positive semi-definite matrix: a non-negative
    // diagonal and |c_ij| <= sqrt(c_ii c_jj) (every 2x2 principal minor >= 0), within the same
    // relative tolerance as the full test (PrimitiveDistribution's), which rejects whatever
    // fails them; they give the more specific message.
    throwInputErrorUnless(!full_checks || covariancePassesQuickChecks(g.covariance), [&] {
      return gfield() +
             ": the covariance is not positive semi-definite (a negative diagonal "
             "entry or an off-diagonal entry beyond its 2x2 minor)";
    });
    g.hypotheses = gm.hypotheses();
    g.effective_samples = gm.effective_samples();
  }
  for (int k = 0; k < kPrimitiveTypeCount; ++k) {
    if (!present[k]) (*gaussians)[k].reset();
  }
}

}  // namespace

void setSceneFields(const ProbabilisticScene& scene, cairn_msgs::msg::SupportGraph* msg) {
  // Written in place: every sequence is resized and its elements overwritten, so a message kept
  // between writes keeps its storage.
  cairn_msgs::msg::Table& table = msg->table();
  table.normal(toVector3(scene.table.normal));
  table.offset(scene.table.offset);
  table.hull().resize(scene.table.hull.size());
  for (std::size_t k = 0; k < scene.table.hull.size(); ++k) {
    table.hull()[k] = toPoint(scene.table.hull[k]);
  }
  msg->gravity(toVector3(scene.gravity));
  auto& objects = msg->objects();
  objects.resize(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectDistribution& o = scene.objects[i];
    cairn_msgs::msg::ObjectDistribution& m = objects[i];
    m.id(o.id);
    m.point_count(static_cast<std::uint32_t>(std::max(o.point_count, 0)));
    m.fit(o.fit);
    m.problem() = o.problem;
    const bool has_distribution = o.fit && !o.distribution.empty();
    m.label() = has_distribution ? toString(o.distribution.mostLikelyType()) : "unfit";
    std::size_t count = 0;
    if (has_distribution) {
      m.type_probability(o.distribution.probabilities());
      for (int t = 0; t < kPrimitiveTypeCount; ++t) {
        if (o.distribution.gaussian(static_cast<PrimitiveType>(t))) ++count;
      }
    } else {
      m.type_probability({0.0, 0.0, 0.0});
    }
    m.gaussians().resize(count);
    std::size_t slot = 0;
    for (int t = 0; has_distribution && t < kPrimitiveTypeCount; ++t) {
      const auto& g = o.distribution.gaussian(static_cast<PrimitiveType>(t));
      if (!g) continue;
      cairn_msgs::msg::TypeGaussian& gm = m.gaussians()[slot++];
      gm.type(static_cast<std::uint8_t>(t));
      gm.dimension(static_cast<std::uint32_t>(g->mean.size()));
      gm.mean().assign(g->mean.data(), g->mean.data() + g->mean.size());
      // The upper triangle, row by row (see TypeGaussian.idl).
      const Eigen::Index n = g->covariance.rows();
      std::vector<double>& cov = gm.covariance();
      cov.resize(packedSize(static_cast<std::size_t>(n)));
      double* packed = cov.data();
      for (Eigen::Index i = 0; i < n; ++i) {
        for (Eigen::Index j = i; j < n; ++j) *packed++ = g->covariance(i, j);
      }
      gm.hypotheses(g->hypotheses);
      gm.effective_samples(g->effective_samples);
    }
    if (o.best) {
      m.best().resize(1);
      m.best()[0].type(static_cast<std::uint8_t>(o.best->type()));
      const Eigen::VectorXd state = o.best->state();
      m.best()[0].state().assign(state.data(), state.data() + state.size());
    } else {
      m.best().clear();
    }
  }
}

ProbabilisticScene sceneFromMsg(const cairn_msgs::msg::SupportGraph& msg,
                                const MessageLimits& limits) {
  ProbabilisticScene scene;
  sceneFromMsg(msg, limits, &scene);
  return scene;
}

void sceneFromMsg(const cairn_msgs::msg::SupportGraph& msg, const MessageLimits& limits,
                  ProbabilisticScene* out) {
  const std::string what = "SupportGraph: ";
  ProbabilisticScene& scene = *out;
  scene.source.clear();

  const auto& t = msg.table();
  throwInputErrorUnless(t.hull().size() <= limits.max_hull_points, [&] {
    return what + "table.hull: " + std::to_string(t.hull().size()) +
           " points, more than the limit " + std::to_string(limits.max_hull_points);
  });
  scene.table.normal = fromVector3(t.normal());
  scene.table.offset = t.offset();
  scene.table.hull.resize(t.hull().size());
  for (std::size_t k = 0; k < t.hull().size(); ++k) scene.table.hull[k] = fromPoint(t.hull()[k]);
  const std::string table_problem = scene.table.problem();
  throwInputErrorUnless(table_problem.empty(), what + "table: " + table_problem);

  scene.gravity = fromVector3(msg.gravity());
  throwInputErrorUnless(scene.gravity.allFinite() && scene.gravity.norm() > 0.0,
                        [&] { return what + "gravity: not a finite non-zero vector"; });

  throwInputErrorUnless(msg.objects().size() <= limits.max_objects, [&] {
    return what + std::to_string(msg.objects().size()) + " objects, more than the limit " +
           std::to_string(limits.max_objects);
  });
  // The objects are overwritten in place; each object's Gaussians are read into scratch ones
  // that are then moved into its PrimitiveDistribution (no copy).
  scene.objects.resize(msg.objects().size());
  std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> gaussians;
  int previous_id = kTableId;
  for (std::size_t index = 0; index < msg.objects().size(); ++index) {
    const cairn_msgs::msg::ObjectDistribution& m = msg.objects()[index];
    // Error messages are built only on failure (throwInputErrorUnless with a message function):
    // this loop runs per object and per Gaussian on every received graph.
    const auto field = [&] { return what + "object " + std::to_string(m.id()); };
    throwInputErrorUnless(m.id() > kTableId, [&] { return field() + ": id must be >= 2"; });
    throwInputErrorUnless(m.id() > previous_id, [&] {
      return field() + ": ids repeat or are not sorted (after " + std::to_string(previous_id) + ")";
    });
    previous_id = m.id();
    throwInputErrorUnless(
        m.label().size() <= limits.max_string && m.problem().size() <= limits.max_string,
        [&] { return field() + ": label or problem longer than the limit"; });
    throwInputErrorUnless(m.point_count() <= limits.max_points,
                          [&] { return field() + ": point_count beyond the cloud limit"; });
    ObjectDistribution& o = scene.objects[index];
    o.id = m.id();
    o.point_count = static_cast<int>(m.point_count());
    o.fit = m.fit();
    o.problem = m.problem();
    std::array<double, kPrimitiveTypeCount> p{};
    for (int k = 0; k < kPrimitiveTypeCount; ++k) {
      p[k] = m.type_probability()[k];
      throwInputErrorUnless(std::isfinite(p[k]),
                            [&] { return field() + ".type_probability: not finite"; });
    }
    const bool any_probability = p[0] != 0.0 || p[1] != 0.0 || p[2] != 0.0;
    try {
      readGaussians(m, field, false, &gaussians);
      if (o.fit) {
        try {
          o.distribution = PrimitiveDistribution(p, std::move(gaussians));
        } catch (const InputError& e) {
          throw InputError(field() + ": " + e.what());
        }
      } else {
        throwInputErrorUnless(!any_probability && m.gaussians().empty(),
                              [&] { return field() + ": unfit but has a type distribution"; });
        o.distribution = PrimitiveDistribution();
      }
    } catch (const InputError&) {
      // Rejected: the Gaussians' checks again, now all of them, in the message's order, so
      // that the first failing check names the problem (as when each Gaussian was checked in
      // full before the next one); else the first error stands.
      readGaussians(m, field, true, &gaussians);
      throw;
    }
    throwInputErrorUnless(m.best().size() <= 1,
                          [&] { return field() + ".best: more than one primitive"; });
    if (m.best().empty()) {
      o.best.reset();
    } else {
      o.best = primitiveFromMsg(m.best()[0], [&] { return field() + ".best"; });
    }
  }
}

}  // namespace cairn::dds
