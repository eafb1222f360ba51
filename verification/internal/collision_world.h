#pragma once
// The collision world of a workcell: robot links, tool links, fixed obstacles, movable objects
// and an attached object, with FCL behind a pimpl (FCL headers stay in the .cc).

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "verification/internal/robot_model.h"

namespace fcl {
template <typename S>
class CollisionObject;
}

namespace lr::verification {

/// A primitive placed in the world (obstacle or object).
struct WorldBody {
  std::string name;
  CollisionShape shape;  // X_LG is the pose in the world
  bool movable = false;
};

struct StateCheck {
  bool in_collision = false;
  std::string body_a, body_b;     // the colliding pair, when in collision
  bool self_collision = false;    // both bodies are links of the robot or the tool
  double penetration = 0;         // m, how deep the colliding pair overlaps (with clearance)
  double clearance = 0;           // smallest distance between bodies that must stay apart (m)
  std::string closest_a, closest_b;
};

/// What never counts as colliding beyond the robot's own structure (rigid bodies, adjacent
/// links, the SRDF's and drake's filters), and the one contact tolerance.
struct CollisionFilters {
  /// `allow A with B;` pairs by body name: robot or tool links, obstacles, objects.
  std::set<std::pair<std::string, std::string>> allowed;
  /// Bodies that overlap by at most this much (m) touch; they do not collide. Objects set down
  /// on a support touch it within numerical noise; this keeps the verdict off that noise.
  double contact_tolerance = 1e-4;
  /// A vacuum gripper: its links may press into movable objects by up to `suction_tolerance`.
  bool suction = false;
  double suction_tolerance = 0.002;
};

class CollisionWorld {
 public:
  /// `robot`'s links are placed by configuration; `tool` (optional) is rigidly mounted on
  /// `mount_link` of the robot, its root at `X_MTool` in that link's frame. The static world is
  /// built once.
  CollisionWorld(const RobotModel& robot, const Eigen::Isometry3d& X_WB, const RobotModel* tool,
                 int mount_link, std::vector<WorldBody> bodies,
                 const Eigen::Isometry3d& X_MTool = Eigen::Isometry3d::Identity(),
                 CollisionFilters filters = {});
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// A world built from what this one was built from (the same robot and tool, which must
  /// outlive it, bodies and filters), with its allowed contacts and prefilter setting, in the
  /// state it was built in: every movable object where the workcell put it, nothing attached,
  /// no ignored contacts. Its own FCL objects and scratch state: one thread may query it while
  /// another queries this one (meshes' BVHs are shared, read only).
  std::unique_ptr<CollisionWorld> Clone() const;

  /// Pairs allowed to touch (during compliant motions): names of bodies or links.
  void SetAllowedContacts(std::set<std::pair<std::string, std::string>> allowed);
  /// Attaches the movable body `name` to the mount link, at pose `X_MO` in that link's frame (it
  /// then moves with the tool); a name that is no body detaches.
  void Attach(const std::string& name, const Eigen::Isometry3d& X_MO);
  /// Moves the movable body `name` to `X_WO` in the world (where a released object stays).
  void SetObjectPose(const std::string& name, const Eigen::Isometry3d& X_WO);
  /// The pose of world body `name` in the world (identity for an unknown name).
  Eigen::Isometry3d BodyPose(const std::string& name) const;
  /// The pose of the mount link in the world at configuration `q`.
  Eigen::Isometry3d MountPose(const Eigen::VectorXd& q) const;
  /// Pairs never counted as colliding until changed again, whatever the motion: the simulation
  /// uses it for an object lifted off the bodies it rested on when it was grasped.
  void SetIgnoredContacts(std::set<std::pair<std::string, std::string>> ignored);
  /// The world bodies within `tolerance` of body `name` (the attached object included).
  std::vector<std::string> BodiesNear(const std::string& name, double tolerance) const;
  /// Collision (and, when `with_clearance`, the smallest distance) at configuration `q`.
  StateCheck Check(const Eigen::VectorXd& q, bool with_clearance,
                   bool allow_contacts = false) const;
  /// True when `q` is collision-free (fast path for planners and samplers).
  bool Free(const Eigen::VectorXd& q) const;
  /// Bounding spheres and boxes prove pairs clear before FCL is asked, and clearance asks FCL
  /// for the distances that can still be the smallest (on by default); they change no verdict,
  /// pair or distance. Off: every pair goes to FCL (the reference the agreement tests and the
  /// benchmarks' baselines use).
  void set_prefilter(bool enabled);
  std::size_t obstacle_count() const;
  /// True when the tool has fingers (links on prismatic joints) and so a grasp zone: the box
  /// between the open fingers.
  bool has_grasp_zone() const;
  /// The movable objects that intersect the grasp zone at configuration `q`.
  std::vector<std::string> ObjectsInGraspZone(const Eigen::VectorXd& q) const;
  /// The movable objects whose surface lies within `tolerance` of the point `p_W` (a suction
  /// cup's TCP), nearest first.
  std::vector<std::string> ObjectsAtPoint(const Eigen::Vector3d& p_W, double tolerance) const;
  /// The point of world body `name`'s surface nearest to `p_W` (`p_W` itself when it lies
  /// inside), or nullopt for an unknown name.
  std::optional<Eigen::Vector3d> NearestPointOn(const std::string& name,
                                                const Eigen::Vector3d& p_W) const;
  /// The pairs of robot and tool links checked against each other (the others never collide).
  std::vector<std::pair<std::string, std::string>> SelfCollisionPairs() const;
  const CollisionFilters& filters() const;
  /// For each degree of freedom, a bound on how far any point of the robot, tool or attached
  /// object moves per radian (or metre) of that joint: the motion-checking resolution bound.
  std::vector<double> SweepRadii() const;

  /// A body `Check` tests, for the distance queries of certified motions
  /// (internal/collision_distance.h).
  struct CheckedPart {
    const fcl::CollisionObject<double>* object = nullptr;  // placed by the last Check or Place
    const std::string* body = nullptr;                      // its name in findings
    int link = -1;  // the robot link that carries it (the mount link for the tool and a held object); -1: fixed
    Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // in that link's frame
  };
  struct CheckedPair {
    std::size_t a = 0, b = 0;  // indices into `parts`
    double tolerance = 0;      // m they may overlap and only touch
  };
  struct CheckedPairs {
    std::vector<CheckedPart> parts;
    std::vector<CheckedPair> pairs;
  };
  /// Every pair `Check(q, false, allow_contacts)` tests, whatever `q`, in the state the world is
  /// in now (what it holds, the contacts it ignores or allows).
  CheckedPairs PairsChecked(bool allow_contacts) const;
  /// Places the robot, the tool and the held object at configuration `q`, as `Check` does first.
  void Place(const Eigen::VectorXd& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lr::verification
