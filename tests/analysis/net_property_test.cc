// Property test: thousands of seeded random nets, checked against a plain explicit-state search
// written here independently of analysis/net_analysis.cc.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "pipeline/check.h"
#include "reports/location.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

struct RandomNet {
  int nodes;
  std::vector<int> exits;                 // per node: number of exits of its action
  std::vector<std::vector<int>> target;   // [node][exit]: -1 missing, >= 0 node, <= -2 outcome
  int outcomes;
  int start;
};

RandomNet Generate(std::mt19937_64& rng) {
  auto below = [&](int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); };
  RandomNet net;
  net.nodes = 1 + below(8);
  net.outcomes = 1 + below(3);
  net.start = below(net.nodes);
  for (int i = 0; i < net.nodes; ++i) {
    net.exits.push_back(1 + below(3));
    std::vector<int> row;
    for (int e = 0; e < net.exits.back(); ++e) {
      const int roll = below(10);
      row.push_back(roll == 0 ? -1 : roll < 6 ? below(net.nodes) : -2 - below(net.outcomes));
    }
    net.target.push_back(row);
  }
  return net;
}

std::string ActionText(int exits) {
  std::string text = "package demo;\n\nimport robot.Robot;\n\naction A" + std::to_string(exits) +
                     " {\n  parameters {\n    Gripper gripper;\n  }\n  execution {\n"
                     "    gripper.open();\n  }\n";
  for (int e = 0; e < exits; ++e) text += "  exit e" + std::to_string(e) + ": gripper.holding();\n";
  return text + "}\n";
}

std::string NetText(const RandomNet& net) {
  std::string text = "package demo;\n\nskill Net {\n  outcomes";
  for (int o = 0; o < net.outcomes; ++o) text += std::string(o ? "," : "") + " o" + std::to_string(o);
  text += ";\n\n";
  for (int i = 0; i < net.nodes; ++i) {
    text += "  A" + std::to_string(net.exits[i]) + " n" + std::to_string(i) + ";\n";
  }
  text += "\n  start -> n" + std::to_string(net.start) + ";\n";
  for (int i = 0; i < net.nodes; ++i) {
    for (int e = 0; e < net.exits[i]; ++e) {
      const int t = net.target[i][e];
      if (t == -1) continue;
      text += "  n" + std::to_string(i) + ":e" + std::to_string(e) + " -> " +
              (t >= 0 ? "n" + std::to_string(t) : "o" + std::to_string(-2 - t)) + ";\n";
    }
  }
  return text + "}\n";
}

struct Expected {
  std::set<int> unreachable_nodes;
  std::set<std::pair<int, int>> unhandled;
  std::set<int> unreached_outcomes;
  std::set<int> trapped;  // reachable, and no outcome and no stuck point reachable from it
};

Expected Search(const RandomNet& net) {
  Expected expected;
  std::vector<bool> seen(net.nodes, false);
  std::vector<int> work{net.start};
  seen[net.start] = true;
  std::set<int> reached;
  while (!work.empty()) {
    const int u = work.back();
    work.pop_back();
    for (int e = 0; e < net.exits[u]; ++e) {
      const int t = net.target[u][e];
      if (t == -1) expected.unhandled.insert({u, e});
      else if (t >= 0 && !seen[t]) seen[t] = true, work.push_back(t);
      else if (t <= -2) reached.insert(-2 - t);
    }
  }
  for (int i = 0; i < net.nodes; ++i) {
    if (!seen[i]) expected.unreachable_nodes.insert(i);
  }
  for (int o = 0; o < net.outcomes; ++o) {
    if (!reached.contains(o)) expected.unreached_outcomes.insert(o);
  }
  // Fixpoint: a node ends when it can finish the net or get stuck, directly or via others.
  std::vector<bool> ends(net.nodes, false);
  for (bool changed = true; changed;) {
    changed = false;
    for (int u = 0; u < net.nodes; ++u) {
      if (ends[u]) continue;
      for (int t : net.target[u]) {
        if (t < 0 || ends[t]) {
          ends[u] = true;
          changed = true;
          break;
        }
      }
    }
  }
  for (int i = 0; i < net.nodes; ++i) {
    if (seen[i] && !ends[i]) expected.trapped.insert(i);
  }
  return expected;
}

TEST(NetProperty, RandomNetsAgreeWithExplicitSearch) {
  const fs::path dir = fs::temp_directory_path() / "lr-net-property";
  fs::remove_all(dir);
  fs::create_directories(dir / "demo");
  for (int exits = 1; exits <= 3; ++exits) {
    std::ofstream(dir / "demo" / ("A" + std::to_string(exits) + ".action")) << ActionText(exits);
  }
  const std::string library = LR_SOURCE_DIR "/tests/golden/lib";
  std::mt19937_64 rng(424242);
  for (int round = 0; round < 2000; ++round) {
    const RandomNet net = Generate(rng);
    std::ofstream(dir / "demo/Net.skill", std::ios::trunc) << NetText(net);
    auto run = RunCheck(CheckOptionsFor({(dir / "demo/Net.skill").string()},
                                        {dir.string(), library}));
    const Expected expected = Search(net);
    std::set<int> unreachable, unreached, livelocked;
    std::set<std::pair<int, int>> unhandled;
    const SourceFile* file = nullptr;
    for (const Diagnostic& d : run->diagnostics) {
      file = &run->models.sources.file(d.span.file);
      const std::string_view text = file->text().substr(d.span.begin, d.span.end - d.span.begin);
      if (d.code == Code::LR403 || d.code == Code::LR404 || d.code == Code::LR407) {
        const int node = std::stoi(std::string(text.substr(text.find(" n") + 2)));
        if (d.code == Code::LR403) unreachable.insert(node);
        if (d.code == Code::LR407) livelocked.insert(node);
        if (d.code == Code::LR404) {
          const auto at = d.message.find("`e");
          unhandled.insert({node, std::stoi(d.message.substr(at + 2))});
          // The witness ends with the unhandled outcome.
          ASSERT_FALSE(d.witness.empty());
          EXPECT_EQ(d.witness.back().label, "n" + std::to_string(node) + ":" +
                                                d.message.substr(at + 1, d.message.find('`', at + 1) - at - 1));
        }
      } else if (d.code == Code::LR401) {
        unreached.insert(std::stoi(std::string(text.substr(1))));
      }
    }
    ASSERT_EQ(unreachable, expected.unreachable_nodes) << NetText(net);
    ASSERT_EQ(unhandled, expected.unhandled) << NetText(net);
    ASSERT_EQ(unreached, expected.unreached_outcomes) << NetText(net);
    // LR407 is reported at the entries of trapped regions: all are trapped, and a trap is never
    // silent.
    for (int node : livelocked) ASSERT_TRUE(expected.trapped.contains(node)) << NetText(net);
    ASSERT_EQ(livelocked.empty(), expected.trapped.empty()) << NetText(net);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lr
