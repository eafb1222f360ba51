// The Promela target against the real consumer: for the case studies and for seeded random
// nets, SPIN's verdicts on the generated model equal the findings of our net analysis, finding
// by finding. SPIN decides from one exhaustive safety run (`pan -E`) which statements are
// unreached; the generated `printf` statements name what each one stands for (codegen/
// promela_target.cc): an outcome of an instance (LR401 when unreached), a stuck execution
// (LR404 when reached), a live transition and whether a probe from its target reached an end of
// its net (LR407 at the entry of a region from which none is reachable).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "analysis/statechart.h"
#include "pipeline/check.h"
#include "codegen/generator.h"
#include "tests/missing_tool.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
const std::string kSource = LR_SOURCE_DIR;

// The net findings of one model, as names: what the analysis reports and what SPIN must show.
struct NetFindings {
  std::set<std::string> unreachable_outcomes;  // LR401: outcome
  std::set<std::string> stuck;                 // LR404: node:outcome
  std::set<std::string> livelocks;             // LR407: the node a livelock region starts at
  friend bool operator==(const NetFindings&, const NetFindings&) = default;
};

std::string Describe(const NetFindings& f) {
  auto list = [](const std::set<std::string>& names) {
    std::string out;
    for (const std::string& name : names) out += (out.empty() ? "" : " ") + name;
    return "{" + out + "}";
  };
  return "LR401 " + list(f.unreachable_outcomes) + ", LR404 " + list(f.stuck) + ", LR407 " +
         list(f.livelocks);
}

// The names between backticks in a message, in order.
std::vector<std::string> Quoted(const std::string& message) {
  std::vector<std::string> names;
  for (std::size_t at = message.find('`'); at != std::string::npos;) {
    const std::size_t end = message.find('`', at + 1);
    if (end == std::string::npos) break;
    names.push_back(message.substr(at + 1, end - at - 1));
    at = message.find('`', end + 1);
  }
  return names;
}

// The analysis' findings per net model (qualified name), read from the check's diagnostics.
std::map<std::string, NetFindings> AnalysisFindings(const CheckRun& run) {
  std::map<FileId, const ModelSymbol*> model_of_file;
  for (const ModelSymbol& model : run.symbols->models()) {
    if (model.file->model_name() != nullptr)
      model_of_file[model.file->model_name()->span.file] = &model;
  }
  std::map<std::string, NetFindings> findings;
  for (const Diagnostic& d : run.diagnostics) {
    if (d.code != Code::LR401 && d.code != Code::LR404 && d.code != Code::LR407) continue;
    const ModelSymbol* model = model_of_file.at(d.span.file);
    const std::vector<std::string> names = Quoted(d.message);
    NetFindings& f = findings[model->qualified_name];
    if (d.code == Code::LR401) f.unreachable_outcomes.insert(names.at(0));  // outcome `o` of …
    if (d.code == Code::LR404) f.stuck.insert(names.at(1) + ":" + names.at(0));  // `o` of `n`
    if (d.code == Code::LR407) f.livelocks.insert(names.at(0));                  // from `n`
  }
  return findings;
}

