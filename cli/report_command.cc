// `lightrocks report`: runs check and analyze and, with a workcell, verify and simulate, gathers
// what they found into a ReportData and writes the HTML page (reports/html). The page is a pure
// function of that data; everything non-trivial about where the data comes from is here.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <ostream>
#include <set>

#include "cli/commands.h"
#include "reports/html/html_report.h"
#include "reports/location.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "verification/verify.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
using html::ReportData;

constexpr std::size_t kClearanceSamples = 24;
constexpr std::size_t kMaxExcerptLines = 4;
constexpr std::size_t kMaxExcerptContext = 120;  // bytes shown either side of a span on a line

bool IsNet(const ModelSymbol& model) {
  return model.kind == ast::ModelKind::kSkill || model.kind == ast::ModelKind::kTask ||
         model.kind == ast::ModelKind::kProcess;
}

// Moves `at` back to the start of a UTF-8 sequence, so that a cut line stays valid UTF-8.
std::size_t CodePointStart(std::string_view text, std::size_t at) {
  while (at > 0 && at < text.size() && (static_cast<unsigned char>(text[at]) & 0xC0) == 0x80) --at;
  return at;
}

std::vector<html::ExcerptLine> Excerpt(const SourceManager& sources, Span span) {
  std::vector<html::ExcerptLine> lines;
  if (!span.valid()) return lines;
  const SourceFile& file = sources.file(span.file);
  const std::string_view text = file.text();
  const std::size_t begin = std::min<std::size_t>(span.begin, text.size());
  const std::size_t end = std::clamp<std::size_t>(span.end, begin, text.size());
  std::size_t line_begin = text.rfind('\n', begin == 0 ? 0 : begin - 1);
  line_begin = (line_begin == std::string_view::npos || begin == 0) ? 0 : line_begin + 1;
  if (begin > 0 && text[begin - 1] == '\n') line_begin = begin;
  while (lines.size() < kMaxExcerptLines && line_begin <= text.size()) {
    std::size_t line_end = text.find('\n', line_begin);
    if (line_end == std::string_view::npos) line_end = text.size();
    const std::size_t mark_begin = std::clamp(begin, line_begin, line_end);
    const std::size_t mark_end = std::clamp(end, mark_begin, line_end);
    html::ExcerptLine line;
    line.number = file.Locate(static_cast<std::uint32_t>(line_begin)).line;
    std::size_t from = line_begin;
    if (mark_begin - from > kMaxExcerptContext)
      from = CodePointStart(text, mark_begin - kMaxExcerptContext);
    std::size_t to = line_end;
    if (to - mark_end > kMaxExcerptContext)
      to = CodePointStart(text, mark_end + kMaxExcerptContext);
    line.before =
        (from > line_begin ? "…" : "") + std::string(text.substr(from, mark_begin - from));
    line.marked = std::string(text.substr(mark_begin, mark_end - mark_begin));
    line.after = std::string(text.substr(mark_end, to - mark_end)) + (to < line_end ? "…" : "");
    if (!line.after.empty() && line.after.back() == '\r') line.after.pop_back();
    lines.push_back(std::move(line));
    if (line_end >= end || line_end >= text.size()) break;
    line_begin = line_end + 1;
  }
  return lines;
}

bool Inside(Span inner, Span outer) {
  return inner.valid() && outer.valid() && inner.file == outer.file && inner.begin >= outer.begin &&
         inner.end <= outer.end;
}

int Rank(const std::string& severity) {
  return severity == "error" ? 3 : severity == "warning" ? 2 : severity == "note" ? 1 : 0;
}

// The nets the page draws: every requested skill, task and process, and every net they use
// (so that drill-down always finds a diagram), requested ones first, each by qualified name.
std::vector<const ModelSymbol*> NetsToDraw(const CheckRun& run) {
  std::set<const ModelSymbol*> wanted;
  std::vector<const ModelSymbol*> todo;
  for (const ModelSymbol& model : run.symbols->models()) {
    if (IsNet(model) && run.models.files[model.file_index].requested) {
      wanted.insert(&model);
      todo.push_back(&model);
    }
  }
  while (!todo.empty()) {
    const ModelSymbol* model = todo.back();
    todo.pop_back();
    for (const ModelSymbol* node : run.program->info(model).node_models) {
      if (node != nullptr && IsNet(*node) && wanted.insert(node).second) todo.push_back(node);
    }
  }
  std::vector<const ModelSymbol*> nets(wanted.begin(), wanted.end());
  std::sort(nets.begin(), nets.end(), [&](const ModelSymbol* a, const ModelSymbol* b) {
    const bool ra = run.models.files[a->file_index].requested;
    const bool rb = run.models.files[b->file_index].requested;
    return ra != rb ? ra : a->qualified_name < b->qualified_name;
  });
  return nets;
}

