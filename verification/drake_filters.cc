// drake's collision filter groups in a URDF: `<drake:collision_filter_group name="A">` with
// `<drake:member link="…"/>` and `<drake:ignored_collision_filter_group name="B"/>` filters every
// member of A against every member of B (A against itself: all pairs of its members).
// `<drake:member_group name="C"/>` makes C's members members of A.
#include <algorithm>
#include <map>
#include <set>

#include "verification/internal/urdf_loader.h"

namespace lr::verification::detail {
namespace {

struct FilterGroup {
  pugi::xml_node element;
  std::vector<std::string> members;
  std::vector<std::string> member_groups;
  std::vector<std::pair<std::string, pugi::xml_node>> ignored;
};

// Members of `name` with those of its member groups (each group once, so cycles end).
void Collect(const std::map<std::string, FilterGroup>& groups, const std::string& name,
             std::set<std::string>& seen, std::vector<std::string>& out) {
  if (!seen.insert(name).second) return;
  const auto it = groups.find(name);
  if (it == groups.end()) return;
  for (const std::string& member : it->second.members) {
    if (std::find(out.begin(), out.end(), member) == out.end()) out.push_back(member);
  }
  for (const std::string& group : it->second.member_groups) Collect(groups, group, seen, out);
}

}  // namespace

void ReadDrakeFilterGroups(XmlFile& file, const pugi::xml_node& robot, RobotModel& model) {
  std::map<std::string, FilterGroup> groups;
  std::vector<std::string> order;
  for (const pugi::xml_node element : robot.children("drake:collision_filter_group")) {
    const std::string name = element.attribute("name").as_string();
    if (name.empty() || groups.contains(name)) {
      file.Report(element, name.empty()
                               ? "a `<drake:collision_filter_group>` has no `name`"
                               : "a second collision filter group is named `" + name + "`");
      continue;
    }
    FilterGroup group{element, {}, {}, {}};
    for (const pugi::xml_node child : element.children()) {
      const std::string kind = child.name();
      if (kind == "drake:member") {
        const std::string link = child.attribute("link").as_string();
        if (model.FindLink(link) < 0) {
          std::vector<std::string> names;
          for (const Link& l : model.links) names.push_back(l.name);
          Diagnostic& d = file.Report(child, "collision filter group `" + name + "` names link `" +
                                                 link + "`, which the URDF does not have");
          if (const std::string close = ClosestName(link, names); !close.empty()) {
            d.help = "did you mean `" + close + "`?";
          }
          continue;
        }
        group.members.push_back(link);
      } else if (kind == "drake:member_group") {
        group.member_groups.push_back(child.attribute("name").as_string());
      } else if (kind == "drake:ignored_collision_filter_group") {
        group.ignored.emplace_back(child.attribute("name").as_string(), child);
      }
    }
    groups.emplace(name, std::move(group));
    order.push_back(name);
  }

  std::set<std::pair<std::string, std::string>> seen;
  for (const std::string& name : order) {
    const FilterGroup& group = groups.at(name);
    std::vector<std::string> members;
    std::set<std::string> visited;
    Collect(groups, name, visited, members);
    for (const auto& [other, element] : group.ignored) {
      if (!groups.contains(other)) {
        file.Report(element, "collision filter group `" + name + "` ignores group `" + other +
                                 "`, which the URDF does not have");
        continue;
      }
      std::vector<std::string> others;
      std::set<std::string> other_visited;
      Collect(groups, other, other_visited, others);
      const std::string reason = other == name ? "drake group `" + name + "`"
                                               : "drake groups `" + name + "` and `" + other + "`";
      for (const std::string& a : members) {
        for (const std::string& b : others) {
          if (a == b) continue;
          // Each unordered pair once, with the first group that filters it.
          const auto key = a < b ? std::make_pair(a, b) : std::make_pair(b, a);
          if (!seen.insert(key).second) continue;
          model.filtered_pairs.push_back({a, b, reason, file.SpanOf(group.element)});
        }
      }
    }
  }
}

}  // namespace lr::verification::detail
