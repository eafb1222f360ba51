#pragma once
// The links of a robot and its mounted tool as collision bodies: which links form one rigid body
// (joined by fixed joints), which bodies are adjacent (across one moving joint, also through
// bodies without geometry, as MoveIt's setup assistant has it), and which move relative to each
// other at all when only the robot's degrees of freedom move.

#include <string>
#include <vector>

#include "verification/internal/robot_model.h"

namespace lr::verification {

class LinkGraph {
 public:
  /// Links 0 … robot.links.size()-1 are the robot's; the tool's links follow, its root fixed to
  /// `mount_link` of the robot. `tool` may be null.
  LinkGraph(const RobotModel& robot, const RobotModel* tool, int mount_link);

  std::size_t link_count() const { return names_.size(); }
  const std::string& name(int link) const { return names_[link]; }
  bool is_tool(int link) const { return link >= robot_links_; }
  bool has_geometry(int link) const { return has_geometry_[link]; }
  /// The index of a link by name (robot links first), or -1.
  int Find(const std::string& name) const;

  /// Links joined by a chain of fixed joints share one rigid body.
  int rigid_body(int link) const { return rigid_[link]; }
  /// Two links on rigid bodies joined by one moving joint, where bodies without collision
  /// geometry are looked through (their neighbours are adjacent to each other).
  bool Adjacent(int a, int b) const;
  /// False when no degree of freedom of the robot lies between the two links: their relative
  /// pose never changes during verification (the tool's fingers are held where they are).
  bool MoveRelative(int a, int b) const { return moving_group_[a] != moving_group_[b]; }

 private:
  int robot_links_ = 0;
  std::vector<std::string> names_;
  std::vector<bool> has_geometry_;
  std::vector<int> rigid_;         // link -> rigid body
  std::vector<int> moving_group_;  // link -> bodies joined by joints that are not DOFs
  std::vector<std::vector<bool>> adjacent_;  // rigid body x rigid body
};

}  // namespace lr::verification