// Nodes: 0 is `start`, then the net's nodes in source order, then its outcomes.
// `edge_spans` gets the source span of each edge (invalid for `start` edges), for LR402.
html::NetGraph NetGraphOf(const CheckRun& run, const ModelSymbol& model,
                          const std::map<const ModelSymbol*, int>& index,
                          const std::map<const ModelSymbol*, int>& action_index,
                          std::vector<Span>& edge_spans) {
  html::NetGraph graph;
  graph.name = model.name;
  graph.qualified_name = model.qualified_name;
  graph.kind = std::string(Spelling(model.kind));
  graph.file = run.models.files[model.file_index].display_path;
  graph.requested = run.models.files[model.file_index].requested;
  const auto* net = std::get_if<ast::Net>(&model.file->model);
  if (net == nullptr) return graph;
  graph.nodes.push_back({html::NetNode::Kind::kStart, "start", "", "", -1, -1, "", false, {}});
  const auto& node_models = run.program->info(&model).node_models;
  std::map<std::string, int> by_name;
  for (std::size_t i = 0; i < net->nodes.size(); ++i) {
    html::NetNode node;
    node.name = net->nodes[i].name.name;
    node.model = net->nodes[i].model.parts.empty() ? "" : net->nodes[i].model.parts.back().name;
    const ModelSymbol* target = i < node_models.size() ? node_models[i] : nullptr;
    node.model_kind = target != nullptr ? std::string(Spelling(target->kind)) : "unresolved";
    if (target != nullptr) {
      if (auto it = index.find(target); it != index.end()) node.target_net = it->second;
      if (auto it = action_index.find(target); it != action_index.end()) {
        node.target_action = it->second;
      }
    }
    by_name.emplace(node.name, static_cast<int>(graph.nodes.size()));
    graph.nodes.push_back(std::move(node));
  }
  for (const ast::Identifier& outcome : net->outcomes) {
    by_name.emplace(outcome.name, static_cast<int>(graph.nodes.size()));
    graph.nodes.push_back(
        {html::NetNode::Kind::kOutcome, outcome.name, "", "", -1, -1, "", false, {}});
  }
  for (const ast::Transition& t : net->transitions) {
    auto target = by_name.find(t.target.name);
    if (target == by_name.end()) continue;
    if (t.from_start) {
      graph.edges.push_back({0, target->second, "", false});
      edge_spans.push_back(Span{});
    }
    for (const ast::TransitionSource& source : t.sources) {
      auto from = by_name.find(source.node.name);
      if (from == by_name.end()) continue;
      graph.edges.push_back({from->second, target->second,
                             source.outcome ? source.outcome->name : std::string(), false});
      edge_spans.push_back(source.span);
    }
  }
  return graph;
}

