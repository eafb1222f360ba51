// Joints before urdfdom sees them: type, origin, axis, limits and mimic, each finding at its
// element. urdfdom would accept a NaN origin, a zero axis or lower > upper without a word.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "verification/internal/urdf_loader.h"

namespace lr::verification::detail {
namespace {

const std::vector<std::string> kJointTypes = {"revolute", "continuous", "prismatic",
                                              "fixed",    "floating",   "planar"};

bool Moving(const std::string& type) {
  return type == "revolute" || type == "continuous" || type == "prismatic";
}

// "1.2 rad (68.8°)" for revolute limits, "0.055 m" for prismatic ones.
std::string WithUnit(double value, const std::string& type) {
  char text[64];
  if (type == "prismatic") {
    std::snprintf(text, sizeof text, "%g m", value);
  } else {
    std::snprintf(text, sizeof text, "%g rad (%.4g°)", value, value * 180 / M_PI);
  }
  return text;
}

void CheckOrigin(XmlFile& file, const pugi::xml_node& element, const std::string& owner) {
  const pugi::xml_node origin = element.child("origin");
  if (!origin) return;
  double xyz[3], rpy[3];
  ReadNumbers(file, origin, "xyz", 3, "the `<origin>` of " + owner, xyz);
  ReadNumbers(file, origin, "rpy", 3, "the `<origin>` of " + owner, rpy);
}

void CheckAxis(XmlFile& file, const pugi::xml_node& joint, const std::string& name) {
  const pugi::xml_node axis = joint.child("axis");
  if (!axis) return;  // URDF's default axis is x
  double xyz[3];
  if (ReadNumbers(file, axis, "xyz", 3, "the `<axis>` of joint `" + name + "`", xyz) == Read::kOk &&
      std::hypot(xyz[0], xyz[1], xyz[2]) == 0) {
    file.Report(axis, "the `<axis>` of joint `" + name +
                          "` is zero; a moving joint needs a "
                          "direction to move along");
  }
}

void CheckLimit(XmlFile& file, const pugi::xml_node& joint, const std::string& name,
                const std::string& type, bool mimic) {
  const pugi::xml_node limit = joint.child("limit");  // urdfdom reads the first one
  const bool needs_limit = type == "revolute" || type == "prismatic";
  if (!limit) {
    if (needs_limit) {
      Diagnostic& d =
          file.Report(joint, "moving joint `" + name + "` (" + type + ") has no `<limit>`");
      d.help =
          "add `<limit lower=\"…\" upper=\"…\" velocity=\"…\" effort=\"…\"/>`; "
          "verification needs position and velocity limits";
    }
    return;
  }
  const std::string owner = "the `<limit>` of joint `" + name + "`";
  double lower = 0, upper = 0, velocity = 0, effort = 0;
  const Read read_lower = ReadNumbers(file, limit, "lower", 1, owner, &lower);
  const Read read_upper = ReadNumbers(file, limit, "upper", 1, owner, &upper);
  const Read read_velocity = ReadNumbers(file, limit, "velocity", 1, owner, &velocity);
  ReadNumbers(file, limit, "effort", 1, owner, &effort);
  if (needs_limit && read_velocity == Read::kAbsent) {
    file.Report(limit, "joint `" + name + "` has no velocity limit; motion times need it");
  } else if (read_velocity == Read::kOk && velocity <= 0 && !mimic) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", velocity);
    file.Report(limit, "joint `" + name + "` has velocity limit " + text +
                           "; motion times need a positive one");
  }
  if (needs_limit && read_lower != Read::kBad && read_upper != Read::kBad && lower > upper) {
    file.Report(limit, "joint `" + name + "` has lower limit " + WithUnit(lower, type) +
                           " above its upper limit " + WithUnit(upper, type));
  }
}

struct MimicRef {
  pugi::xml_node element;
  std::string joint, leader;
};

// Unknown leaders, fixed leaders, and cycles of mimic joints (each reported once, at the
// `<mimic>` of its first joint in the file).
void CheckMimics(XmlFile& file, const std::vector<MimicRef>& mimics,
                 const std::map<std::string, std::string>& types,
                 const std::vector<std::string>& joint_names) {
  std::map<std::string, std::string> leader_of;
  for (const MimicRef& m : mimics) {
    if (m.leader.empty()) {
      file.Report(m.element, "the `<mimic>` of joint `" + m.joint + "` names no `joint`");
    } else if (!types.contains(m.leader)) {
      Diagnostic& d = file.Report(m.element, "joint `" + m.joint + "` mimics joint `" + m.leader +
                                                 "`, which the URDF does not have");
      if (const std::string close = ClosestName(m.leader, joint_names); !close.empty()) {
        d.help = "did you mean `" + close + "`?";
      }
    } else if (!Moving(types.at(m.leader))) {
      file.Report(m.element, "joint `" + m.joint + "` mimics joint `" + m.leader + "`, which is " +
                                 types.at(m.leader) + " and does not move");
    } else {
      leader_of[m.joint] = m.leader;
    }
  }
  std::set<std::string> in_reported_cycle;
  for (const MimicRef& m : mimics) {
    if (!leader_of.contains(m.joint) || in_reported_cycle.contains(m.joint)) continue;
    std::vector<std::string> walk{m.joint};
    std::string at = m.joint;
    bool cycle = false;
    while (leader_of.contains(at)) {
      at = leader_of.at(at);
      if (at == m.joint) {
        cycle = true;
        break;
      }
      if (std::find(walk.begin(), walk.end(), at) != walk.end()) break;  // a cycle further up
      walk.push_back(at);
    }
    if (!cycle) continue;
    in_reported_cycle.insert(walk.begin(), walk.end());
    file.Report(m.element, walk.size() == 1
                               ? "joint `" + m.joint + "` mimics itself"
                               : "joints " + ListNames(walk) +
                                     " mimic each other in a cycle, so none has a position");
  }
}

}  // namespace

