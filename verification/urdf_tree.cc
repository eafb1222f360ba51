// The shape of a URDF before urdfdom sees it: names, the links joints refer to, one parent per
// link, no cycle, one root. urdfdom refuses all of these too, but without a line number.
#include <algorithm>
#include <map>
#include <set>

#include "verification/internal/urdf_loader.h"

namespace lr::verification::detail {
namespace {

struct JointEdge {
  pugi::xml_node element;
  std::string name, parent, child;
};

// Reads `<parent link>` or `<child link>` of a joint; reports what is missing or unknown.
std::string LinkOf(XmlFile& file, const pugi::xml_node& joint, const char* role,
                   const std::string& joint_name,
                   const std::map<std::string, pugi::xml_node>& links,
                   const std::vector<std::string>& link_names, bool& ok) {
  const pugi::xml_node element = joint.child(role);
  std::string name = element.attribute("link").as_string();
  if (!element || name.empty()) {
    file.Report(element ? element : joint,
                "joint `" + joint_name + "` has no `<" + role + " link=\"…\"/>`");
    ok = false;
    return {};
  }
  if (!links.contains(name)) {
    Diagnostic& d = file.Report(element, "joint `" + joint_name + "` names " + role + " link `" +
                                             name + "`, which the URDF does not have");
    if (const std::string close = ClosestName(name, link_names); !close.empty()) {
      d.help = "did you mean `" + close + "`?";
    }
    ok = false;
    return {};
  }
  return name;
}

}  // namespace

bool CheckTree(XmlFile& file, const pugi::xml_node& robot) {
  bool ok = true;
  if (std::string(robot.attribute("name").as_string()).empty()) {
    file.Report(robot, "`<robot>` has no `name`");
    ok = false;
  }
  std::map<std::string, pugi::xml_node> links;
  std::vector<std::string> link_names;  // document order
  for (const pugi::xml_node link : robot.children("link")) {
    const std::string name = link.attribute("name").as_string();
    if (name.empty()) {
      file.Report(link, "`<link>` has no `name`");
      ok = false;
    } else if (const auto it = links.find(name); it != links.end()) {
      file.Report(link, "a second link is named `" + name + "` (the first is on line " +
                            std::to_string(file.LineOf(it->second)) + ")");
      ok = false;
    } else {
      links.emplace(name, link);
      link_names.push_back(name);
    }
  }
  if (links.empty()) {
    file.Report(robot,
                "robot `" + std::string(robot.attribute("name").as_string()) + "` has no `<link>`");
    return false;
  }

  std::vector<JointEdge> edges;
  std::map<std::string, pugi::xml_node> joints;
  std::map<std::string, std::size_t> parent_edge;  // child link -> its joint in `edges`
  for (const pugi::xml_node joint : robot.children("joint")) {
    const std::string name = joint.attribute("name").as_string();
    if (name.empty()) {
      file.Report(joint, "`<joint>` has no `name`");
      ok = false;
      continue;
    }
    if (const auto it = joints.find(name); it != joints.end()) {
      file.Report(joint, "a second joint is named `" + name + "` (the first is on line " +
                             std::to_string(file.LineOf(it->second)) + ")");
      ok = false;
      continue;
    }
    joints.emplace(name, joint);
    bool named = true;
    const std::string parent = LinkOf(file, joint, "parent", name, links, link_names, named);
    const std::string child = LinkOf(file, joint, "child", name, links, link_names, named);
    if (!named) {
      ok = false;
      continue;
    }
    if (parent == child) {
      file.Report(joint, "joint `" + name + "` joins link `" + parent + "` to itself");
      ok = false;
      continue;
    }
    if (const auto it = parent_edge.find(child); it != parent_edge.end()) {
      file.Report(joint, "link `" + child + "` is the child of joint `" + name +
                             "` and of joint `" + edges[it->second].name + "` (line " +
                             std::to_string(file.LineOf(edges[it->second].element)) +
                             "); a URDF is a tree, each link has one parent joint");
      ok = false;
      continue;
    }
    parent_edge.emplace(child, edges.size());
    edges.push_back({joint, name, parent, child});
  }

  // Cycles: walk up from every link; a walk that meets itself is a cycle, reported once at the
  // joint of the cycle that comes first in the file.
  std::map<std::string, int> state;  // 0 unvisited, 1 on the current walk, 2 done
  std::set<std::size_t> reported;
  for (const std::string& start : link_names) {
    std::vector<std::string> walk;
    std::string link = start;
    while (state[link] == 0) {
      state[link] = 1;
      walk.push_back(link);
      const auto it = parent_edge.find(link);
      if (it == parent_edge.end()) break;
      link = edges[it->second].parent;
    }
    if (state[link] == 1 && parent_edge.contains(link)) {
      // `link` is on this walk and has a parent: the walk from it back to it is a cycle.
      std::vector<std::size_t> cycle;
      std::string at = link;
      do {
        cycle.push_back(parent_edge.at(at));
        at = edges[parent_edge.at(at)].parent;
      } while (at != link);
      std::size_t first = cycle[0];
      for (std::size_t e : cycle) first = std::min(first, e);
      if (reported.insert(first).second) {
        std::vector<std::string> names;
        for (std::size_t e = 0; e < edges.size(); ++e) {
          if (std::find(cycle.begin(), cycle.end(), e) != cycle.end()) {
            names.push_back(edges[e].name);
          }
        }
        file.Report(edges[first].element,
                    "joints " + ListNames(names) + " form a cycle; a URDF is a tree");
        ok = false;
      }
    }
    for (const std::string& l : walk) state[l] = 2;
  }

  std::vector<std::string> roots;
  for (const std::string& name : link_names) {
    if (!parent_edge.contains(name)) roots.push_back(name);
  }
  // A joint left out above leaves its child without a parent: that is its finding, not a root.
  if (roots.size() > 1 && ok) {
    Diagnostic& d = file.Report(links.at(roots[1]),
                                "link `" + roots[1] + "` is not attached to link `" + roots[0] +
                                    "`: the robot has " + std::to_string(roots.size()) +
                                    " root links, " + ListNames(roots) + ", and a URDF has one");
    d.help = "join the links with a `<joint>`, or remove the ones the robot does not have";
    ok = false;
  }
  return ok;
}

}  // namespace lr::verification::detail
