#include "cairn/dds/scene_conversion.h"

#include <algorithm>
#include <cmath>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"
#include "require.h"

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

cairn_msgs::msg::Primitive toMsg(const Primitive& p) {
  cairn_msgs::msg::Primitive m;
  m.type(static_cast<std::uint8_t>(p.type()));
  const Eigen::VectorXd s = p.state();
  m.state({s.data(), s.data() + s.size()});
  return m;
}

bool allFinite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

template <class FieldFn>
Primitive primitiveFromMsg(const cairn_msgs::msg::Primitive& m, FieldFn&& field) {
  using detail::require;
  require(m.type() < kPrimitiveTypeCount, [&] {
    return field() + ".type: unknown primitive type " + std::to_string(m.type()) +
           " (0 box, 1 cylinder, 2 sphere)";
  });
  const PrimitiveType type = static_cast<PrimitiveType>(m.type());
  const std::size_t dim = static_cast<std::size_t>(stateDimension(type));
  require(m.state().size() == dim, [&] {
    return field() + ".state: " + std::to_string(m.state().size()) + " values, a " +
           toString(type) + " has " + std::to_string(dim);
  });
  require(allFinite(m.state()), [&] { return field() + ".state: a value is not finite"; });
  const Eigen::VectorXd state =
      Eigen::Map<const Eigen::VectorXd>(m.state().data(), static_cast<Eigen::Index>(dim));
  try {
    return Primitive::fromState(type, state);
  } catch (const InputError& e) {
    throw InputError(field() + ": " + e.what());
  }
}

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Cheap necessary conditions for positive semi-definiteness (see sceneFromMsg), relative to the
// largest magnitude like PrimitiveDistribution's own tolerance (eigenvalues >= -1e-9 scale), and
// no stricter than it: what it accepts passes here.
bool covariancePassesQuickChecks(const Eigen::Map<const RowMajorMatrix>& c) {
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
      const double off = 0.5 * (c(i, j) + c(j, i));
      // Accepted by the full test => C + tol I is PSD => its 2x2 minors are >= 0.
      if (off * off > (di + tol) * (dj + tol)) return false;
    }
  }
  return true;
}

}  // namespace

void setSceneFields(const ProbabilisticScene& scene, cairn_msgs::msg::SupportGraph* msg) {
  cairn_msgs::msg::Table table;
  table.normal(toVector3(scene.table.normal));
  table.offset(scene.table.offset);
  for (const Eigen::Vector3d& p : scene.table.hull) table.hull().push_back(toPoint(p));
  msg->table(std::move(table));
  msg->gravity(toVector3(scene.gravity));
  msg->objects().clear();
  msg->objects().reserve(scene.objects.size());
  for (const ObjectDistribution& o : scene.objects) {
    cairn_msgs::msg::ObjectDistribution m;
    m.id(o.id);
    m.point_count(static_cast<std::uint32_t>(std::max(o.point_count, 0)));
    m.fit(o.fit);
    m.problem(o.problem);
    const bool has_distribution = o.fit && !o.distribution.empty();
    m.label(has_distribution ? toString(o.distribution.mostLikelyType()) : "unfit");
    if (has_distribution) {
      m.type_probability(o.distribution.probabilities());
      for (int t = 0; t < kPrimitiveTypeCount; ++t) {
        const auto& g = o.distribution.gaussian(static_cast<PrimitiveType>(t));
        if (!g) continue;
        cairn_msgs::msg::TypeGaussian gm;
        gm.type(static_cast<std::uint8_t>(t));
        gm.dimension(static_cast<std::uint32_t>(g->mean.size()));
        gm.mean({g->mean.data(), g->mean.data() + g->mean.size()});
        // Row-major: covariances are symmetric, but the layout is declared, so honour it.
        std::vector<double> cov;
        cov.reserve(static_cast<std::size_t>(g->covariance.size()));
        for (Eigen::Index r = 0; r < g->covariance.rows(); ++r) {
          for (Eigen::Index c = 0; c < g->covariance.cols(); ++c) cov.push_back(g->covariance(r, c));
        }
        gm.covariance(std::move(cov));
        gm.hypotheses(g->hypotheses);
        gm.effective_samples(g->effective_samples);
        m.gaussians().push_back(std::move(gm));
      }
    } else {
      m.type_probability({0.0, 0.0, 0.0});
    }
    if (o.best) m.best().push_back(toMsg(*o.best));
    msg->objects().push_back(std::move(m));
  }
}

