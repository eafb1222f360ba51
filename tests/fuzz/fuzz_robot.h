#pragma once
// What the robot description fuzz targets (fuzz_urdf.cc, fuzz_srdf.cc) share: the test robots'
// folder, where an input stands in for a file as an overlay, and the checks of a loaded model.

#include <cstdlib>
#include <string>

#include "tests/fuzz/fuzz_invariants.h"
#include "verification/internal/robot_model.h"

namespace lr::fuzz {

/// The description package of the loader tests: `urdf/arm_hand.urdf`, `srdf/arm_hand.srdf` and
/// the meshes they use, `meshes/finger.obj` and `meshes/tetra.stl`. Meshes an input names are
/// read from here only (the loader refuses paths outside the description's folder), once per
/// process each: LoadMesh caches them.
inline const std::string kHandDescription =
    std::string(LR_SOURCE_DIR) + "/tests/verification/robots/hand_description";

/// Options that keep the loader off the rest of the disk: `package://hand_description/…` is the
/// folder above, and ROS_PACKAGE_PATH (which would send it searching folders) is unset.
inline verification::UrdfOptions FuzzOptions(const SourceOverlays& overlays) {
  ::unsetenv("ROS_PACKAGE_PATH");
  verification::UrdfOptions options;
  options.overlays = &overlays;
  options.packages = {{"hand_description", kHandDescription}};
  return options;
}

/// Indices of a loaded model point where they should.
inline void CheckModelIndices(const verification::RobotModel& model) {
  const int links = static_cast<int>(model.links.size());
  const int joints = static_cast<int>(model.joints.size());
  Require(model.root_link >= 0 && model.root_link < links, "the root link is a link");
  Require(model.tip_link >= 0 && model.tip_link < links, "the tip link is a link");
  for (const verification::Joint& joint : model.joints) {
    Require(joint.parent_link >= 0 && joint.parent_link < links, "a joint's parent is a link");
    Require(joint.child_link >= 0 && joint.child_link < links, "a joint's child is a link");
    Require(joint.mimic >= -1 && joint.mimic < joints, "a mimic joint follows a joint");
    Require(joint.dof >= -1 && joint.dof < static_cast<int>(model.dof()), "a dof is in range");
  }
  for (const int j : model.dof_joints) {
    Require(j >= 0 && j < joints && model.joints[j].moving(), "a degree of freedom moves");
  }
  for (const verification::FilteredPair& pair : model.filtered_pairs) {
    Require(model.FindLink(pair.link_a) >= 0 && model.FindLink(pair.link_b) >= 0,
            "a filtered pair names two links");
  }
}

}  // namespace lr::fuzz
