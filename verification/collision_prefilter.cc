// Bounding spheres and boxes for CollisionWorld::Check's prefilter, and the link frames that place
// them.
#include "verification/internal/collision_prefilter.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lr::verification {
namespace {

// Distance from `p_W` to the box of `bound` (0 inside it).
double BoxDistance(const BodyBound& bound, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_B = bound.R_WB.transpose() * (p_W - bound.p_WB);
  return (p_B.cwiseAbs() - bound.half).cwiseMax(0.0).norm();
}

// Distance from `p` to the segment a–b.
double PointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Distance between the segments p1–q1 and p2–q2 (closest points by clamped parameters, as in
// Ericson, Real-Time Collision Detection, 5.1.9).
double SegmentDistance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                       const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-18;
  double s = 0, t = 0;
  if (a <= kTiny && e <= kTiny) return r.norm();
  if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kTiny ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

// The capsule's lower bound on the distance to the other body (its capsule, else its sphere).
double CapsuleBound(const BodyBound& a, const BodyBound& b) {
  if (b.capsule) {
    return SegmentDistance(a.segment_a, a.segment_b, b.segment_a, b.segment_b) -
           a.capsule_radius - b.capsule_radius;
  }
  return PointSegmentDistance(b.center, a.segment_a, a.segment_b) - a.capsule_radius - b.radius;
}

}  // namespace

BodyBound PlaceBound(const LocalBound& local, const Eigen::Matrix3d& R_WG,
                     const Eigen::Vector3d& p_WG) {
  BodyBound bound;
  bound.center = R_WG * local.center + p_WG;
  bound.radius = local.radius;
  bound.box = local.box;
  if (local.box) {
    bound.R_WB = R_WG;
    bound.p_WB = R_WG * local.box_center + p_WG;
    bound.half = local.half;
  }
  if (local.capsule) {
    const Eigen::Vector3d axis = local.half_length * R_WG.col(2);
    bound.capsule = true;
    bound.segment_a = p_WG - axis;
    bound.segment_b = p_WG + axis;
    bound.capsule_radius = local.capsule_radius;
  }
  return bound;
}

double LowerBound(const BodyBound& a, const BodyBound& b) {
  double bound = (a.center - b.center).norm() - a.radius - b.radius;
  // A box is much tighter than its sphere (a table's sphere is as wide as the table), and a
  // capsule than a long cylinder's sphere.
  if (a.capsule) {
    bound = std::max(bound, CapsuleBound(a, b));
  } else if (b.capsule) {
    bound = std::max(bound, CapsuleBound(b, a));
  }
  if (b.box) bound = std::max(bound, BoxDistance(b, a.center) - a.radius);
  if (a.box) bound = std::max(bound, BoxDistance(a, b.center) - b.radius);
  return bound;
}

bool ProvablyApart(const BodyBound& a, const BodyBound& b) {
  const double reach = a.radius + b.radius + kPrefilterMargin;
  if ((a.center - b.center).squaredNorm() > reach * reach) return true;
  if (a.capsule && CapsuleBound(a, b) > kPrefilterMargin) return true;
  if (!a.capsule && b.capsule && CapsuleBound(b, a) > kPrefilterMargin) return true;
  if (b.box && BoxDistance(b, a.center) > a.radius + kPrefilterMargin) return true;
  if (a.box && BoxDistance(a, b.center) > b.radius + kPrefilterMargin) return true;
  return false;
}

BodyBound ReachOf(const RobotModel& robot, const Eigen::Isometry3d& X_WB, int link,
                  const Eigen::Vector3d& p_L, double radius) {
  // Joints from the link up to the root; the topmost that follows the configuration (a degree
  // of freedom or a mimic joint) is where the reach is centred.
  std::vector<int> path;
  for (int j = robot.links[static_cast<std::size_t>(link)].parent_joint; j >= 0;
       j = robot.links[static_cast<std::size_t>(robot.joints[j].parent_link)].parent_joint) {
    path.push_back(j);
  }
  int top = -1;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const Joint& joint = robot.joints[path[k]];
    if (joint.moving() && (joint.dof >= 0 || joint.mimic >= 0)) top = static_cast<int>(k);
  }
  const std::vector<Eigen::Isometry3d> X_BL =
      robot.LinkPoses(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot.dof())));
  BodyBound reach;
  if (top < 0) {  // nothing moves the link: the sphere itself
    reach.center = X_WB * X_BL[static_cast<std::size_t>(link)] * p_L;
    reach.radius = radius;
    return reach;
  }
  auto travel = [](const Joint& joint) {
    if (joint.type != Joint::Type::kPrismatic) return 0.0;
    return std::max({std::abs(joint.lower), std::abs(joint.upper), std::abs(joint.fixed_value)});
  };
  // Rotations keep lengths: each joint offset below the top, and each prismatic travel, bound
  // how far the link's origin can be from the top joint's origin.
  double length = p_L.norm() + radius + travel(robot.joints[path[static_cast<std::size_t>(top)]]);
  for (int k = 0; k < top; ++k) {
    const Joint& joint = robot.joints[path[static_cast<std::size_t>(k)]];
    length += joint.X_PJ.translation().norm() + travel(joint);
  }
  const Joint& top_joint = robot.joints[path[static_cast<std::size_t>(top)]];
  reach.center =
      X_WB * X_BL[static_cast<std::size_t>(top_joint.parent_link)] * top_joint.X_PJ.translation();
  reach.radius = std::isfinite(length) ? length : std::numeric_limits<double>::infinity();
  return reach;
}