ProbabilisticScene sceneFromMsg(const cairn_msgs::msg::SupportGraph& msg,
                                const MessageLimits& limits) {
  using detail::require;
  const std::string what = "SupportGraph: ";
  ProbabilisticScene scene;

  const auto& t = msg.table();
  throwInputErrorUnless(t.hull().size() <= limits.max_hull_points,
                        what + "table.hull: " + std::to_string(t.hull().size()) +
                            " points, more than the limit " +
                            std::to_string(limits.max_hull_points));
  scene.table.normal = fromVector3(t.normal());
  scene.table.offset = t.offset();
  scene.table.hull.reserve(t.hull().size());
  for (const auto& p : t.hull()) scene.table.hull.push_back(fromPoint(p));
  const std::string table_problem = scene.table.problem();
  throwInputErrorUnless(table_problem.empty(), what + "table: " + table_problem);

  scene.gravity = fromVector3(msg.gravity());
  throwInputErrorUnless(scene.gravity.allFinite() && scene.gravity.norm() > 0.0,
                        what + "gravity: not a finite non-zero vector");

  throwInputErrorUnless(msg.objects().size() <= limits.max_objects,
                        what + std::to_string(msg.objects().size()) +
                            " objects, more than the limit " + std::to_string(limits.max_objects));
  scene.objects.reserve(msg.objects().size());
  int previous_id = kTableId;
  for (const cairn_msgs::msg::ObjectDistribution& m : msg.objects()) {
    // Error messages are built only on failure (require): this loop runs per object and per
    // Gaussian on every received graph.
    const auto field = [&] { return what + "object " + std::to_string(m.id()); };
    require(m.id() > kTableId, [&] { return field() + ": id must be >= 2"; });
    require(m.id() > previous_id, [&] {
      return field() + ": ids repeat or are not sorted (after " + std::to_string(previous_id) + ")";
    });
    previous_id = m.id();
    require(m.label().size() <= limits.max_string && m.problem().size() <= limits.max_string,
            [&] { return field() + ": label or problem longer than the limit"; });
    require(m.point_count() <= limits.max_points,
            [&] { return field() + ": point_count beyond the cloud limit"; });
    ObjectDistribution o;
    o.id = m.id();
    o.point_count = static_cast<int>(m.point_count());
    o.fit = m.fit();
    o.problem = m.problem();
    std::array<double, kPrimitiveTypeCount> p{};
    for (int k = 0; k < kPrimitiveTypeCount; ++k) {
      p[k] = m.type_probability()[k];
      require(std::isfinite(p[k]), [&] { return field() + ".type_probability: not finite"; });
    }
    std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> gaussians;
    for (const cairn_msgs::msg::TypeGaussian& gm : m.gaussians()) {
      require(gm.type() < kPrimitiveTypeCount, [&] {
        return field() + ".gaussians.type: unknown primitive type " + std::to_string(gm.type()) +
               " (0 box, 1 cylinder, 2 sphere)";
      });
      const PrimitiveType type = static_cast<PrimitiveType>(gm.type());
      const auto gfield = [&] { return field() + "." + toString(type); };
      require(!gaussians[gm.type()], [&] { return gfield() + ": the type appears twice"; });
      const std::uint32_t dim = static_cast<std::uint32_t>(stateDimension(type));
      require(gm.dimension() == dim, [&] {
        return gfield() + ".dimension: " + std::to_string(gm.dimension()) + ", a " +
               toString(type) + " state has " + std::to_string(dim);
      });
      require(gm.mean().size() == dim, [&] {
        return gfield() + ".mean: " + std::to_string(gm.mean().size()) + " values for dimension " +
               std::to_string(dim);
      });
      require(gm.covariance().size() == static_cast<std::size_t>(dim) * dim, [&] {
        return gfield() + ".covariance: " + std::to_string(gm.covariance().size()) +
               " values for dimension " + std::to_string(dim) + " (need " +
               std::to_string(dim * dim) + ")";
      });
      require(allFinite(gm.mean()), [&] { return gfield() + ".mean: a value is not finite"; });
      require(allFinite(gm.covariance()),
              [&] { return gfield() + ".covariance: a value is not finite"; });
      require(std::isfinite(gm.effective_samples()) && gm.effective_samples() >= 0,
              [&] { return gfield() + ".effective_samples: not a finite non-negative number"; });
      require(gm.hypotheses() >= 0, [&] { return gfield() + ".hypotheses: negative"; });
      const Eigen::Map<const RowMajorMatrix> cov(gm.covariance().data(), dim, dim);
      // O(n^2) necessary conditions for a symmetric positive semi-definite matrix, checked here
      // before the full test (PrimitiveDistribution's): a non-negative diagonal and
      // |c_ij| <= sqrt(c_ii c_jj) (every 2x2 principal minor >= 0), within the same relative
      // tolerance. Symmetry itself is PrimitiveDistribution's check (same tolerance).
      require(covariancePassesQuickChecks(cov), [&] {
        return gfield() +
               ": the covariance is not positive semi-definite (a negative diagonal "
               "entry or an off-diagonal entry beyond its 2x2 minor)";
      });
      TypeGaussian g;
      g.type = type;
      g.mean = Eigen::Map<const Eigen::VectorXd>(gm.mean().data(), dim);
      g.covariance = cov;
      g.hypotheses = gm.hypotheses();
      g.effective_samples = gm.effective_samples();
      gaussians[gm.type()] = std::move(g);
    }
    const bool any_probability = p[0] != 0.0 || p[1] != 0.0 || p[2] != 0.0;
    if (o.fit) {
      try {
        o.distribution = PrimitiveDistribution(p, gaussians);
      } catch (const InputError& e) {
        throw InputError(field() + ": " + e.what());
      }
    } else {
      require(!any_probability && m.gaussians().empty(),
              [&] { return field() + ": unfit but has a type distribution"; });
    }
    require(m.best().size() <= 1, [&] { return field() + ".best: more than one primitive"; });
    if (!m.best().empty())
      o.best = primitiveFromMsg(m.best()[0], [&] { return field() + ".best"; });
    scene.objects.push_back(std::move(o));
  }
  return scene;
}

}  // namespace cairn::dds