void CheckJoints(XmlFile& file, const pugi::xml_node& robot) {
  std::map<std::string, std::string> types;
  std::vector<std::string> joint_names;
  for (const pugi::xml_node joint : robot.children("joint")) {
    const std::string name = joint.attribute("name").as_string();
    types.emplace(name, joint.attribute("type").as_string());
    joint_names.push_back(name);
  }
  std::vector<MimicRef> mimics;
  for (const pugi::xml_node joint : robot.children("joint")) {
    const std::string name = joint.attribute("name").as_string();
    const std::string type = joint.attribute("type").as_string();
    if (type.empty()) {
      file.Report(joint, "joint `" + name + "` has no `type`");
      continue;
    }
    if (std::find(kJointTypes.begin(), kJointTypes.end(), type) == kJointTypes.end()) {
      Diagnostic& d = file.Report(joint, "joint `" + name + "` has type `" + type +
                                             "`; URDF joint types are " + ListNames(kJointTypes));
      if (const std::string close = ClosestName(type, kJointTypes); !close.empty()) {
        d.help = "did you mean `" + close + "`?";
      }
      continue;
    }
    CheckOrigin(file, joint, "joint `" + name + "`");
    if (!Moving(type)) continue;  // fixed joints: axis, limits and mimic do not apply
    CheckAxis(file, joint, name);
    const pugi::xml_node mimic = joint.child("mimic");
    CheckLimit(file, joint, name, type, static_cast<bool>(mimic));
    if (mimic) {
      const std::string owner = "the `<mimic>` of joint `" + name + "`";
      double value = 0;
      ReadNumbers(file, mimic, "multiplier", 1, owner, &value);
      ReadNumbers(file, mimic, "offset", 1, owner, &value);
      mimics.push_back({mimic, name, mimic.attribute("joint").as_string()});
    }
  }
  CheckMimics(file, mimics, types, joint_names);
}

}  // namespace lr::verification::detail