// Marks the nodes and edges a finding is about: its primary span inside a node declaration or a
// transition source, or, for findings of the simulation, the last step of its witness.
void AttachFinding(const std::vector<const ModelSymbol*>& nets,
                   const std::vector<std::vector<Span>>& edge_spans,
                   std::vector<html::NetGraph>& graphs, const Diagnostic& d, int finding,
                   html::Finding& out) {
  const std::string severity(SeverityName(d.severity));
  auto mark = [&](int k, int node) {
    html::NetNode& n = graphs[k].nodes[node];
    if (Rank(severity) > Rank(n.worst)) n.worst = severity;
    if (d.code == Code::LR403) n.unreachable = true;
    if (n.findings.empty() || n.findings.back() != finding) n.findings.push_back(finding);
    if (out.net < 0) {
      out.net = k;
      out.node = node;
    }
  };
  std::vector<Span> spans{d.span};
  if (!d.witness.empty()) spans.push_back(d.witness.back().span);
  for (const Span span : spans) {
    if (!span.valid()) continue;
    for (std::size_t k = 0; k < nets.size(); ++k) {
      const auto* net = std::get_if<ast::Net>(&nets[k]->file->model);
      if (net == nullptr || span.file != net->span.file) continue;
      for (std::size_t i = 0; i < net->nodes.size(); ++i) {
        if (Inside(span, net->nodes[i].span)) mark(static_cast<int>(k), static_cast<int>(i) + 1);
      }
      for (std::size_t e = 0; e < edge_spans[k].size(); ++e) {
        // A finding at a transition (LR402, LR405, LR409) is about its source node.
        if (!Inside(span, edge_spans[k][e])) continue;
        if (d.code == Code::LR402) graphs[k].edges[e].dead = true;
        mark(static_cast<int>(k), graphs[k].edges[e].from);
      }
    }
  }
}

html::Finding FindingOf(const Diagnostic& d, const SourceManager& sources) {
  html::Finding f;
  f.code = std::string(Info(d.code).name);
  f.severity = std::string(SeverityName(d.severity));
  f.message = d.message;
  f.location = FormatLocation(sources, d.span);
  f.excerpt = Excerpt(sources, d.span);
  for (const DiagnosticNote& note : d.notes) {
    f.notes.push_back({note.message, note.span.valid() ? FormatLocation(sources, note.span) : ""});
  }
  if (d.help) f.help = *d.help;
  for (const WitnessStep& step : d.witness) f.witness.push_back(step.label);
  return f;
}

std::array<double, 3> RpyDegrees(const Placement& p) {
  const double w = p.rotation[0], x = p.rotation[1], y = p.rotation[2], z = p.rotation[3];
  const double roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  constexpr double kDeg = 180 / std::numbers::pi;
  return {roll * kDeg, pitch * kDeg, yaw * kDeg};
}

html::Body BodyOf(const BodyOutline& outline) {
  static constexpr const char* kKinds[] = {"robot", "tool", "obstacle", "object", "held"};
  return {outline.name, kKinds[static_cast<int>(outline.kind)], outline.corners};
}

// What the replayed run knew at one motion: where it started, and what the tool held.
struct ReplayedMotion {
  Joints q0, q1;
  ObjectLayout layout;
  std::string kind;
};