// What SPIN reported for one generated model: the printf texts of the model and how many of
// their statements pan listed as unreached.
struct SpinRun {
  std::map<std::string, int> printed;    // text -> statements in the model
  std::map<std::string, int> unreached;  // text -> statements pan never executed
  bool Reached(const std::string& text) const {
    auto it = printed.find(text);
    EXPECT_NE(it, printed.end()) << "no statement prints `" << text << "`";
    if (it == printed.end()) return false;
    auto un = unreached.find(text);
    return un == unreached.end() || un->second < it->second;
  }
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Runs spin, the C compiler and pan on `text` in `dir`; fails the test when any step fails or
// the search was not exhaustive.
SpinRun RunSpin(const fs::path& dir, const std::string& text) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "model.pml") << text;
  // spin -o3: no statement merging, so that pan lists every statement it never executed (a
  // merged one would be listed by none). -DSAFETY: reachability only, no cycle search; the
  // other macros drop code a single process without a claim does not need, to compile faster.
  // pan -E: a stuck execution is a finding to count, not an error that ends the search.
  const std::string command =
      "cd '" + dir.string() +
      "' && spin -o3 -a model.pml > spin.log 2>&1 && gcc -O0 -DSAFETY -DNOCLAIM -DNOREDUCE "
      "-DNOBOUNDCHECK -g0 -o pan pan.c > gcc.log 2>&1 && ./pan -E -m100000 -w16 > pan.log 2>&1";
  const int status = std::system(command.c_str());
  SpinRun run;
  const std::string log = ReadFile(dir / "pan.log");
  EXPECT_EQ(status, 0) << dir << ": " << ReadFile(dir / "spin.log") << ReadFile(dir / "gcc.log")
                       << log;
  EXPECT_NE(log.find("errors: 0"), std::string::npos) << log;
  EXPECT_EQ(log.find("max search depth too small"), std::string::npos) << log;
  EXPECT_NE(log.find("Full statespace search"), std::string::npos) << log;
  const std::regex printf_in_model(R"re(printf\("([^"]*)\\n"\))re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), printf_in_model);
       it != std::sregex_iterator(); ++it) {
    ++run.printed[(*it)[1]];
  }
  // `	model.pml:12, state 5, "printf('stuck: S/a:x\n')"`
  const std::regex printf_unreached(R"re(, state \d+, "printf\('([^']*)\\n'\)")re");
  const std::size_t listing = log.find("unreached in proctype");
  EXPECT_NE(listing, std::string::npos) << log;
  if (listing != std::string::npos) {
    const std::string tail = log.substr(listing);
    for (auto it = std::sregex_iterator(tail.begin(), tail.end(), printf_unreached);
         it != std::sregex_iterator(); ++it) {
      ++run.unreached[(*it)[1]];
    }
  }
  return run;
}

// A live transition as its probe statement names it: `live N: <net> <node>:<outcome> -> <target>`
// or `live N: <net> start -> <target>`.
struct LiveEdge {
  std::string number, net, source, target;  // source "start" for the start transition
};

std::vector<LiveEdge> LiveEdges(const SpinRun& run) {
  const std::regex live(R"re(live (\d+): (\S+) (\S+) -> (\S+))re");
  std::vector<LiveEdge> edges;
  for (const auto& [text, count] : run.printed) {
    std::smatch m;
    if (!std::regex_match(text, m, live) || !run.Reached(text)) continue;
    std::string source = m[3];
    if (source != "start") source = source.substr(0, source.find(':'));
    edges.push_back({m[1], m[2], source, m[4]});
  }
  return edges;
}

// SPIN's findings for the instance of net model `model` at `path` (reached, or the comparison
// means nothing), in the analysis' terms.
NetFindings SpinFindings(const SpinRun& run, const Program& program, const ModelSymbol& model,
                         const std::string& path, const std::vector<LiveEdge>& edges) {
  NetFindings f;
  for (const std::string& outcome : program.info(&model).outcomes) {
    if (!run.Reached(path + ":" + outcome)) f.unreachable_outcomes.insert(outcome);
  }
  const std::string stuck_prefix = "stuck: " + path + "/";
  for (const auto& [text, count] : run.printed) {
    if (text.rfind(stuck_prefix, 0) != 0) continue;
    const std::string rest = text.substr(stuck_prefix.size());
    if (rest.find('/') == std::string::npos && run.Reached(text)) f.stuck.insert(rest);
  }
  // A node is co-reachable when a probe from it reached an end of the net; every live
  // transition into it must agree, since the probe starts from the node's entry.
  std::map<std::string, bool> ends;
  for (const LiveEdge& e : edges) {
    if (e.net != path) continue;
    const bool reached = run.Reached("ends " + e.number);
    auto [it, inserted] = ends.try_emplace(e.target, reached);
    EXPECT_EQ(it->second, reached) << path << ": probes into `" << e.target << "` disagree";
  }
  // Like the analysis: the start node when it cannot end the net, and every other node that
  // cannot, entered over a live transition from one that can.
  for (const LiveEdge& e : edges) {
    if (e.net != path || ends.at(e.target)) continue;
    if (e.source == "start") {
      f.livelocks.insert(e.target);
      continue;
    }
    bool start_target = false;
    for (const LiveEdge& s : edges)
      start_target |= s.net == path && s.source == "start" && s.target == e.target;
    if (!start_target && ends.contains(e.source) && ends.at(e.source)) f.livelocks.insert(e.target);
  }
  return f;
}

struct Tally {
  std::size_t spin_runs = 0, instances = 0, nested = 0;
  std::size_t lr401 = 0, lr404 = 0, lr407 = 0, nested_findings = 0;
};

