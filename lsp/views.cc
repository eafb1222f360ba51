// The editor's other views of a model: the net under the cursor as an SVG diagram (the seed's
// graphical view), the simulation of a net step by step (its execution view), and "verify this
// process" (`workspace/executeCommand` `lightrocks.verify`) in the configured workcell.
#include <cmath>
#include <filesystem>

#include "lsp/features.h"
#include "lsp/server.h"
#include "pipeline/kinematic.h"
#include "pipeline/report_gather.h"
#include "reports/html/net_diagram.h"
#include "reports/location.h"

namespace lr::lsp {
namespace {

// The model of the document params.textDocument names, in the snapshot.
const ModelSymbol* ModelOfDocument(const RequestContext& context, const Json& params) {
  if (context.snapshot == nullptr) return nullptr;
  const LoadedFile* file = context.snapshot->FileAt(context.PathOf(params.value("textDocument", Json::object())));
  if (file == nullptr) return nullptr;
  const auto index = static_cast<std::size_t>(file - context.snapshot->run->models.files.data());
  return context.snapshot->run->symbols->ModelOfFile(index);
}

bool IsNet(const ModelSymbol* model) {
  return model != nullptr && (model->kind == ast::ModelKind::kSkill || model->kind == ast::ModelKind::kTask ||
                              model->kind == ast::ModelKind::kProcess);
}

Json NetDiagram(RequestContext& context, const Json& params) {
  const ModelSymbol* model = ModelOfDocument(context, params);
  if (!IsNet(model)) return nullptr;
  const CheckRun& run = *context.snapshot->run;
  // Drill-down links point into a report's other diagrams; here there is one net.
  std::map<const ModelSymbol*, int> net_index{{model, 0}};
  std::map<const ModelSymbol*, int> action_index;
  std::vector<report::EdgeSpan> edge_spans;
  std::vector<html::NetGraph> graphs{report::NetGraphOf(run, *model, net_index, action_index, edge_spans)};
  const std::vector<const ModelSymbol*> nets{model};
  const std::vector<std::vector<report::EdgeSpan>> spans{edge_spans};
  int finding = 0;
  for (const Diagnostic& d : run.diagnostics) {
    if (d.span.valid() && d.span.file == model->file->file) {
      html::Finding out = report::FindingOf(d, run.models.sources);
      report::AttachFinding(nets, spans, graphs, d, finding++, out);
    }
  }
  return {{"model", model->qualified_name},
          {"kind", std::string(ast::Spelling(model->kind))},
          {"svg", html::NetSvg(graphs.front(), 0, "lsp")}};
}

// What a kinematic request needs, copied out of the context: it runs on a thread of its own.
struct KinematicRequest {
  KinematicOptions options;
  SourceOverlays overlays;
  std::string path;
  PositionEncoding encoding;
};

KinematicRequest KinematicRequestFor(const RequestContext& context, const std::string& path) {
  if (context.workspace.workcell().empty()) {
    throw RequestError(error_code::kInvalidRequest,
                       "no workcell is configured (initializationOptions.workcell, the setting "
                       "`lightrocks.workcell`)");
  }
  KinematicRequest request;
  request.path = path;
  request.encoding = context.encoding;
  for (const auto& [document_path, document] : context.documents) {
    request.overlays.Set(document_path, document.text);
  }
  request.options.check.roots = context.workspace.roots();
  request.options.check.paths = {path};
  request.options.check.workcell = context.workspace.workcell();
  request.options.check.severity = context.workspace.config().severity;
  request.options.check.exclude = context.workspace.config().exclude;
  request.options.verify.model_roots = context.workspace.roots();
  request.options.verify.model_roots.push_back(std::filesystem::path(path).parent_path().string());
  return request;
}

Json FindingJson(const Diagnostic& d, const SourceManager& sources, PositionEncoding encoding) {
  Json finding{{"code", std::string(Info(d.code).name)},
               {"severity", std::string(SeverityName(d.severity))},
               {"message", d.message}};
  if (d.span.valid()) {
    const SourceFile& file = sources.file(d.span.file);
    LineIndex lines(file.text());
    finding["uri"] = UriFromPath(SourceOverlays::Key(file.path()));
    finding["range"] = lines.Range(d.span.begin, d.span.end, encoding);
  }
  return finding;
}

// The action a trace step ran: the chain of instance names followed from the root's nodes.
const ModelSymbol* ActionOfStep(const CheckRun& run, const std::string& root_name, const TraceStep& step) {
  const ModelSymbol* model = nullptr;
  for (const ModelSymbol& candidate : run.symbols->models()) {
    if (candidate.name == root_name && run.models.files[candidate.file_index].requested) model = &candidate;
  }
  // The chain starts with the root itself.
  for (std::size_t k = step.chain.empty() || step.chain[0] != root_name ? 0 : 1; k < step.chain.size(); ++k) {
    const std::string& instance = step.chain[k];
    if (model == nullptr) return nullptr;
    const auto* net = std::get_if<ast::Net>(&model->file->model);
    if (net == nullptr) return nullptr;
    const ModelSymbol* next = nullptr;
    for (std::size_t i = 0; i < net->nodes.size(); ++i) {
      if (net->nodes[i].name.name == instance) next = run.program->info(model).node_models[i];
    }
    model = next;
  }
  return model != nullptr && model->kind == ast::ModelKind::kAction ? model : nullptr;
}

Json SimulationTrace(RequestContext& context, const Json& params) {
  const std::string path = context.PathOf(params.value("textDocument", Json::object()));
  const ModelSymbol* model = ModelOfDocument(context, params);
  if (context.snapshot != nullptr && !IsNet(model)) return nullptr;
  auto request = std::make_shared<KinematicRequest>(KinematicRequestFor(context, path));
  request->options.sim.mode = SimOptions::Mode::kFirst;
  request->options.check.overlays = &request->overlays;
  context.AnswerLater([request]() -> Json {
    KinematicResult k = RunSimulation(request->options, request->path);
    if (!k.ok()) throw RequestError(error_code::kInvalidRequest, k.problem_message);
    const SimulationReport& report = k.simulations.front();
    Json steps = Json::array();
    // A step points at its action's declaration: the trace names instances, not spans.
    for (std::size_t i = 0; i < report.trace.size(); ++i) {
      const TraceStep& step = report.trace[i];
      std::string label;
      for (const std::string& part : step.chain) label += (label.empty() ? "" : "/") + part;
      label += ":" + step.outcome;
      Json location = nullptr;
      // The step names its action by its simple name; the instance chain fixes which one.
      const ModelSymbol* action = ActionOfStep(*k.run, report.root, step);
      if (action != nullptr && action->file->model_name() != nullptr) {
        const Span span = action->file->model_name()->span;
        const SourceFile& file = k.run->models.sources.file(span.file);
        location = {{"uri", UriFromPath(SourceOverlays::Key(file.path()))},
                    {"range", LineIndex(file.text()).Range(span.begin, span.end, request->encoding)}};
      }
      Json joints = Json::array();
      for (double q : step.q) joints.push_back(q);
      steps.push_back({{"index", i},
                       {"time", step.time},
                       {"kind", step.kind},
                       {"label", label},
                       {"call", step.call},
                       {"held", step.held},
                       {"note", step.note},
                       {"joints", step.joints_known ? joints : Json()},
                       {"location", location}});
    }
    Json findings = Json::array();
    for (const Diagnostic& d : k.run->diagnostics) {
      findings.push_back(FindingJson(d, k.run->models.sources, request->encoding));
    }
    return {{"model", report.root}, {"steps", steps}, {"findings", findings},
            {"joint_names", k.cell ? Json(k.cell->joint_names()) : Json::array()}};
  });
  return nullptr;
}

Json ExecuteCommand(RequestContext& context, const Json& params) {
  const std::string command = params.value("command", "");
  if (command != "lightrocks.verify") {
    throw RequestError(error_code::kInvalidParams, "no command `" + command + "`");
  }
  const Json arguments = params.value("arguments", Json::array());
  if (!arguments.is_array() || arguments.empty() || !arguments[0].is_string()) {
    throw RequestError(error_code::kInvalidParams, "`lightrocks.verify` takes the document's URI");
  }
  const std::string path = context.PathOf(Json{{"uri", arguments[0]}});
  auto request = std::make_shared<KinematicRequest>(KinematicRequestFor(context, path));
  request->options.check.overlays = &request->overlays;
  Server* server = context.server;
  context.AnswerLater([request, server]() -> Json {
    KinematicResult k = RunVerification(request->options);
    server->PublishVerification(
        DiagnosticsByFile(k.run->diagnostics, k.run->models.sources, request->encoding, ""));
    if (!k.ok() && k.problem != KinematicProblem::kWorkcellBroken) {
      throw RequestError(error_code::kInvalidRequest, k.problem_message);
    }
    Json findings = Json::array();
    std::size_t errors = 0, warnings = 0;
    for (const Diagnostic& d : k.run->diagnostics) {
      errors += d.severity == Severity::kError ? 1 : 0;
      warnings += d.severity == Severity::kWarning ? 1 : 0;
      findings.push_back(FindingJson(d, k.run->models.sources, request->encoding));
    }
    std::size_t motions_ok = 0;
    for (const MotionRow& row : k.report.motions) motions_ok += row.verdict == MotionVerdict::kOk ? 1 : 0;
    const std::string summary =
        std::to_string(k.report.poses.size()) + " taught poses, " +
        std::to_string(k.report.motions.size()) + " motions (" + std::to_string(motions_ok) +
        " ok) on " + std::to_string(k.simulations.size()) +
        (k.simulations.size() == 1 ? " simulated model: " : " simulated models: ") +
        std::to_string(errors) + " errors, " + std::to_string(warnings) + " warnings";
    return {{"summary", summary}, {"findings", findings}};
  });
  return nullptr;
}

}  // namespace

void RegisterViews(FeatureTable& table) {
  table.requests["lightrocks/netDiagram"] = NetDiagram;
  table.requests["lightrocks/simulationTrace"] = SimulationTrace;
  table.requests["workspace/executeCommand"] = ExecuteCommand;
  table.capabilities["executeCommandProvider"] = {{"commands", Json::array({"lightrocks.verify"})}};
  table.capabilities["experimental"] = {
      {"lightrocks", {{"netDiagram", true}, {"simulationTrace", true}}}};
}

}  // namespace lr::lsp