// One traced run turned into page steps, with the layout replayed through the grasps and
// releases (the trace gives configurations and what is held, not where released objects are).
html::Trace TraceOf(const SimulationReport& report, KinematicCell& cell, const ModelSymbol& root,
                    const Program& program, const std::map<const ModelSymbol*, int>& net_index,
                    const std::string& mode, std::map<std::string, ReplayedMotion>& motions,
                    std::map<std::string, ObjectLayout>& held_layouts) {
  html::Trace trace;
  trace.root = root.qualified_name;
  trace.mode = mode;
  trace.joint_names = cell.joint_names();
  ObjectLayout layout = cell.InitialLayout();
  Joints q = cell.home().value_or(Joints(cell.dof(), 0.0));
  for (const BodyOutline& outline : cell.Outlines(q, layout)) {
    if (outline.kind == BodyOutline::Kind::kObstacle) trace.fixed.push_back(BodyOf(outline));
  }
  bool q_known = cell.home().has_value();
  for (const TraceStep& step : report.trace) {
    html::TraceStep out;
    out.time = step.time;
    out.duration = step.duration;
    out.chain = step.chain;
    out.action = step.action;
    out.call = step.call;
    out.kind = step.kind;
    out.outcome = step.outcome;
    out.held = step.held;
    out.note = step.note;
    out.joints_known = step.joints_known;
    // The diagram node of each level below the root.
    const ModelSymbol* model = &root;
    for (std::size_t level = 1; level < step.chain.size(); ++level) {
      std::pair<int, int> active{-1, -1};
      const ModelSymbol* next = nullptr;
      if (model != nullptr) {
        const auto it = net_index.find(model);
        const auto* net = std::get_if<ast::Net>(&model->file->model);
        if (it != net_index.end() && net != nullptr) {
          for (std::size_t i = 0; i < net->nodes.size(); ++i) {
            if (net->nodes[i].name.name != step.chain[level]) continue;
            active = {it->second, static_cast<int>(i) + 1};
            const auto& node_models = program.info(model).node_models;
            next = i < node_models.size() ? node_models[i] : nullptr;
          }
        }
      }
      out.active.push_back(active);
      model = next;
    }
    std::string path;
    for (std::size_t c = 1; c < step.chain.size(); ++c) path += (c > 1 ? "/" : "") + step.chain[c];
    if (step.joints_known) {
      if (q_known && (step.kind == "ptp" || step.kind == "lin" || step.kind == "compliant")) {
        motions.emplace(path, ReplayedMotion{q, step.q, layout, step.kind});
      }
      q = step.q;
      q_known = true;
      if (step.kind == "grasp" && !step.held.empty()) {
        const int object = cell.ObjectInGraspZone(q, layout);
        if (object >= 0) layout = cell.Grasp(q, object, layout);
        held_layouts.emplace(step.held, layout);
      } else if (step.kind == "release") {
        layout = cell.Release(q, layout);
      }
      for (double v : q) out.joints_deg.push_back(v * 180 / std::numbers::pi);
      out.tcp_position = step.tcp.position;
      out.tcp_rpy_deg = RpyDegrees(step.tcp);
      for (const BodyOutline& outline : cell.Outlines(q, layout)) {
        if (outline.kind != BodyOutline::Kind::kObstacle) out.bodies.push_back(BodyOf(outline));
      }
    }
    if (step.clearance) out.clearance = step.clearance->distance;
    trace.steps.push_back(std::move(out));
  }
  switch (report.end.kind) {
    case PathEnd::Kind::kOutcome:
      trace.end = "ends with `" + report.end.outcome + "`";
      break;
    case PathEnd::Kind::kCut:
      trace.end = "cut by the cycle limit";
      break;
    case PathEnd::Kind::kStopped:
      trace.end = "stopped by the run-time system";
      break;
    case PathEnd::Kind::kStuck:
      trace.end = "stuck: no transition takes the outcome";
      break;
  }
  return trace;
}

// The clearance along one motion of the table: on a replayed run exactly as it ran; otherwise
// between the taught poses it names, from the poses' IK solutions near `home`.
void Profile(html::MotionRow& row, KinematicCell& cell,
             const std::map<std::string, ReplayedMotion>& replayed,
             const std::map<std::string, ObjectLayout>& held_layouts) {
  std::vector<Joints> path;
  ObjectLayout layout;
  if (auto it = replayed.find(row.where); it != replayed.end() && it->second.kind == row.kind) {
    layout = it->second.layout;
    if (row.kind == "lin" && cell.HasPose(row.to)) {
      path = cell.Lin(it->second.q0, row.to, layout).path;
      path.insert(path.begin(), it->second.q0);
    } else {
      path = {it->second.q0, it->second.q1};
    }
    row.profile_source = row.kind == "compliant"
                             ? "replayed run (joint-space interpolation of the compliant motion)"
                             : "replayed run";
  } else if ((row.kind == "ptp" || row.kind == "lin") && cell.HasPose(row.from) &&
             cell.HasPose(row.to)) {
    layout = cell.InitialLayout();
    if (!row.held.empty()) {
      auto held = held_layouts.find(row.held);
      if (held == held_layouts.end()) {
        row.profile_source = "not sampled: no replayed run grasps `" + row.held + "`";
        return;
      }
      layout = held->second;
    }
    const Joints home = cell.home().value_or(Joints(cell.dof(), 0.0));
    const KinematicCell::PoseSolution from = cell.Solve(row.from, home, layout);
    if (!from.reachable) {
      row.profile_source = "not sampled: `" + row.from + "` is not reachable";
      return;
    }
    if (row.kind == "lin") {
      path = cell.Lin(from.q, row.to, layout).path;
      path.insert(path.begin(), from.q);
    } else {
      const KinematicCell::PoseSolution to = cell.Solve(row.to, from.q, layout);
      if (!to.reachable) {
        row.profile_source = "not sampled: `" + row.to + "` is not reachable";
        return;
      }
      path = {from.q, to.q};
    }
    row.profile_source = "from the taught poses (IK near `home`)";
  } else {
    row.profile_source = "not sampled: not on a replayed run";
    return;
  }
  double least = 1e300;
  for (const ClearanceSample& s : cell.ClearanceAlong(path, layout, kClearanceSamples)) {
    row.profile.push_back({s.fraction, s.clearance.distance, s.clearance.in_collision});
    least = std::min(least, s.clearance.distance);
  }
  if (!row.profile.empty()) row.min_clearance = least;
}