bool LinkMoves(const RobotModel& robot, int link) {
  for (int j = robot.links[static_cast<std::size_t>(link)].parent_joint; j >= 0;
       j = robot.links[static_cast<std::size_t>(robot.joints[j].parent_link)].parent_joint) {
    const Joint& joint = robot.joints[j];
    if (joint.moving() && (joint.dof >= 0 || joint.mimic >= 0)) return true;
  }
  return false;
}

LinkFrames::LinkFrames(const RobotModel& robot, const Eigen::Isometry3d& X_WB)
    : robot_(robot), R_WB_(X_WB.linear()), p_WB_(X_WB.translation()) {
  for (const Joint& joint : robot.joints) {
    R_PJ_.push_back(joint.X_PJ.linear());
    p_PJ_.push_back(joint.X_PJ.translation());
    int unit = -1;
    for (int k = 0; k < 3; ++k) {
      if (joint.axis == Eigen::Vector3d::Unit(k)) unit = k;
      if (joint.axis == -Eigen::Vector3d::Unit(k)) unit = k + 3;
    }
    unit_axis_.push_back(unit);
  }
  R_WL_.assign(robot.links.size(), R_WB_);
  p_WL_.assign(robot.links.size(), p_WB_);
}

void LinkFrames::Update(const Eigen::VectorXd& q) {
  // The same walk as RobotModel::LinkPoses (parents before children), in rotation and
  // translation parts with the base folded in.
  for (std::size_t j = 0; j < robot_.joints.size(); ++j) {
    const Joint& joint = robot_.joints[j];
    const auto parent = static_cast<std::size_t>(joint.parent_link);
    const auto child = static_cast<std::size_t>(joint.child_link);
    Eigen::Matrix3d R = R_WL_[parent] * R_PJ_[j];
    Eigen::Vector3d p = p_WL_[parent] + R_WL_[parent] * p_PJ_[j];
    switch (joint.type) {
      case Joint::Type::kRevolute:
      case Joint::Type::kContinuous: {
        const double angle = robot_.JointValue(static_cast<int>(j), q);
        const int unit = unit_axis_[j];
        if (unit < 0) {
          R = R * Eigen::AngleAxisd(angle, joint.axis).toRotationMatrix();
          break;
        }
        // About a frame axis: two columns turn, the third stays (most URDF joints).
        const double c = std::cos(angle), s = unit < 3 ? std::sin(angle) : -std::sin(angle);
        const int k = unit % 3, u = (k + 1) % 3, v = (k + 2) % 3;
        const Eigen::Vector3d cu = R.col(u), cv = R.col(v);
        R.col(u) = c * cu + s * cv;
        R.col(v) = c * cv - s * cu;
        break;
      }
      case Joint::Type::kPrismatic:
        p += R * (robot_.JointValue(static_cast<int>(j), q) * joint.axis);
        break;
      case Joint::Type::kFixed: break;
    }
    R_WL_[child] = R;
    p_WL_[child] = p;
  }
}

}  // namespace lr::verification
