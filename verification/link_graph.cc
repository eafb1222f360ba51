#include "verification/internal/link_graph.h"

#include <algorithm>
#include <numeric>

namespace lr::verification {
namespace {

// Union-find over link indices.
struct Groups {
  std::vector<int> parent;
  explicit Groups(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void Join(int a, int b) { parent[Find(a)] = Find(b); }
  // Dense numbers 0 … k-1 in order of first appearance.
  std::vector<int> Numbered() {
    std::vector<int> number(parent.size(), -1), out(parent.size());
    int next = 0;
    for (std::size_t i = 0; i < parent.size(); ++i) {
      const int root = Find(static_cast<int>(i));
      if (number[root] < 0) number[root] = next++;
      out[i] = number[root];
    }
    return out;
  }
};

struct Edge {
  int parent, child;
  bool fixed;      // a fixed joint
  bool dof;        // a degree of freedom of the robot
};

}  // namespace

LinkGraph::LinkGraph(const RobotModel& robot, const RobotModel* tool, int mount_link) {
  robot_links_ = static_cast<int>(robot.links.size());
  std::vector<Edge> edges;
  auto add_model = [&](const RobotModel& model, int first) {
    for (const Link& link : model.links) {
      names_.push_back(link.name);
      has_geometry_.push_back(!link.shapes.empty());
    }
    for (const Joint& joint : model.joints) {
      edges.push_back({first + joint.parent_link, first + joint.child_link, !joint.moving(),
                       &model == &robot && joint.dof >= 0});
    }
  };
  add_model(robot, 0);
  if (tool != nullptr && mount_link >= 0) {
    add_model(*tool, robot_links_);
    edges.push_back({mount_link, robot_links_ + tool->root_link, true, false});
  }
  const std::size_t n = names_.size();
  Groups rigid(n), moving(n);
  for (const Edge& edge : edges) {
    if (edge.fixed) rigid.Join(edge.parent, edge.child);
    if (!edge.dof) moving.Join(edge.parent, edge.child);
  }
  rigid_ = rigid.Numbered();
  moving_group_ = moving.Numbered();

  // Adjacency between rigid bodies, then through bodies without geometry: a body that cannot
  // collide joins its neighbours to each other, until no such body is left to look through.
  const std::size_t bodies = rigid_.empty() ? 0 : *std::max_element(rigid_.begin(), rigid_.end()) + 1;
  adjacent_.assign(bodies, std::vector<bool>(bodies, false));
  std::vector<bool> body_geometry(bodies, false);
  for (std::size_t l = 0; l < n; ++l) {
    if (has_geometry_[l]) body_geometry[rigid_[l]] = true;
  }
  for (const Edge& edge : edges) {
    const int a = rigid_[edge.parent], b = rigid_[edge.child];
    if (a != b) adjacent_[a][b] = adjacent_[b][a] = true;
  }
  for (std::size_t body = 0; body < bodies; ++body) {
    if (body_geometry[body]) continue;
    std::vector<std::size_t> neighbours;
    for (std::size_t other = 0; other < bodies; ++other) {
      if (adjacent_[body][other]) neighbours.push_back(other);
    }
    for (std::size_t x : neighbours) {
      for (std::size_t y : neighbours) {
        if (x != y) adjacent_[x][y] = true;
      }
    }
  }
}

int LinkGraph::Find(const std::string& name) const {
  for (std::size_t l = 0; l < names_.size(); ++l) {
    if (names_[l] == name) return static_cast<int>(l);
  }
  return -1;
}

bool LinkGraph::Adjacent(int a, int b) const {
  const int x = rigid_[a], y = rigid_[b];
  return x != y && adjacent_[x][y];
}

}  // namespace lr::verification