const ModelSymbol* FindWorkcell(const CheckRun& run, const std::string& path) {
  const fs::path wanted = fs::absolute(path).lexically_normal();
  for (std::size_t i = 0; i < run.models.files.size(); ++i) {
    if (fs::absolute(run.models.files[i].display_path).lexically_normal() != wanted) continue;
    const ModelSymbol* model = run.symbols->ModelOfFile(i);
    if (model != nullptr && model->kind == ast::ModelKind::kWorkcell) return model;
  }
  return nullptr;
}

std::string Join(const std::vector<std::string>& items, std::string_view separator = ", ") {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : std::string(separator)) + item;
  return out;
}

std::string FormatG(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

}  // namespace

int RunReportCommand(const ReportCommandOptions& options, std::ostream& out, std::ostream& err) {
  const CheckOptions& check = options.verify.check.check;
  std::unique_ptr<CheckRun> run = RunCheck(check);
  for (const IoProblem& problem : run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (run->has_fatal_io_problem()) return 2;

  ReportData data;
  data.version = LR_VERSION;
  data.inputs = check.paths;
  data.title = options.title.empty() ? "LightRocks report: " + Join(check.paths) : options.title;
  data.files_checked = run->requested_files;
  data.min_clearance = options.verify.min_clearance;
  data.gate_rule = options.verify.check.werror ? "errors and warnings fail" : "errors fail";
  if (options.timestamp) {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
    data.timestamp = buffer;
  }

  const std::vector<const ModelSymbol*> nets = NetsToDraw(*run);
  std::map<const ModelSymbol*, int> net_index;
  for (std::size_t k = 0; k < nets.size(); ++k) net_index[nets[k]] = static_cast<int>(k);
  // The actions the drawn nets use, for the last level of the drill-down.
  std::set<const ModelSymbol*, bool (*)(const ModelSymbol*, const ModelSymbol*)> used_actions(
      [](const ModelSymbol* a, const ModelSymbol* b) {
        return a->qualified_name < b->qualified_name;
      });
  for (const ModelSymbol* net : nets) {
    for (const ModelSymbol* node : run->program->info(net).node_models) {
      if (node != nullptr && node->kind == ast::ModelKind::kAction) used_actions.insert(node);
    }
  }
  std::map<const ModelSymbol*, int> action_index;
  for (const ModelSymbol* action : used_actions) {
    action_index[action] = static_cast<int>(data.actions.size());
    html::ActionInfo info;
    info.name = action->name;
    info.qualified_name = action->qualified_name;
    info.file = run->models.files[action->file_index].display_path;
    info.source = std::string(run->models.sources.file(action->file->file).text());
    if (const auto* decl = std::get_if<ast::Action>(&action->file->model)) {
      for (const ast::ExitRule& exit : decl->exits) {
        info.exits.push_back({exit.outcome.name, exit.likelihood_spelling});
      }
    }
    data.actions.push_back(std::move(info));
  }
  std::vector<std::vector<Span>> edge_spans(nets.size());
  for (std::size_t k = 0; k < nets.size(); ++k) {
    data.nets.push_back(NetGraphOf(*run, *nets[k], net_index, action_index, edge_spans[k]));
  }

  DiagnosticSink sink;
  std::optional<std::map<std::string, double>> durations;
  if (!check.workcell.empty()) {
    const ModelSymbol* workcell = FindWorkcell(*run, check.workcell);
    if (workcell == nullptr && run->error_count() == 0) {
      err << "lightrocks: error: `" << check.workcell
          << "` holds no workcell (give it among the paths too)\n";
      return 2;
    }
    data.workcell = check.workcell;
    if (workcell != nullptr) {
      VerifyOptions verify;
      verify.min_clearance = options.verify.min_clearance;
      verify.joint_limit_margin = options.verify.joint_limit_margin_deg * std::numbers::pi / 180;
      verify.resolution = options.verify.resolution;
      verify.plan_budget = options.verify.plan_budget;
      for (const std::string& package : options.verify.packages) {
        const auto eq = package.find('=');
        if (eq == std::string::npos) {
          err << "lightrocks: error: `--package " << package << "`: expected NAME=DIR\n";
          return 2;
        }
        verify.packages.push_back({package.substr(0, eq), package.substr(eq + 1)});
      }
      std::optional<Scenario> scenario;
      if (!options.verify.scenario.empty()) {
        std::ifstream in(options.verify.scenario, std::ios::binary);
        if (!in) {
          err << "lightrocks: error: cannot read scenario `" << options.verify.scenario << "`\n";
          return 2;
        }
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const FileId file = run->models.sources.Add(options.verify.scenario, std::move(text));
        scenario = ParseScenario(run->models.sources, file, sink);
      }
      std::vector<bool> requested(run->models.sources.size(), false);
      for (const LoadedFile& file : run->models.files) requested[file.id] = file.requested;
      requested[run->models.files[workcell->file_index].id] = true;
      std::unique_ptr<KinematicCell> cell =
          BuildKinematicCell(*run->program, *workcell, run->models.sources, sink, verify);
      VerifyReport report = Verify(*run->program, *cell, requested, sink);
      if (cell->usable()) {
        SimOptions exhaustive;
        exhaustive.max_cycles = std::max(1, options.verify.max_cycles);
        std::map<std::string, ReplayedMotion> replayed;
        std::map<std::string, ObjectLayout> held_layouts;
        const std::vector<const ModelSymbol*> roots = SimulationRoots(*run->program, requested);
        for (std::size_t r = 0; r < roots.size(); ++r) {
          SimulationReport simulated = Simulate(*run->program, *roots[r], *cell, sink, exhaustive);
          for (MotionRow& row : simulated.motions) report.motions.push_back(std::move(row));
          // The replayed run: the scenario's outcomes for the first root when one is given,
          // else the first possible outcome at every branch. Its findings repeat verify's.
          SimOptions traced = exhaustive;
          traced.trace = true;
          traced.mode = SimOptions::Mode::kFirst;
          std::string mode = "first outcome at every branch";
          DiagnosticSink scratch;
          DiagnosticSink* trace_sink = &scratch;
          if (scenario && r == 0) {
            traced.mode = SimOptions::Mode::kScenario;
            traced.scenario = &*scenario;
            mode = "scenario " + options.verify.scenario;
            trace_sink = &sink;  // LR614: the scenario does not fit
          }
          const SimulationReport run_trace =
              Simulate(*run->program, *roots[r], *cell, *trace_sink, traced);
          data.traces.push_back(TraceOf(run_trace, *cell, *roots[r], *run->program, net_index, mode,
                                        replayed, held_layouts));
        }
        for (const PoseRow& row : report.poses) {
          html::PoseRow out_row{row.pose,     row.verdict, row.joints,
                                std::nullopt, row.closest, std::nullopt};
          if (std::isfinite(row.clearance)) out_row.clearance = row.clearance;
          // `Verify` measures the margins only at poses it reached without collision.
          if ((row.verdict == "ok" || row.verdict == "warning") &&
              std::isfinite(row.worst_margin)) {
            out_row.worst_margin_deg = row.worst_margin * 180 / std::numbers::pi;
          }
          data.poses.push_back(std::move(out_row));
        }
        for (const MotionRow& row : report.motions) {
          html::MotionRow out_row;
          out_row.where = row.where;
          out_row.from = row.from;
          out_row.to = row.to;
          out_row.kind = row.kind;
          out_row.verdict = row.verdict;
          out_row.held = row.held;
          out_row.duration = row.duration;
          Profile(out_row, *cell, replayed, held_layouts);
          data.motions.push_back(std::move(out_row));
        }
        // Action durations for the probabilistic analysis, as `analyze --workcell` measures
        // them.
        DurationProvider provider = SimulatedDurations(options.verify, err);
        bool ok = true;
        durations = provider(*run, sink, ok);
      }
    }
  }

  std::vector<NetProbabilities> probabilities = RunProbabilityAnalysis(
      *run, options.analyze, nullptr, durations ? &*durations : nullptr, sink);
  std::sort(probabilities.begin(), probabilities.end(),
            [](const NetProbabilities& a, const NetProbabilities& b) {
              return a.model->qualified_name < b.model->qualified_name;
            });
  for (const NetProbabilities& p : probabilities) {
    html::NetProbability out_p;
    out_p.net = p.model->qualified_name;
    out_p.solved = p.solved;
    out_p.error = p.error;
    out_p.outcomes = p.outcomes;
    out_p.stuck = p.stuck;
    out_p.livelock = p.livelock;
    if (std::isfinite(p.expected_time)) out_p.expected_time = p.expected_time;
    out_p.success_probability = p.success_probability;
    out_p.success = p.success;
    data.probabilities.push_back(std::move(out_p));
  }

  AdoptFindings(*run, sink.Take(), check);
  for (std::size_t i = 0; i < run->diagnostics.size(); ++i) {
    const Diagnostic& d = run->diagnostics[i];
    html::Finding finding = FindingOf(d, run->models.sources);
    AttachFinding(nets, edge_spans, data.nets, d, static_cast<int>(i), finding);
    for (const auto& [action, a] : action_index) {
      if (d.span.valid() && d.span.file == action->file->file) {
        data.actions[a].findings.push_back(static_cast<int>(i));
      }
    }
    data.findings.push_back(std::move(finding));
  }
  std::size_t warnings = 0;
  for (const Diagnostic& d : run->diagnostics) warnings += d.severity == Severity::kWarning;
  data.gate_passed = run->error_count() == 0 && (!options.verify.check.werror || warnings == 0);

  data.config.push_back(
      {"configuration", options.config_path.empty() ? "(none)" : options.config_path});
  data.config.push_back(
      {"model roots", check.roots.empty() ? "(the given folders)" : Join(check.roots)});
  data.config.push_back({"workcell", check.workcell.empty() ? "(none)" : check.workcell});
  if (!check.workcell.empty()) {
    data.config.push_back(
        {"minimum clearance", FormatG(options.verify.min_clearance * 1000) + " mm"});
    data.config.push_back(
        {"joint-limit margin", FormatG(options.verify.joint_limit_margin_deg) + " deg"});
    data.config.push_back(
        {"collision-check resolution", FormatG(options.verify.resolution * 1000) + " mm"});
    data.config.push_back({"planning budget", FormatG(options.verify.plan_budget) + " s"});
    data.config.push_back({"cycle bound K", std::to_string(options.verify.max_cycles)});
    data.config.push_back(
        {"scenario", options.verify.scenario.empty() ? "(none)" : options.verify.scenario});
  }
  const Thresholds& t = options.analyze.thresholds;
  data.config.push_back({"min success probability", t.min_success_probability
                                                        ? FormatG(*t.min_success_probability)
                                                        : "(none)"});
  data.config.push_back({"max expected cycle time", t.max_expected_cycle_time.value_or("(none)")});
  std::vector<std::string> severities;
  for (const auto& [code, severity] : check.severity) {
    severities.push_back(std::string(Info(code).name) + "=" +
                         (severity ? std::string(SeverityName(*severity)) : "off"));
  }
  data.config.push_back({"severity overrides", severities.empty() ? "(none)" : Join(severities)});

  const std::string page = html::RenderHtmlReport(data);
  std::ofstream file(options.output, std::ios::binary | std::ios::trunc);
  file << page;
  file.close();
  if (!file) {
    err << "lightrocks: error: cannot write `" << options.output << "`\n";
    return 2;
  }
  std::size_t counts[3] = {0, 0, 0};
  for (const Diagnostic& d : run->diagnostics) ++counts[static_cast<int>(d.severity)];
  out << "wrote " << options.output << " (" << page.size() << " bytes): " << data.nets.size()
      << " nets, " << counts[2] << " errors, " << counts[1] << " warnings, " << counts[0]
      << " notes; gate " << (data.gate_passed ? "passed" : "failed") << "\n";
  return data.gate_passed ? 0 : 1;
}

}  // namespace lr
