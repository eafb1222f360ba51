#pragma once
// Bounding volumes that prove pairs of bodies clear before FCL is asked (CollisionWorld::Check):
// a sphere around every body, and the box itself for a box, placed by a forward kinematics of
// the link frames alone. They only ever prove "apart by more than kPrefilterMargin"; every pair
// they cannot prove apart goes to FCL with the exact poses, so verdicts stay FCL's.

#include <Eigen/Geometry>
#include <vector>

#include "verification/internal/robot_model.h"

namespace lr::verification {

/// Bounds closer than this (m) are handed to FCL: far more than the rounding of the bounds'
/// own arithmetic and FCL's GJK tolerance (about 1e-6 m).
inline constexpr double kPrefilterMargin = 1e-3;

/// A body's bounding volume in its geometry frame: a sphere that holds it; a box that holds it
/// (the box itself, a cylinder's box, a mesh's bounding box), axes along the frame's; and for a
/// cylinder the capsule around it (its axis is the frame's z).
struct LocalBound {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0;
  bool box = false;
  Eigen::Vector3d box_center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // half sizes of the box
  bool capsule = false;
  double half_length = 0;     // of the capsule's segment, centred on the frame's origin
  double capsule_radius = 0;
};

/// A body's bounding volume in the world.
struct BodyBound {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0;
  bool box = false;
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();  // the box's frame, when `box`
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  bool capsule = false;
  Eigen::Vector3d segment_a = Eigen::Vector3d::Zero();  // the capsule's segment, when `capsule`
  Eigen::Vector3d segment_b = Eigen::Vector3d::Zero();
  double capsule_radius = 0;
};

/// `local` with its geometry frame at (R_WG, p_WG) in the world.
BodyBound PlaceBound(const LocalBound& local, const Eigen::Matrix3d& R_WG,
                     const Eigen::Vector3d& p_WG);

/// A lower bound on the distance between the bodies the bounds hold (m); 0 or less when the
/// bounds overlap.
double LowerBound(const BodyBound& a, const BodyBound& b);

/// True when the bounds are more than kPrefilterMargin apart: the bodies cannot touch.
bool ProvablyApart(const BodyBound& a, const BodyBound& b);

/// The spheres alone more than kPrefilterMargin apart (ProvablyApart's first and cheapest test,
/// inline for the loops over every pair).
inline bool SpheresApart(const BodyBound& a, const BodyBound& b) {
  const double reach = a.radius + b.radius + kPrefilterMargin;
  return (a.center - b.center).squaredNorm() > reach * reach;
}

/// A sphere fixed in the world that holds the sphere (`p_L`, `radius`) of link `link` at every
/// configuration within the joint limits: centred on the origin of the first joint that moves
/// it, its radius the chain lengths from there (and the travel of prismatic joints) plus the
/// sphere's distance from its link's origin. Infinite radius when a prismatic joint has no
/// finite travel.
BodyBound ReachOf(const RobotModel& robot, const Eigen::Isometry3d& X_WB, int link,
                  const Eigen::Vector3d& p_L, double radius);

/// True when a joint that follows the configuration (a degree of freedom or a mimic joint) lies
/// between the root and `link`: otherwise the link stands still whatever the configuration.
bool LinkMoves(const RobotModel& robot, int link);

/// The frames of every link in the world at a configuration, for the bounds only: the poses
/// FCL gets come from RobotModel::LinkPoses, so that its verdicts do not change in the last bit.
class LinkFrames {
 public:
  LinkFrames(const RobotModel& robot, const Eigen::Isometry3d& X_WB);
  void Update(const Eigen::VectorXd& q);
  const Eigen::Matrix3d& R_WL(int link) const { return R_WL_[static_cast<std::size_t>(link)]; }
  const Eigen::Vector3d& p_WL(int link) const { return p_WL_[static_cast<std::size_t>(link)]; }

 private:
  const RobotModel& robot_;
  Eigen::Matrix3d R_WB_;
  Eigen::Vector3d p_WB_;
  std::vector<Eigen::Matrix3d> R_PJ_;  // per joint, X_PJ split
  std::vector<Eigen::Vector3d> p_PJ_;
  // Per joint: 0-2 when its axis is +x, +y or +z, 3-5 for -x, -y, -z, -1 for any other.
  std::vector<int> unit_axis_;
  std::vector<Eigen::Matrix3d> R_WL_;
  std::vector<Eigen::Vector3d> p_WL_;
};

}  // namespace lr::verification