int Layer(ast::ModelKind kind) {
  return kind == ast::ModelKind::kProcess ? 0 : kind == ast::ModelKind::kTask ? 1 : 2;
}

// Which requested nets SPIN runs as roots.
enum class Roots {
  kCoverAll,  // each net is compared at least once, as a root or as a reached instance
  kTopLayer,  // only the nets of the highest layer present (one SPIN run per random model)
};

// Runs SPIN on the Promela of requested nets of `run` and compares every instance it reached,
// the root and the nets nested in it, with the analysis of the instance's model. The highest
// layer goes first, and a net already compared as a reached instance is not run again.
void CrossCheck(const CheckRun& run, const std::string& name, Roots roots, Tally& tally) {
  std::vector<const ModelSymbol*> nets;
  for (const ModelSymbol& model : run.symbols->models()) {
    if (!run.models.files[model.file_index].requested) continue;
    if (model.kind == ast::ModelKind::kSkill || model.kind == ast::ModelKind::kTask ||
        model.kind == ast::ModelKind::kProcess) {
      nets.push_back(&model);
    }
  }
  std::stable_sort(nets.begin(), nets.end(), [](const ModelSymbol* a, const ModelSymbol* b) {
    return Layer(a->kind) < Layer(b->kind);
  });
  const std::map<std::string, NetFindings> analysis = AnalysisFindings(run);
  const fs::path dir = fs::temp_directory_path() / "lr-promela-test" / name;
  std::set<std::string> compared;
  for (const ModelSymbol* root : nets) {
    if (compared.contains(root->qualified_name)) continue;
    if (roots == Roots::kTopLayer && Layer(root->kind) != Layer(nets.front()->kind)) break;
    const std::vector<GeneratedFile> files =
        FindGenerator("promela")->Generate(*run.program, {root});
    ASSERT_EQ(files.size(), 1u) << root->qualified_name;
    SCOPED_TRACE(name + ": " + files[0].path);
    const SpinRun spin = RunSpin(dir / root->qualified_name, files[0].text);
    ++tally.spin_runs;
    const std::vector<LiveEdge> edges = LiveEdges(spin);
    const Statechart chart = BuildStatechart(*run.program, *root);
    std::vector<std::string> path(chart.states.size());
    path[0] = root->name;
    for (std::size_t s = 0; s < chart.states.size(); ++s) {
      const StatechartState& state = chart.states[s];
      if (s > 0) path[s] = path[state.parent] + "/" + state.name;
      if (state.kind != StatechartState::Kind::kComposite) continue;
      bool entered = s == 0;
      for (const LiveEdge& e : edges) {
        entered |= s > 0 && e.net == path[state.parent] && e.target == state.name;
      }
      if (!entered) continue;
      const NetFindings spin_findings =
          SpinFindings(spin, *run.program, *state.model, path[s], edges);
      auto it = analysis.find(state.model->qualified_name);
      const NetFindings ours = it == analysis.end() ? NetFindings{} : it->second;
      EXPECT_EQ(spin_findings, ours)
          << path[s] << " (" << state.model->qualified_name
          << ")\n  SPIN:     " << Describe(spin_findings) << "\n  analysis: " << Describe(ours);
      compared.insert(state.model->qualified_name);
      ++tally.instances;
      tally.lr401 += ours.unreachable_outcomes.size();
      tally.lr404 += ours.stuck.size();
      tally.lr407 += ours.livelocks.size();
      if (s > 0) {
        ++tally.nested;
        tally.nested_findings +=
            ours.unreachable_outcomes.size() + ours.stuck.size() + ours.livelocks.size();
      }
    }
  }
  if (roots == Roots::kCoverAll) {
    for (const ModelSymbol* net : nets) {
      EXPECT_TRUE(compared.contains(net->qualified_name)) << net->qualified_name;
    }
  }
  fs::remove_all(dir);
}

bool HaveSpin() { return std::system("spin -V > /dev/null 2>&1") == 0; }

