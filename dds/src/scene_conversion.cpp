#include "cairn/dds/scene_conversion.h"

#include <algorithm>
#include <cmath>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"
#include "graph_fields.h"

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

// The number of values of a packed symmetric n x n matrix (its upper triangle).
constexpr std::size_t packedSize(std::size_t n) { return n * (n + 1) / 2; }

// The views of one generated object for detail::ObjectReader (pointers into the message).
detail::ObjectView view(const cairn_msgs::msg::ObjectDistribution& m) {
  detail::ObjectView v;
  v.id = m.id();
  v.label = m.label();
  v.point_count = m.point_count();
  v.fit = m.fit();
  v.problem = m.problem();
  v.type_probability = m.type_probability();
  v.gaussian_count = m.gaussians().size();
  for (std::size_t k = 0; k < v.gaussian_count && k < v.gaussians.size(); ++k) {
    const cairn_msgs::msg::TypeGaussian& g = m.gaussians()[k];
    detail::GaussianView& gv = v.gaussians[k];
    gv.type = g.type();
    gv.dimension = g.dimension();
    gv.mean = detail::DoubleSpan(g.mean());
    gv.covariance = detail::DoubleSpan(g.covariance());
    gv.hypotheses = g.hypotheses();
    gv.effective_samples = g.effective_samples();
    gv.reach_mean = detail::DoubleSpan(g.reach_mean());
    gv.reach_covariance = detail::DoubleSpan(g.reach_covariance());
  }
  v.best_count = m.best().size();
  if (!m.best().empty()) {
    v.best.type = m.best()[0].type();
    v.best.state = detail::DoubleSpan(m.best()[0].state());
  }
  return v;
}

}  // namespace

void setSceneFields(const perception::ProbabilisticScene& scene,
                    cairn_msgs::msg::SupportGraph* msg) {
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
    const perception::ObjectDistribution& o = scene.objects[i];
    cairn_msgs::msg::ObjectDistribution& m = objects[i];
    m.id(o.id);
    m.point_count(static_cast<std::uint32_t>(std::max(o.point_count, 0)));
    m.fit(o.fit);
    m.problem() = o.problem;
    const bool has_distribution = o.fit && !o.distribution.empty();
    m.label() = detail::objectLabel(o);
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
      auto pack = [](const Eigen::MatrixXd& c, std::vector<double>* cov) {
        const Eigen::Index n = c.rows();
        cov->resize(packedSize(static_cast<std::size_t>(n)));
        double* packed = cov->data();
        for (Eigen::Index i = 0; i < n; ++i) {
          for (Eigen::Index j = i; j < n; ++j) *packed++ = c(i, j);
        }
      };
      pack(g->covariance, &gm.covariance());
      gm.hypotheses(g->hypotheses);
      gm.effective_samples(g->effective_samples);
      const auto& reach = o.distribution.reachGaussian(static_cast<PrimitiveType>(t));
      if (reach) {
        gm.reach_mean().assign(reach->mean.data(), reach->mean.data() + reach->mean.size());
        pack(reach->covariance, &gm.reach_covariance());
      } else {
        gm.reach_mean().clear();
        gm.reach_covariance().clear();
      }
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

perception::ProbabilisticScene sceneFromMsg(const cairn_msgs::msg::SupportGraph& msg,
                                            const MessageLimits& limits) {
  perception::ProbabilisticScene scene;
  sceneFromMsg(msg, limits, &scene);
  return scene;
}

void sceneFromMsg(const cairn_msgs::msg::SupportGraph& msg, const MessageLimits& limits,
                  perception::ProbabilisticScene* out) {
  // Every check is detail's (graph_fields.h), shared with the wire type (graph_wire.h).
  perception::ProbabilisticScene& scene = *out;
  scene.source.clear();

  const auto& t = msg.table();
  detail::checkHullSize(t.hull().size(), limits);
  scene.table.normal = fromVector3(t.normal());
  scene.table.offset = t.offset();
  scene.table.hull.resize(t.hull().size());
  for (std::size_t k = 0; k < t.hull().size(); ++k) scene.table.hull[k] = fromPoint(t.hull()[k]);
  detail::checkTable(scene);
  detail::readGravity(fromVector3(msg.gravity()), &scene);

  detail::checkObjectCount(msg.objects().size(), limits);
  // The objects are overwritten in place; each object's Gaussians are read into scratch ones
  // that are then moved into its PrimitiveDistribution (no copy).
  scene.objects.resize(msg.objects().size());
  detail::ObjectReader objects(limits);
  for (std::size_t index = 0; index < msg.objects().size(); ++index) {
    objects.read(view(msg.objects()[index]), &scene.objects[index]);
  }
}

}  // namespace cairn::dds
