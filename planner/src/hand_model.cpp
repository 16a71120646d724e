#include "cairn/planner/hand_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/core/validation.h"

namespace cairn::planner {
namespace {

bool finitePositive(double v) { return std::isfinite(v) && v > 0.0; }

// Home orientation: z_H = x_R (pointing forward), y_H = y_R, x_H = -z_R.
Eigen::Isometry3d homeInR(const Eigen::Vector3d& p_R) {
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitZ();
  R.col(1) = Eigen::Vector3d::UnitY();
  R.col(2) = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p_R;
  return X;
}

std::string workspaceProblemR(const HandWorkspace& w, const Eigen::Isometry3d& X_RH) {
  const Eigen::Vector3d& p = X_RH.translation();
  static const char* axis[3] = {"x_R", "y_R", "z_R"};
  std::ostringstream out;
  out.precision(3);
  for (int i = 0; i < 3; ++i) {
    if (p[i] < w.region_R.min()[i]) {
      out << axis[i] << " " << p[i] << " m below the workspace's " << w.region_R.min()[i] << " m";
      return out.str();
    }
    if (p[i] > w.region_R.max()[i]) {
      out << axis[i] << " " << p[i] << " m beyond the workspace's " << w.region_R.max()[i] << " m";
      return out.str();
    }
  }
  const double forward = X_RH.linear().col(2).x();
  if (forward < w.min_forward) {
    out << "approach points back at the torso (z_H . x_R = " << forward << " < " << w.min_forward
        << ")";
    return out.str();
  }
  return {};
}

}  // namespace

const char* toString(Hand hand) { return hand == Hand::kLeft ? "left" : "right"; }

std::optional<Hand> handFromString(std::string_view name) {
  if (name == "left") return Hand::kLeft;
  if (name == "right") return Hand::kRight;
  return std::nullopt;
}

bool GripperGeometry::isValid(std::string* why) const {
  if (!finitePositive(palm_width) || !finitePositive(palm_depth) ||
      !finitePositive(finger_length) || !finitePositive(finger_width) ||
      !finitePositive(finger_thickness)) {
    return fail(why, "gripper: every palm and finger dimension must be finite and positive");
  }
  if (!std::isfinite(min_opening) || !std::isfinite(max_opening) || min_opening < 0.0 ||
      min_opening >= max_opening || max_opening > 0.5) {
    return fail(why, "gripper: need 0 <= min_opening < max_opening <= 0.5 m");
  }
  if (finger_width > palm_width) return fail(why, "gripper: finger_width exceeds palm_width");
  return true;
}

std::array<HandWorkspace, kHandCount> HandModelOptions::defaultWorkspaces() {
  std::array<HandWorkspace, kHandCount> w;
  w[0].region_R =
      Eigen::AlignedBox3d(Eigen::Vector3d(0.0, -0.2, -0.02), Eigen::Vector3d(0.85, 0.7, 0.7));
  w[0].X_RHome = homeInR(Eigen::Vector3d(0.15, 0.35, 0.3));
  w[1].region_R =
      Eigen::AlignedBox3d(Eigen::Vector3d(0.0, -0.7, -0.02), Eigen::Vector3d(0.85, 0.2, 0.7));
  w[1].X_RHome = homeInR(Eigen::Vector3d(0.15, -0.35, 0.3));
  return w;
}

bool HandModelOptions::isValid(std::string* why) const {
  if (!gripper.isValid(why)) return false;
  for (int h = 0; h < kHandCount; ++h) {
    const HandWorkspace& w = workspace[h];
    const std::string name = std::string("workspace[") + toString(static_cast<Hand>(h)) + "]";
    if (!w.region_R.min().allFinite() || !w.region_R.max().allFinite() || w.region_R.isEmpty() ||
        (w.region_R.sizes().array() <= 0.0).any()) {
      return fail(why, name + ": the region must be a finite box of positive size");
    }
    if (!std::isfinite(w.min_forward) || w.min_forward < -1.0 || w.min_forward >= 1.0) {
      return fail(why, name + ": min_forward must be in [-1, 1)");
    }
    const Eigen::Matrix3d R = w.X_RHome.linear();
    if (!w.X_RHome.matrix().allFinite() ||
        (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0.0) {
      return fail(why, name + ": the home pose must be a finite rigid transform");
    }
    const std::string problem = workspaceProblemR(w, w.X_RHome);
    if (!problem.empty()) return fail(why, name + ": the home pose is outside it: " + problem);
  }
  if (forward_C && (!forward_C->allFinite() || forward_C->norm() < 1e-9)) {
    return fail(why, "forward_C must be finite and non-zero");
  }
  if (torso_C && !torso_C->allFinite()) return fail(why, "torso_C must be finite");
  if (!std::isfinite(torso_setback) || torso_setback < 0.0) {
    return fail(why, "torso_setback must be finite and >= 0");
  }
  return true;
}

HandModel::HandModel(const Table& table_C, const Eigen::Vector3d& gravity_C,
                     const HandModelOptions& options)
    : options_(options), table_(table_C) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("hand model options: " + why);
  const std::string table_problem = table_C.problem();
  throwInputErrorUnless(table_problem.empty(), "hand model: " + table_problem);
  throwInputErrorUnless(gravity_C.allFinite() && gravity_C.norm() > 1e-9,
                        "hand model: gravity must be finite and non-zero");
  const Eigen::Vector3d up = -gravity_C.normalized();

  // Forward: the given direction, else the camera's optical axis, else C's x or y axis,
  // projected onto the horizontal plane.
  constexpr double kMinHorizontal = 0.2;  // sin(~11.5 deg)
  Eigen::Vector3d forward = Eigen::Vector3d::Zero();
  auto horizontal = [&](const Eigen::Vector3d& v) { return v - v.dot(up) * up; };
  if (options.forward_C) {
    const Eigen::Vector3d f = horizontal(options.forward_C->normalized());
    throwInputErrorUnless(f.norm() >= kMinHorizontal, "hand model: forward_C is (nearly) vertical");
    forward = f.normalized();
  } else {
    for (const Eigen::Vector3d& c :
         {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)}) {
      const Eigen::Vector3d f = horizontal(c);
      if (f.norm() >= kMinHorizontal) {
        forward = f.normalized();
        break;
      }
    }
  }
  const Eigen::Vector3d left = up.cross(forward).normalized();

