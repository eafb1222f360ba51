// Promela for SPIN: one process per root model that runs the root's hierarchical statechart
// with the outcome of every action a nondeterministic choice among its exits (entry and exit
// rules abstracted away, as in the structural net analysis). A node that is a net runs its
// sub-net in place and continues with the sub-net's outcome. Every instance of a sub-net gets
// its own code, so SPIN's report of unreached statements speaks per instance.
//
// What SPIN answers, with one exhaustive safety run (`spin -o3 -a`, then `./pan -E`), from the
// statements pan reports as unreached (docs/codegen.md, "Promela"):
// - `printf("<path>:<outcome>")`, printed when a node or net finishes with an outcome: whether
//   the outcome can be reached (LR401 when a net's outcome cannot).
// - `printf("stuck: <path>:<outcome>")`, before the process blocks: an outcome no transition
//   takes (LR404); pan without -E reports it as an invalid end state with a trail.
// - livelock (LR407) needs "from here no outcome is reachable", which is not a path property
//   that LTL can state. A probe turns it into reachability: entering a node over transition N,
//   the process may set `probe = N` (printing `live N`), and when the net that holds the
//   transition then finishes or gets stuck, it prints `ends N` and stops. `live N` reached and
//   `ends N` unreached: no end of that net is reachable from the transition's target.
#include <algorithm>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/statechart.h"
#include "codegen/generator.h"
#include "codegen/names.h"
#include "codegen/targets.h"

namespace lr {
namespace {

const std::set<std::string, std::less<>>& Reserved() {
  // Promela's keywords and predefined names, the C keywords that pan.c could meet, the macros
  // the C preprocessor SPIN runs defines (`linux` would become `1`), and the names used below.
  static const std::set<std::string, std::less<>> kReserved = {
      "active",       "assert",     "atomic",   "bit",      "bool",     "break",
      "byte",         "c_code",     "c_decl",   "c_expr",   "c_state",  "c_track",
      "chan",         "d_proctype", "d_step",   "do",       "else",     "empty",
      "enabled",      "eval",       "false",    "fi",       "for",      "full",
      "get_priority", "goto",       "hidden",   "if",       "in",       "init",
      "inline",       "int",        "len",      "local",    "ltl",      "mtype",
      "nempty",       "never",      "nfull",    "notrace",  "np_",      "od",
      "of",           "pc_value",   "pid",      "print",    "printf",   "printm",
      "priority",     "proctype",   "provided", "run",      "select",   "set_priority",
      "short",        "show",       "skip",     "timeout",  "trace",    "true",
      "typedef",      "unless",     "unsigned", "xr",       "xs",       "STDIN",
      "SET",          "_",          "_last",    "_nr_pr",   "_pid",     "_priority",
      "auto",         "case",       "char",     "const",    "continue", "default",
      "double",       "enum",       "extern",   "float",    "long",     "main",
      "register",     "return",     "signed",   "sizeof",   "static",   "struct",
      "switch",       "union",      "void",     "volatile", "while",    "linux",
      "unix",         "i386",       "outcome",  "probe",    "stuck",    "finish"};
  return kReserved;
}

// Text inside a Promela string: model names are identifiers, but nothing from a model may end
// the string or become a printf conversion.
std::string PrintfText(const std::string& text) {
  const bool plain = std::none_of(text.begin(), text.end(), [](char c) {
    return c == '"' || c == '\\' || c == '%' || static_cast<unsigned char>(c) < 0x20;
  });
  if (plain) return text;  // the usual case: identifiers, `/`, `:` and spaces
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
    if (c == '%') out += '%';
  }
  return out;
}

class PromelaWriter {
 public:
  PromelaWriter(const Program& program, const ModelSymbol& model)
      : program_(program),
        model_(model),
        chart_(BuildStatechart(program, model)),
        process_(NameScope(Reserved()).Get(model.name)),
        reserved_(WithProcess(process_)),
        names_(reserved_) {}

  std::string Document();

 private:
  using Statements = std::vector<std::string>;  // one statement may span several lines

