// Property test: thousands of seeded random nets, checked against a plain explicit-state search
// written here independently of analysis/net_analysis.cc.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>

#include "analysis/internal/name_index.h"
#include "analysis/net_analysis.h"
#include "analysis/resolve.h"
#include "frontend/loader.h"
#include "frontend/symbol_table.h"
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

// The flat name index of the net analyses against std::map: first position wins, every name
// is found, absent names are absent, also after the index grew past the room it was made with.
TEST(NetProperty, NameIndexAgreesWithMap) {
  std::mt19937_64 rng(77);
  for (int round = 0; round < 200; ++round) {
    const std::size_t count = 1 + rng() % 300;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < count; ++i) names.push_back("n" + std::to_string(rng() % count));
    internal::NameIndex index(rng() % 2 == 0 ? count : 1, [&names](int i) {
      return std::string_view(names[static_cast<std::size_t>(i)]);
    });
    std::map<std::string, int> expected;
    for (std::size_t i = 0; i < count; ++i) {
      const auto [it, inserted] = expected.try_emplace(names[i], static_cast<int>(i));
      const auto [position, index_inserted] = index.TryEmplace(static_cast<int>(i));
      ASSERT_EQ(index_inserted, inserted);
      ASSERT_EQ(position, it->second);
    }
    ASSERT_EQ(index.size(), expected.size());
    for (std::size_t i = 0; i <= count; ++i) {
      const std::string name = "n" + std::to_string(i);
      const auto it = expected.find(name);
      ASSERT_EQ(index.Find(name), it == expected.end() ? -1 : it->second) << name;
    }
    ASSERT_EQ(index.Find(""), -1);
  }
}

// A net with the mistakes that change its graph: unknown and duplicate nodes, unknown or
// missing outcomes, unknown targets, several or no `start`s, several sources per transition.
std::string MessyNetText(std::mt19937_64& rng) {
  auto below = [&](int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); };
  const int nodes = 1 + below(8);
  std::string text = "package demo;\n\nskill Net {\n  outcomes o0, o1;\n\n";
  for (int i = 0; i < nodes; ++i) {
    const int name = below(10) == 0 ? below(nodes) : i;  // now and then a duplicate
    text += "  A" + std::to_string(1 + below(3)) + " n" + std::to_string(name) + ";\n";
  }
  auto node = [&]() { return "n" + std::to_string(below(nodes + 1)); };  // n<nodes> is unknown
  const int starts = below(8) == 0 ? 0 : below(8) == 0 ? 2 : 1;
  for (int s = 0; s < starts; ++s) text += "  start -> " + node() + ";\n";
  const int transitions = below(3 * nodes + 1);
  for (int t = 0; t < transitions; ++t) {
    text += "  ";
    const int sources = below(6) == 0 ? 2 : 1;
    for (int s = 0; s < sources; ++s) {
      text += (s ? ", " : "") + node();
      if (below(6) != 0) text += ":e" + std::to_string(below(4));  // e3 is never an exit
    }
    const int target = below(10);
    text += " -> " +
            (target < 6   ? node()
             : target < 9 ? "o" + std::to_string(below(2))
                          : "nowhere") +
            ";\n";
  }
  return text + "}\n";
}

std::string Describe(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) {
    text += std::string(Info(d.code).name) + " " + std::to_string(d.span.begin) + "-" +
            std::to_string(d.span.end) + " " + d.message + "\n";
    for (const auto& note : d.notes) text += "  note " + note.message + "\n";
    if (d.help) text += "  help " + *d.help + "\n";
    for (const auto& step : d.witness) text += "  step " + step.label + "\n";
  }
  return text;
}

// The net analyses take the nodes each transition names from resolution
// (ModelInfo::target_nodes, source_nodes); without them they look the names up themselves.
// Both must give the same findings, also on nets whose names are broken.
TEST(NetProperty, RecordedNodesAgreeWithLookedUpNodes) {
  const fs::path dir = fs::temp_directory_path() / "lr-net-recorded";
  fs::remove_all(dir);
  fs::create_directories(dir / "demo");
  for (int exits = 1; exits <= 3; ++exits) {
    std::ofstream(dir / "demo" / ("A" + std::to_string(exits) + ".action")) << ActionText(exits);
  }
  std::mt19937_64 rng(2026);
  std::size_t findings = 0;
  for (int round = 0; round < 500; ++round) {
    const std::string text = MessyNetText(rng);
    std::ofstream(dir / "demo/Net.skill", std::ios::trunc) << text;
    DiagnosticSink sink;
    LoadOptions load;
    load.paths = {dir.string()};
    load.roots = {dir.string(), LR_SOURCE_DIR "/tests/golden/lib"};
    const ModelSet models = LoadModels(load, sink);
    const SymbolTable symbols = SymbolTable::Build(models, sink);
    Program program = Resolve(models, symbols, {}, sink);
    const std::vector<Diagnostic> resolved = sink.diagnostics();
    DiagnosticSink recorded_sink;
    recorded_sink.Adopt(resolved);
    const NetAnalysis recorded = AnalyzeNets(program, recorded_sink);
    for (const ModelSymbol& model : symbols.models()) {
      program.info(&model).target_nodes.clear();
      program.info(&model).source_nodes.clear();
    }
    DiagnosticSink looked_up_sink;
    looked_up_sink.Adopt(resolved);
    const NetAnalysis looked_up = AnalyzeNets(program, looked_up_sink);
    ASSERT_EQ(Describe(recorded_sink.diagnostics()), Describe(looked_up_sink.diagnostics()))
        << text;
    ASSERT_EQ(recorded.summaries.size(), looked_up.summaries.size());
    for (std::size_t i = 0; i < recorded.summaries.size(); ++i) {
      ASSERT_EQ(recorded.summaries[i].outcomes, looked_up.summaries[i].outcomes) << text;
      ASSERT_EQ(recorded.summaries[i].known, looked_up.summaries[i].known) << text;
    }
    findings += recorded_sink.diagnostics().size() - resolved.size();
  }
  EXPECT_GT(findings, 100u);  // the nets were analysed, not all skipped as broken
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lr
