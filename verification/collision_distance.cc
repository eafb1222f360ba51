#include "verification/internal/collision_distance.h"

#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace lr::verification {
namespace {

// The radius of a sphere about the geometry's own origin that holds all of it.
double GeometryRadius(const fcl::CollisionGeometryd& geometry) {
  switch (geometry.getNodeType()) {
    case fcl::GEOM_BOX:
      return 0.5 * static_cast<const fcl::Boxd&>(geometry).side.norm();
    case fcl::GEOM_SPHERE:
      return static_cast<const fcl::Sphered&>(geometry).radius;
    case fcl::GEOM_CYLINDER: {
      const auto& cylinder = static_cast<const fcl::Cylinderd&>(geometry);
      return std::hypot(cylinder.radius, 0.5 * cylinder.lz);
    }
    default:
      break;
  }
  // A mesh: the farthest corner of its box, which need not be centred on its origin.
  const fcl::AABBd& box = geometry.aabb_local;
  const Eigen::Vector3d far = box.min_.cwiseAbs().cwiseMax(box.max_.cwiseAbs());
  return far.norm();
}

// For every moving joint above `link`: the dof it follows, how much it turns per unit of that
// dof (a mimic joint's multiplier), and how far a point within `reach` of the link's origin can
// lie from its axis. Chain lengths bound the distances whatever the configuration: each joint
// offset, and the full travel of a prismatic joint in between.
struct Lever {
  int joint = -1;
  int dof = -1;
  double value = 0;  // m per rad (or 1 per m for a prismatic joint), times the multiplier
};

std::vector<Lever> LeversAbove(const RobotModel& robot, int link, double reach) {
  std::vector<Lever> levers;
  double below = reach;  // from the current joint's origin to any point of the body
  for (int j = robot.links[link].parent_joint; j >= 0;
       j = robot.links[robot.joints[j].parent_link].parent_joint) {
    const Joint& joint = robot.joints[j];
    const bool prismatic = joint.type == Joint::Type::kPrismatic;
    if (prismatic) below += std::max(std::abs(joint.lower), std::abs(joint.upper));
    if (joint.moving()) {
      int dof = joint.dof;
      double factor = 1;
      if (dof < 0 && joint.mimic >= 0) {
        dof = robot.joints[joint.mimic].dof;
        factor = std::abs(joint.mimic_multiplier);
      }
      // A moving joint off the chain sits still during verification.
      if (dof >= 0) levers.push_back({j, dof, factor * (prismatic ? 1.0 : below)});
    }
    below += joint.X_PJ.translation().norm();
  }
  return levers;
}

bool Above(const std::vector<Lever>& levers, int joint) {
  return std::any_of(levers.begin(), levers.end(),
                     [&](const Lever& l) { return l.joint == joint; });
}

}  // namespace

PairDistances::PairDistances(const CollisionWorld& world, const RobotModel& robot,
                             bool allow_contacts)
    : world_(world) {
  CollisionWorld::CheckedPairs checked = world.PairsChecked(allow_contacts);
  parts_ = std::move(checked.parts);
  pairs_ = std::move(checked.pairs);
  std::vector<std::vector<Lever>> part_levers;
  for (const CollisionWorld::CheckedPart& part : parts_) {
    if (part.link < 0) {
      part_levers.emplace_back();  // fixed in the world
      continue;
    }
    const double reach =
        part.X_LG.translation().norm() + GeometryRadius(*part.object->collisionGeometry());
    part_levers.push_back(LeversAbove(robot, part.link, reach));
  }
  // The joints above both bodies move them as one: only the others change their distance.
  for (const CollisionWorld::CheckedPair& pair : pairs_) {
    Eigen::VectorXd lever = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot.dof()));
    const std::vector<Lever>& a = part_levers[pair.a];
    const std::vector<Lever>& b = part_levers[pair.b];
    for (const Lever& l : a) {
      if (!Above(b, l.joint)) lever[l.dof] += l.value;
    }
    for (const Lever& l : b) {
      if (!Above(a, l.joint)) lever[l.dof] += l.value;
    }
    levers_.push_back(std::move(lever));
  }
}

double PairDistances::Distance(std::size_t p) const {
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(parts_[pairs_[p].a].object, parts_[pairs_[p].b].object, request, result);
  return result.min_distance - kDistanceAccuracy;
}

double PairDistances::Margin(std::size_t p) const {
  const double distance = Distance(p);
  if (distance > 0) return distance + pairs_[p].tolerance;
  // Touching or overlapping: the deepest contact, as Check measures it.
  fcl::CollisionRequestd request(8, true);
  fcl::CollisionResultd result;
  fcl::collide(parts_[pairs_[p].a].object, parts_[pairs_[p].b].object, request, result);
  double depth = 0;
  for (std::size_t k = 0; k < result.numContacts(); ++k) {
    depth = std::max(depth, result.getContact(k).penetration_depth);
  }
  return pairs_[p].tolerance - depth;
}

double PairDistances::Bound(std::size_t p, const Eigen::VectorXd& delta) const {
  return delta.cwiseAbs().dot(levers_[p]);
}

}  // namespace lr::verification