  bool IsFinal(int s) const { return chart_.states[s].kind == StatechartState::Kind::kFinal; }
  // The outcomes a node of the net can finish with: an action's exits, a net's outcomes.
  std::vector<std::string> Outcomes(int s) const;
  bool HasUnhandledOutcome(int net) const;
  void NameStates();
  void NumberEdges();
  // What runs after state `s`, a node of a net, finished with `outcome`.
  Statements Leave(int s, const std::string& outcome) const;
  // Taking transition number `edge` (0: not probed) into `target`.
  Statements Enter(int edge, int target, const std::string& what) const;
  // Diverts a probe started at a transition of `net` when the net ends.
  Statements ProbeCheck(int net) const;
  void EmitNet(int net, int depth);
  void EmitNode(int s, int depth);
  void Line(int depth, const std::string& text) {
    const std::size_t indent = static_cast<std::size_t>(2 * depth);
    out_.append(indent, ' ');
    AppendIndented(out_, text, indent);
    out_ += '\n';
  }
  void Emit(const Statements& statements, int depth) {
    for (const std::string& statement : statements) Line(depth, statement + ";");
  }
  // Appends `text` with `indent` spaces after each of its line breaks. This is the hot loop of
  // the target (a process expands every instance below it), hence whole lines at a time.
  static void AppendIndented(std::string& out, std::string_view text, std::size_t indent) {
    for (std::size_t begin = 0;;) {
      const std::size_t end = text.find('\n', begin);
      if (end == std::string_view::npos) {
        out.append(text.substr(begin));
        return;
      }
      out.append(text.substr(begin, end + 1 - begin));
      out.append(indent, ' ');
      begin = end + 1;
    }
  }
  // An `if` with one branch per alternative, as one statement.
  static std::string Choice(const std::vector<Statements>& branches) {
    std::string text = "if\n";
    for (const Statements& branch : branches) {
      text += ":: ";
      for (std::size_t k = 0; k < branch.size(); ++k) {
        if (k > 0) text += ";\n   ";
        AppendIndented(text, branch[k], 3);
      }
      text += '\n';
    }
    return text + "fi";
  }

