// The chain to verify: from the root to the flange named with `tip`, else to the mount link of
// the tool when a joint moves it, else to the one moving leaf of the tree.
#include <algorithm>

#include "verification/internal/urdf_loader.h"

namespace lr::verification::detail {
namespace {

// Joints from the root down to `link`.
std::vector<int> PathTo(const RobotModel& model, int link) {
  std::vector<int> path;
  for (int j = model.links[link].parent_joint; j >= 0;
       j = model.links[model.joints[j].parent_link].parent_joint) {
    path.push_back(j);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<std::string> LinkNames(const RobotModel& model) {
  std::vector<std::string> names;
  for (const Link& link : model.links) names.push_back(link.name);
  return names;
}

// An unknown link name: at the workcell's span when there is one, else at the URDF's `<robot>`.
void ReportUnknownLink(XmlFile& file, const pugi::xml_node& robot, Span at, const RobotModel& model,
                       const std::string& name, const std::string& purpose) {
  const Span robot_span = file.SpanOf(robot);
  Diagnostic& d =
      file.sink().Report(Code::LR610, at.valid() ? at : robot_span,
                         "robot `" + model.name + "` has no link `" + name + "` " + purpose);
  d.notes.push_back({"its links are " + ListNames(LinkNames(model)), robot_span});
  if (const std::string close = ClosestName(name, LinkNames(model)); !close.empty()) {
    d.help = "did you mean `" + close + "`?";
  }
}

// Several moving leaves: the finding lists them and suggests a flange, the first frame below
// the last joint the chains share (Franka's `panda_link8`) and the link where they part.
void ReportBranches(XmlFile& file, const pugi::xml_node& robot, const RobotModel& model,
                    const std::vector<int>& leaves) {
  std::vector<std::string> names;
  for (int leaf : leaves) names.push_back(model.links[leaf].name);
  // The links shared by all paths, root first.
  std::vector<int> shared{model.root_link};
  for (int j : PathTo(model, leaves[0])) {
    const int child = model.joints[j].child_link;
    bool everywhere = true;
    for (int leaf : leaves) {
      const std::vector<int> path = PathTo(model, leaf);
      everywhere = everywhere && std::find(path.begin(), path.end(), j) != path.end();
    }
    if (!everywhere) break;
    shared.push_back(child);
  }
  // After the last moving joint of the shared part: its child link, then fixed frames.
  std::size_t after = 0;
  for (std::size_t i = 1; i < shared.size(); ++i) {
    if (model.joints[model.links[shared[i]].parent_joint].moving()) after = i;
  }
  std::vector<std::string> suggestions;
  if (after + 1 < shared.size()) suggestions.push_back(model.links[shared[after + 1]].name);
  if (suggestions.empty() || shared.back() != shared[after + 1]) {
    suggestions.push_back(model.links[shared.back()].name);
  }
  const Span robot_span = file.SpanOf(robot);
  const Span at = file.named_at().valid() ? file.named_at() : robot_span;
  Diagnostic& d =
      file.sink().Report(Code::LR610, at,
                         "robot `" + model.name +
                             "` branches into several moving chains; which one to verify "
                             "depends on the flange, and the workcell names none");
  d.notes.push_back({"the moving chains end at " + ListNames(names), robot_span});
  std::string help =
      "name the flange with `tip LINK` on the robot line, e.g. `tip " + suggestions[0] + "`";
  if (suggestions.size() > 1) help += " or `tip " + suggestions[1] + "`";
  d.help = help;
}

}  // namespace

bool SelectChain(XmlFile& file, const pugi::xml_node& robot, const UrdfOptions& options,
                 RobotModel& model) {
  model.root_link = 0;
  model.tip_link = 0;
  model.dof_joints.clear();
  for (Joint& joint : model.joints) joint.dof = -1;
  if (!options.chain) return true;  // a tool: rigid, nothing moves during verification

  int tip = -1;
  if (!options.tip_link.empty()) {
    tip = model.FindLink(options.tip_link);
    if (tip < 0) {
      ReportUnknownLink(file, robot, options.tip_span.valid() ? options.tip_span : file.named_at(),
                        model, options.tip_link, "to end the chain at (`tip`)");
      return false;
    }
  }
  int mount = -1;
  if (!options.mount_link.empty()) {
    mount = model.FindLink(options.mount_link);
    if (mount < 0) {
      ReportUnknownLink(file, robot,
                        options.mount_span.valid() ? options.mount_span : file.named_at(), model,
                        options.mount_link, "to mount the tool on");
      return false;
    }
  }
  if (tip < 0 && mount >= 0) {
    for (int j : PathTo(model, mount)) {
      if (model.joints[j].moving()) tip = mount;
    }
  }
  if (tip < 0) {
    // Moving leaves, where a moving joint (a mimic one too: a finger that follows another is
    // still a branch) has no moving joint below it. Joints are parent-first, so one backward
    // pass marks every link with a moving joint below.
    std::vector<bool> moving_below(model.links.size(), false);
    for (auto j = model.joints.rbegin(); j != model.joints.rend(); ++j) {
      if (j->moving() || moving_below[j->child_link]) moving_below[j->parent_link] = true;
    }
    std::vector<int> leaves;
    for (const Joint& joint : model.joints) {
      if (joint.moving() && !moving_below[joint.child_link]) leaves.push_back(joint.child_link);
    }
    if (leaves.size() > 1) {
      ReportBranches(file, robot, model, leaves);
      return false;
    }
    tip = !leaves.empty() ? leaves[0] : (mount >= 0 ? mount : model.root_link);
  }
  model.tip_link = tip;
  for (int j : PathTo(model, tip)) {
    Joint& joint = model.joints[j];
    if (!joint.moving() || joint.mimic >= 0) continue;
    joint.dof = static_cast<int>(model.dof_joints.size());
    model.dof_joints.push_back(j);
  }
  return true;
}

}  // namespace lr::verification::detail