  // Torso origin on the table plane.
  Eigen::Vector3d origin;
  if (options.torso_C) {
    origin = table_.project(*options.torso_C);
  } else {
    origin = table_.project(Eigen::Vector3d::Zero());
    if (table_.hull.size() >= 3) {
      double s_min = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& h : table_.hull) {
        s_min = std::min(s_min, forward.dot(table_.project(h) - origin));
      }
      origin += (s_min - options.torso_setback) * forward;
    }
  }
  X_CR_.linear().col(0) = forward;
  X_CR_.linear().col(1) = left;
  X_CR_.linear().col(2) = up;
  X_CR_.translation() = origin;

  // Radius: the farthest corner of the palm or a finger at the largest opening.
  const GripperGeometry& g = options_.gripper;
  radius_ = 0.0;
  for (const OrientedBox& b : collisionBoxes(Eigen::Isometry3d::Identity(), g.max_opening)) {
    for (int corner = 0; corner < 8; ++corner) {
      Eigen::Vector3d c;
      for (int i = 0; i < 3; ++i) c[i] = ((corner >> i) & 1) ? 0.5 * b.size[i] : -0.5 * b.size[i];
      radius_ = std::max(radius_, (b.X_CB * c).norm());
    }
  }
}

Eigen::Isometry3d HandModel::homePose(Hand hand) const {
  return X_CR_ * options_.workspace[static_cast<int>(hand)].X_RHome;
}

bool HandModel::inWorkspace(Hand hand, const Eigen::Isometry3d& X_CH) const {
  return workspaceProblem(hand, X_CH).empty();
}

std::string HandModel::workspaceProblem(Hand hand, const Eigen::Isometry3d& X_CH) const {
  return workspaceProblemR(options_.workspace[static_cast<int>(hand)], X_CR_.inverse() * X_CH);
}

std::array<OrientedBox, 3> HandModel::collisionBoxes(const Eigen::Isometry3d& X_CH, double opening,
                                                     double margin) const {
  const GripperGeometry& g = options_.gripper;
  opening = std::clamp(opening, g.min_opening, g.max_opening);
  margin = std::max(margin, 0.0);
  const Eigen::Vector3d grow = Eigen::Vector3d::Constant(2.0 * margin);
  std::array<OrientedBox, 3> boxes;
  Eigen::Isometry3d X_HB = Eigen::Isometry3d::Identity();
  X_HB.translation() = Eigen::Vector3d(0, 0, -0.5 * g.finger_length - 0.5 * g.palm_depth);
  boxes[0].X_CB = X_CH * X_HB;
  boxes[0].size = Eigen::Vector3d(g.palm_width, g.palmSpan(), g.palm_depth) + grow;
  const double y = 0.5 * opening + 0.5 * g.finger_thickness;
  for (int f = 0; f < 2; ++f) {
    X_HB.translation() = Eigen::Vector3d(0, f == 0 ? y : -y, 0);
    boxes[1 + f].X_CB = X_CH * X_HB;
    boxes[1 + f].size = Eigen::Vector3d(g.finger_width, g.finger_thickness, g.finger_length) + grow;
  }
  return boxes;
}

}  // namespace cairn::planner