  const Program& program_;
  const ModelSymbol& model_;
  const Statechart chart_;
  // The process is named after the model; an outcome of the same name must not get the same
  // identifier, so the process name is reserved for the rest.
  static std::set<std::string, std::less<>> WithProcess(const std::string& process) {
    std::set<std::string, std::less<>> reserved = Reserved();
    reserved.insert(process);
    return reserved;
  }
  const std::string process_;
  const std::set<std::string, std::less<>> reserved_;
  NameScope names_;
  std::vector<std::string> path_;   // instance path, `/`-joined from the root's model name
  std::vector<std::string> label_;  // entry label of a node, or of a final state
  std::vector<std::string> probed_label_, stuck_label_;  // per net: where probes and stuck end
  std::vector<int> first_edge_, last_edge_;              // per net: its probe numbers
  std::vector<int> start_edge_;                          // per net: the number of `start`
  std::vector<int> edge_of_;                             // per transition, 0 for outcomes
  std::vector<std::vector<int>> from_, in_net_;  // transitions by source, and by source's net
  std::string out_;
};

void PromelaWriter::NameStates() {
  const std::size_t n = chart_.states.size();
  path_.assign(n, {});
  label_.assign(n, {});
  probed_label_.assign(n, {});
  stuck_label_.assign(n, {});
  path_[0] = model_.name;
  for (std::size_t s = 1; s < n; ++s) {
    path_[s] = path_[chart_.states[s].parent] + "/" + chart_.states[s].name;
  }
  // Prefixes keep labels apart from the outcome constants and from SPIN's own label prefixes
  // (`end`, `progress`, `accept` would change what a label means).
  for (std::size_t s = 0; s < n; ++s) {
    if (s > 0) label_[s] = names_.Get((IsFinal(static_cast<int>(s)) ? "o/" : "n/") + path_[s]);
    if (chart_.states[s].kind == StatechartState::Kind::kComposite) {
      probed_label_[s] = names_.Get("p/" + path_[s]);
      stuck_label_[s] = names_.Get("k/" + path_[s]);
    }
  }
}

void PromelaWriter::NumberEdges() {
  // Numbers are consecutive per net, so a range tells whether a probe belongs to it. Only
  // transitions into nodes are probed: one into an outcome ends the net at once.
  const std::size_t n = chart_.states.size();
  first_edge_.assign(n, 0);
  last_edge_.assign(n, -1);
  start_edge_.assign(n, 0);
  edge_of_.assign(chart_.transitions.size(), 0);
  from_.assign(n, {});
  in_net_.assign(n, {});
  for (std::size_t t = 0; t < chart_.transitions.size(); ++t) {
    from_[chart_.transitions[t].source].push_back(static_cast<int>(t));
    in_net_[chart_.states[chart_.transitions[t].source].parent].push_back(static_cast<int>(t));
  }
  int next = 1;
  for (std::size_t net = 0; net < n; ++net) {
    const StatechartState& state = chart_.states[net];
    if (state.kind != StatechartState::Kind::kComposite) continue;
    first_edge_[net] = next;
    if (state.initial > 0 && !IsFinal(state.initial)) start_edge_[net] = next++;
    for (int t : in_net_[net]) {
      if (!IsFinal(chart_.transitions[t].target)) edge_of_[t] = next++;
    }
    last_edge_[net] = next - 1;
  }
}

std::vector<std::string> PromelaWriter::Outcomes(int s) const {
  const StatechartState& state = chart_.states[s];
  if (state.kind == StatechartState::Kind::kSimple) return program_.info(state.model).outcomes;
  std::vector<std::string> outcomes;
  for (int child : state.children) {
    if (IsFinal(child)) outcomes.push_back(chart_.states[child].name);
  }
  return outcomes;
}

bool PromelaWriter::HasUnhandledOutcome(int net) const {
  for (int child : chart_.states[net].children) {
    if (IsFinal(child)) continue;
    for (const std::string& outcome : Outcomes(child)) {
      bool handled = false;
      for (int t : from_[child]) handled |= chart_.transitions[t].outcome == outcome;
      if (!handled) return true;
    }
  }
  return false;
}

PromelaWriter::Statements PromelaWriter::Enter(int edge, int target,
                                               const std::string& what) const {
  Statements statements;
  if (edge > 0) {
    const std::string n = std::to_string(edge);
    statements.push_back(Choice(
        {{"probe == 0 -> probe = " + n, "printf(\"live " + n + ": " + PrintfText(what) + "\\n\")"},
         {"skip"}}));
  }
  statements.push_back("goto " + label_[target]);
  return statements;
}

PromelaWriter::Statements PromelaWriter::Leave(int s, const std::string& outcome) const {
  const int net = chart_.states[s].parent;
  std::vector<Statements> ways;
  for (int t : from_[s]) {
    const StatechartTransition& transition = chart_.transitions[t];
    if (transition.outcome != outcome) continue;
    // The description only a probed transition prints.
    const std::string what = edge_of_[t] == 0 ? std::string()
                                              : path_[net] + " " + chart_.states[s].name + ":" + outcome +
                                                    " -> " + chart_.states[transition.target].name;
    ways.push_back(Enter(edge_of_[t], transition.target, what));
  }
  if (ways.empty()) {
    return {"printf(\"stuck: " + PrintfText(path_[s] + ":" + outcome) + "\\n\")",
            "goto " + stuck_label_[net]};
  }
  if (ways.size() == 1) return ways[0];
  // Two transitions for one outcome (LR405): SPIN may take either, as the finding says.
  return {Choice(ways)};
}

PromelaWriter::Statements PromelaWriter::ProbeCheck(int net) const {
  if (first_edge_[net] > last_edge_[net]) return {};
  return {Choice({{"probe >= " + std::to_string(first_edge_[net]) + " && probe <= " +
                   std::to_string(last_edge_[net]) + " -> goto " + probed_label_[net]},
                  {"else -> skip"}})};
}

void PromelaWriter::EmitNode(int s, int depth) {
  const StatechartState& state = chart_.states[s];
  Line(depth - 1, label_[s] + ":  /* " + std::string(Spelling(state.model->kind)) + " " +
                      state.model->qualified_name + " */");
  if (state.kind == StatechartState::Kind::kComposite) {
    EmitNet(s, depth + 1);
    return;
  }
  const std::vector<std::string> exits = Outcomes(s);
  if (exits.empty()) {
    Line(depth, "goto stuck;  /* an action without exits never finishes */");
    return;
  }
  // The printf is the trace of a simulation, and it is the statement that makes every cycle
  // of the process do something (SPIN rejects a loop of bare jumps).
  std::vector<Statements> branches;
  for (const std::string& exit : exits) {
    Statements branch = {"printf(\"" + PrintfText(path_[s] + ":" + exit) + "\\n\")"};
    for (std::string& statement : Leave(s, exit)) branch.push_back(std::move(statement));
    branches.push_back(std::move(branch));
  }
  Line(depth, Choice(branches) + ";");
}

void PromelaWriter::EmitNet(int net, int depth) {
  const StatechartState& state = chart_.states[net];
  if (state.initial < 0) {
    Line(depth, "goto stuck;  /* no start transition: the net cannot run */");
  } else {
    Emit(Enter(start_edge_[net], state.initial,
               path_[net] + " start -> " + chart_.states[state.initial].name),
         depth);
  }
  for (int child : state.children) {
    if (!IsFinal(child)) EmitNode(child, depth);
  }
  for (int child : state.children) {
    if (!IsFinal(child)) continue;
    const std::string& outcome = chart_.states[child].name;
    Line(depth - 1, label_[child] + ":  /* outcome " + outcome + " of " + path_[net] + " */");
    Line(depth, "printf(\"" + PrintfText(path_[net] + ":" + outcome) + "\\n\");");
    Emit(ProbeCheck(net), depth);
    if (net == 0) {
      Emit({"outcome = " + names_.Get(outcome), "goto finish"}, depth);
    } else {
      Emit(Leave(net, outcome), depth);
    }
  }
  // Where the net's unhandled outcomes go, and its probes when they reach an end of the net.
  if (HasUnhandledOutcome(net)) {
    Line(depth - 1, stuck_label_[net] + ":");
    Emit(ProbeCheck(net), depth);
    Emit({"goto stuck"}, depth);
  }
  if (first_edge_[net] <= last_edge_[net]) {
    Line(depth - 1, probed_label_[net] + ":");
    std::vector<Statements> branches;
    for (int edge = first_edge_[net]; edge <= last_edge_[net]; ++edge) {
      const std::string n = std::to_string(edge);
      branches.push_back({"probe == " + n + " -> printf(\"ends " + n + "\\n\")"});
    }
    Emit({Choice(branches), "goto finish"}, depth);
  }
}

std::string PromelaWriter::Document() {
  NameStates();
  NumberEdges();
  const StatechartState& root = chart_.states[0];
  std::string outcomes;
  for (int child : root.children) {
    if (IsFinal(child)) {
      outcomes += (outcomes.empty() ? "" : ", ") + names_.Get(chart_.states[child].name);
    }
  }
  const std::string kind(Spelling(model_.kind));
  out_ = "/* generated by lightrocks from " + model_.qualified_name + "; do not edit\n";
  out_ += " *\n";
  out_ += " * The statechart of " + kind + " " + model_.name +
          ": an action finishes with any of its exits, a node that is\n";
  out_ += " * a net with the outcome its net reaches. Check it with\n";
  out_ += " *   spin -o3 -a " + model_.name + ".pml && gcc -DSAFETY -o pan pan.c && ./pan -E\n";
  out_ += " * (-o3: no statement merging, so pan lists every statement it never executed) and\n";
  out_ += " * read that list (docs/codegen.md, Promela):\n";
  out_ += " *   printf(\"P:o\")           listed: net P can never finish with outcome o\n";
  out_ += " *   printf(\"stuck: P/n:o\")  NOT listed: node n can finish with o, which no\n";
  out_ += " *                           transition takes, and execution gets stuck\n";
  out_ +=
      " *   printf(\"ends N\")        listed while printf(\"live N\") is not: from the target\n";
  out_ += " *                           of transition N no outcome of its net can be reached\n";
  out_ += " * Without -E, pan reports the first stuck execution as an invalid end state. */\n\n";
  if (!outcomes.empty()) {
    out_ += "mtype = { " + outcomes + " };\n";
    out_ += "mtype outcome;  /* the outcome of " + model_.name + " once it has finished */\n";
  }
  out_ += "int probe;  /* 0, or the transition a livelock probe started at */\n\n";
  out_ += "active proctype " + process_ + "() {\n";
  Line(1, "/* " + kind + " " + model_.qualified_name + " */");
  EmitNet(0, 1);
  out_ += "stuck:  /* an unhandled outcome: an invalid end state for SPIN */\n";
  Line(1, "false;");
  out_ += "finish:\n";
  Line(1, "skip");
  out_ += "}\n";
  return out_;
}

class PromelaTarget final : public Generator {
 public:
  std::string_view name() const override { return "promela"; }
  std::string_view description() const override {
    return "Promela for the SPIN model checker: reachable outcomes, stuck executions and livelocks "
           "of each skill, task and process (one .pml each)";
  }
  std::vector<GeneratedFile> Generate(
      const Program& program, const std::vector<const ModelSymbol*>& models) const override {
    std::vector<GeneratedFile> files;
    for (const ModelSymbol* model : models) {
      if (model->kind != ast::ModelKind::kSkill && model->kind != ast::ModelKind::kTask &&
          model->kind != ast::ModelKind::kProcess) {
        continue;
      }
      files.push_back({QualifiedPath(*model, ".pml"), PromelaWriter(program, *model).Document()});
    }
    return files;
  }
};

}  // namespace

const Generator& PromelaGenerator() {
  static const PromelaTarget target;
  return target;
}

}  // namespace lr