TEST(Promela, TargetIsRegisteredAndDeterministic) {
  const Generator* promela = FindGenerator("promela");
  ASSERT_NE(promela, nullptr);
  auto run =
      RunCheck(CheckOptionsFor({kSource + "/models/assembly/screwing"}, {kSource + "/models"}));
  ASSERT_EQ(run->error_count(), 0u);
  std::vector<const ModelSymbol*> models;
  for (const ModelSymbol& model : run->symbols->models()) {
    if (run->models.files[model.file_index].requested) models.push_back(&model);
  }
  const auto first = promela->Generate(*run->program, models);
  const auto second = promela->Generate(*run->program, models);
  ASSERT_EQ(first.size(), 4u);  // GraspAndScrew, PlaceOverThread, ScrewAssembly, Screwing
  for (std::size_t f = 0; f < first.size(); ++f) {
    EXPECT_EQ(first[f].path, second[f].path);
    EXPECT_EQ(first[f].text, second[f].text);
    EXPECT_TRUE(first[f].path.ends_with(".pml")) << first[f].path;
  }
}

// Names that are Promela keywords, C keywords or preprocessor macros, SPIN's label prefixes
// (`end`, `progress`, `accept` give a label a meaning), the generator's own names, and an outcome
// named like its net (the process).
TEST(Promela, HostileNamesAreMangled) {
  const fs::path dir = fs::temp_directory_path() / "lr-promela-hostile";
  fs::remove_all(dir);
  fs::create_directories(dir / "h");
  std::ofstream(dir / "h" / "Api.cd")
      << "package h;\n\n<<robot>> classdiagram Api {\n  interface Dev {\n    void act();\n  }\n}\n";
  std::ofstream(dir / "h" / "Go.action")
      << "package h;\n\naction Go {\n  parameters {\n    Dev dev;\n  "
         "}\n  execution {\n    dev.act();\n  }\n  exit od: true;\n"
         "  exit unix: true;\n}\n";
  std::ofstream(dir / "h" / "init.skill")
      << "package h;\n\nskill init {\n  outcomes outcome, linux, finish, init;\n\n  Go end;\n  Go "
         "progress;\n"
         "  Go accept;\n\n  start -> end;\n  end:od -> progress;\n  end:unix -> outcome;\n"
         "  progress:od -> accept;\n  progress:unix -> linux;\n  accept:od -> finish;\n"
         "  accept:unix -> init;\n}\n";
  auto run = RunCheck(CheckOptionsFor({dir.string()}, {dir.string()}));
  ASSERT_EQ(run->error_count(), 0u);
  std::vector<const ModelSymbol*> models;
  for (const ModelSymbol& model : run->symbols->models()) {
    if (model.kind == ast::ModelKind::kSkill) models.push_back(&model);
  }
  const auto files = FindGenerator("promela")->Generate(*run->program, models);
  ASSERT_EQ(files.size(), 1u);
  const std::string& text = files[0].text;
  EXPECT_NE(text.find("active proctype init_2()"), std::string::npos) << text;
  EXPECT_NE(text.find("mtype = { outcome_2, linux_2, finish_2, init_3 };"), std::string::npos)
      << text;
  EXPECT_NE(text.find("outcome = linux_2;"), std::string::npos) << text;
  // Every label carries a prefix, so none starts with a word SPIN gives a meaning.
  const std::regex label(R"(^\s*(\w+):)");
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, label)) continue;
    for (const char* prefix : {"end", "progress", "accept"}) {
      EXPECT_NE(m[1].str().rfind(prefix, 0), 0u) << line;
    }
  }
  if (HaveSpin()) {
    Tally tally;
    CrossCheck(*run, "hostile", Roots::kCoverAll, tally);
    EXPECT_EQ(tally.instances, 1u);
  } else if (testing_util::MissingToolFails()) {
    ADD_FAILURE() << "spin is not on PATH under CI (CI=true; Debian package spin)";
  }
  fs::remove_all(dir);
}

TEST(Promela, SpinAgreesWithTheAnalysisOnTheCaseStudies) {
  if (!HaveSpin()) LR_MISSING_TOOL() << "spin is not on PATH (Debian package spin; .ci/run installs it)";
  Tally tally;
  for (const char* folder : {"assembly", "nxt"}) {
    auto run = RunCheck(CheckOptionsFor({kSource + "/models/" + folder}, {kSource + "/models"}));
    ASSERT_EQ(run->error_count(), 0u) << folder;
    CrossCheck(*run, folder, Roots::kCoverAll, tally);
  }
  EXPECT_GE(tally.instances, 33u);           // every skill, task and process of the case studies
  EXPECT_GT(tally.nested, tally.spin_runs);  // the tasks and processes ran their skills in place
  std::printf("case studies: %zu SPIN runs, %zu instances compared (%zu nested)\n", tally.spin_runs,
              tally.instances, tally.nested);
}

// The shipped erroneous examples of the net findings (`lightrocks explain` shows them): an
// unreachable outcome, a stuck skill nested in a task, a livelock, and a retry loop that is not
// one.
TEST(Promela, SpinAgreesWithTheAnalysisOnTheFaultyExamples) {
  if (!HaveSpin()) LR_MISSING_TOOL() << "spin is not on PATH (Debian package spin; .ci/run installs it)";
  std::vector<std::string> files;
  for (const char* file :
       {"GripNoRetry.skill", "RetryGrip.skill", "SpinForever.skill", "StuckTask.task"}) {
    files.push_back(kSource + "/models/examples/faulty/" + file);
  }
  auto run = RunCheck(CheckOptionsFor(files, {kSource + "/models"}));
  for (const Diagnostic& d : run->diagnostics) {
    if (d.severity == Severity::kError) {
      ASSERT_TRUE(d.code == Code::LR404 || d.code == Code::LR407)
          << Info(d.code).name << " " << d.message;
    }
  }
  Tally tally;
  CrossCheck(*run, "faulty", Roots::kCoverAll, tally);
  EXPECT_EQ(tally.spin_runs, 3u);  // StuckTask runs GripNoRetry in place
  EXPECT_GE(tally.lr401, 3u);
  EXPECT_GE(tally.lr404, 1u);
  EXPECT_GE(tally.lr407, 1u);
}

// A random model in package `p`: actions with one to three exits; skills over the actions,
// tasks over the skills and, over two tasks or sometimes one, a process; each net with a few nodes
// whose outcomes go to random nodes or outcomes of the net, or nowhere. Some names are Promela's,
// C's or SPIN's own words.
std::map<std::string, std::string> RandomModel(std::mt19937& random, const std::string& p) {
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random); };
  auto chance = [&](double p_true) { return std::bernoulli_distribution(p_true)(random); };
  static const std::vector<std::string> kHostile = {
      "if",    "do",     "od",      "fi",   "goto",  "end",    "endState", "progress", "accept",
      "init",  "unix",   "linux",   "main", "skip",  "else",   "never",    "outcome",  "probe",
      "stuck", "finish", "timeout", "np_",  "mtype", "printf", "byte",     "static",   "n_if"};
  std::map<std::string, std::string> files;
  files["Api.cd"] =
      "package " + p +
      ";\n\n<<robot>> classdiagram Api {\n  interface Dev {\n    void act();\n  }\n}\n";
  struct Model {
    std::string name;
    std::vector<std::string> outcomes;
  };
  std::vector<Model> actions;
  for (int a = 0, count = uniform(2, 4); a < count; ++a) {
    Model action{"A" + std::to_string(a), {}};
    std::string text =
        "package " + p + ";\n\naction " + action.name +
        " {\n  parameters {\n    Dev dev;\n  }\n  execution {\n    dev.act();\n  }\n";
    for (int e = 0, exits = uniform(1, 3); e < exits; ++e) {
      action.outcomes.push_back(chance(0.2)
                                    ? kHostile[uniform(0, kHostile.size() - 1)] + std::to_string(e)
                                    : "x" + std::to_string(e));
      text += "  exit " + action.outcomes.back() + ": true;\n";
    }
    files[action.name + ".action"] = text + "}\n";
    actions.push_back(action);
  }
  // A net of `kind` named `name` over `parts`.
  auto net = [&](const std::string& kind, const std::string& name,
                 const std::vector<Model>& parts) {
    Model model{name, {}};
    std::set<std::string> taken;
    auto fresh = [&](const std::string& plain) {
      std::string candidate = chance(0.25) ? kHostile[uniform(0, kHostile.size() - 1)] : plain;
      while (taken.contains(candidate)) candidate += "_";
      taken.insert(candidate);
      return candidate;
    };
    for (int o = 0, count = uniform(1, 3); o < count; ++o)
      model.outcomes.push_back(fresh("done" + std::to_string(o)));
    std::vector<std::string> nodes;
    std::vector<const Model*> node_models;
    for (int n = 0, count = uniform(2, 5); n < count; ++n) {
      nodes.push_back(fresh("n" + std::to_string(n)));
      node_models.push_back(&parts[uniform(0, parts.size() - 1)]);
    }
    // How often a transition leaves the net: low values give livelocks, and some outcomes are
    // never a target.
    const double to_outcome = std::uniform_real_distribution<double>(0.05, 0.6)(random);
    const double unhandled = std::uniform_real_distribution<double>(0.0, 0.25)(random);
    std::string text = "package " + p + ";\n\n" + kind + " " + name + " {\n  outcomes ";
    for (std::size_t o = 0; o < model.outcomes.size(); ++o)
      text += (o ? ", " : "") + model.outcomes[o];
    text += ";\n\n";
    for (std::size_t n = 0; n < nodes.size(); ++n)
      text += "  " + node_models[n]->name + " " + nodes[n] + ";\n";
    text += "\n  start -> " + nodes[uniform(0, nodes.size() - 1)] + ";\n";
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      for (const std::string& outcome : node_models[n]->outcomes) {
        if (chance(unhandled)) continue;
        const std::string target = chance(to_outcome)
                                       ? model.outcomes[uniform(0, model.outcomes.size() - 1)]
                                       : nodes[uniform(0, nodes.size() - 1)];
        text += "  " + nodes[n] + ":" + outcome + " -> " + target + ";\n";
      }
    }
    files[name + "." + kind] = text + "}\n";
    return model;
  };
  // Model names become the process name: sometimes a reserved word itself.
  std::set<std::string> model_names;
  auto name = [&](const std::string& plain) {
    std::string candidate = plain;
    if (chance(0.1)) candidate = kHostile[uniform(0, kHostile.size() - 1)] + "_" + plain;
    if (chance(0.25)) candidate = kHostile[uniform(0, kHostile.size() - 1)];
    if (!model_names.insert(candidate).second) candidate = plain;
    return candidate;
  };
  std::vector<Model> skills, tasks;
  for (int s = 0, count = uniform(1, 3); s < count; ++s)
    skills.push_back(net("skill", name("S" + std::to_string(s)), actions));
  for (int t = 0, count = uniform(1, 2); t < count; ++t)
    tasks.push_back(net("task", name("T" + std::to_string(t)), skills));
  // One model of the highest layer, so that one SPIN run sees the whole nesting.
  if (tasks.size() > 1 || chance(0.3)) net("process", name("P"), tasks);
  return files;
}

TEST(Promela, SpinAgreesWithTheAnalysisOnRandomNets) {
  if (!HaveSpin()) LR_MISSING_TOOL() << "spin is not on PATH (Debian package spin; .ci/run installs it)";
  const auto began = std::chrono::steady_clock::now();
  std::mt19937 random(20261214);
  Tally tally;
  constexpr int kCases = 20;
  for (int c = 0; c < kCases; ++c) {
    const std::string package = "r" + std::to_string(c);
    const fs::path dir = fs::temp_directory_path() / "lr-promela-random" / package;
    fs::remove_all(dir);
    fs::create_directories(dir / package);
    std::string listing;
    for (const auto& [file, text] : RandomModel(random, package)) {
      std::ofstream(dir / package / file) << text;
      listing += "// " + file + "\n" + text;
    }
    SCOPED_TRACE(listing);
    CheckOptions options = CheckOptionsFor({(dir / package).string()}, {dir.string()});
    options.error_limit = 10000;
    auto run = RunCheck(options);
    // Only the findings under test are errors: the models are otherwise well formed.
    for (const Diagnostic& d : run->diagnostics) {
      if (d.severity == Severity::kError) {
        ASSERT_TRUE(d.code == Code::LR404 || d.code == Code::LR407)
            << Info(d.code).name << " " << d.message;
      }
    }
    CrossCheck(*run, package, Roots::kTopLayer, tally);
    fs::remove_all(dir);
  }
  // The random models do exercise every finding, at the root and nested.
  EXPECT_GT(tally.lr401, 0u);
  EXPECT_GT(tally.lr404, 0u);
  EXPECT_GT(tally.lr407, 0u);
  EXPECT_GT(tally.nested, 0u);
  EXPECT_GT(tally.nested_findings, 0u);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  std::printf(
      "%d random models: %zu SPIN runs, %zu instances compared (%zu nested); findings "
      "LR401 %zu, LR404 %zu, LR407 %zu (%zu in nested instances); %.1f s\n",
      kCases, tally.spin_runs, tally.instances, tally.nested, tally.lr401, tally.lr404, tally.lr407,
      tally.nested_findings, seconds);
}

}  // namespace
}  // namespace lr
