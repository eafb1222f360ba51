// Compact Java for memory-restricted robots (leJOS-style, the NXT case study): one class per
// action and per net in package `lightrocks.models`, an interface per robot API interface, and
// a small run-time (Pose, WorkObject, Stopped, Tracer, Engine, Devices). No reflection and no
// collections: the engine's chain is a fixed array, nets are `switch` state machines.
#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <set>

#include "codegen/expression_writer.h"
#include "codegen/generator.h"
#include "codegen/literals.h"
#include "codegen/names.h"
#include "codegen/net_plan.h"
#include "codegen/targets.h"

namespace lr {
namespace {

const std::set<std::string, std::less<>>& JavaKeywords() {
  static const std::set<std::string, std::less<>> kWords = {
      "abstract", "assert", "boolean", "break", "byte", "case", "catch", "char", "class", "const",
      "continue", "default", "do", "double", "else", "enum", "extends", "final", "finally",
      "float", "for", "goto", "if", "implements", "import", "instanceof", "int", "interface",
      "long", "native", "new", "package", "private", "protected", "public", "return", "short",
      "static", "strictfp", "super", "switch", "synchronized", "this", "throw", "throws",
      "transient", "try", "void", "volatile", "while", "true", "false", "null", "var", "record",
      "yield", "Pose", "WorkObject", "Stopped", "Tracer", "Engine", "Devices", "run", "at", "via",
      "outcome", "engine", "devices", "node", "String", "Object"};
  return kWords;
}

std::string Flat(std::string_view qualified) {
  std::string out(qualified);
  std::replace(out.begin(), out.end(), '.', '_');
  if (JavaKeywords().contains(out)) out += "_";
  return out;
}

std::string JavaType(const Type& type) {
  switch (type.kind) {
    case Type::Kind::kVoid: return "void";
    case Type::Kind::kBoolean: return "boolean";
    case Type::Kind::kInt: return "long";
    case Type::Kind::kString: return "String";
    case Type::Kind::kPose: return "Pose";
    case Type::Kind::kInterface: return type.is_robot_api() ? Flat(type.interface->qualified_name) : "WorkObject";
    default: return "double";
  }
}




using Scope = ExprScope;

std::string Expr(const ast::Expr& expr, const Scope& scope) {
  static const ExprSpelling kSpelling{
      [](std::int64_t value) { return std::to_string(value) + "L"; },
      [](const std::string& value) { return StringLiteral(value); },
      [](const std::string& name) { return "new Pose(" + StringLiteral(name) + ")"; },
      [](const std::string& receiver, const std::string& method) {
        return receiver + "." + (JavaKeywords().contains(method) ? method + "_" : method);
      }};
  return WriteExpr(expr, scope, kSpelling);
}

constexpr const char* kRuntime = R"(package lightrocks.models;

/** The run-time system of the generated classes: the active chain, and the tracing hook. */
public final class Engine {
  private final String[] chain = new String[64];
  private int depth = 0;
  private final Tracer tracer;
  private long steps = 0;
  private final long maxSteps;

  public Engine(Tracer tracer, long maxSteps) {
    this.tracer = tracer;
    this.maxSteps = maxSteps;
  }

  public void enter(String name) {
    if (++steps > maxSteps || depth == chain.length) throw new Stopped("step or depth limit reached");
    chain[depth++] = name;
    if (tracer != null) tracer.started(chain, depth);
  }

  public String leave(String outcome) {
    if (tracer != null) tracer.finished(chain, depth, outcome);
    --depth;
    return outcome;
  }
}
)";

// The body of a net's `run` (codegen/net_plan.h) in Java.
std::string NetBody(const Program& program, const ModelSymbol& model, const Scope& scope) {
  NetSpelling spelling;
  spelling.loop_head = "    while (true) {\n      String outcome;\n";
  spelling.declare_node = [](const ModelSymbol& node) {
    return Flat(node.qualified_name) + " node = new " + Flat(node.qualified_name) + "();";
  };
  spelling.run_node = [](const std::string& name) {
    return "          engine.enter(" + name + ");\n          outcome = engine.leave(node.run(engine, devices));\n";
  };
  spelling.outcome_is = [](const std::string& literal) { return "outcome.equals(" + literal + ")"; };
  spelling.stop = [](const std::string& literal) { return "throw new Stopped(" + literal + ")"; };
  spelling.unhandled = [](const std::string& net) {
    return "throw new Stopped(\"unhandled outcome \" + outcome + " + StringLiteral(" in " + net) + ");";
  };
  spelling.device = [](const std::string& qualified) { return Flat(qualified); };
  spelling.value = [&](const ast::Expr& expr) { return Expr(expr, scope); };
  spelling.string = [](const std::string& text) { return StringLiteral(text); };
  spelling.keywords = &JavaKeywords();
  return WriteNetBody(program, model, *scope.members, spelling);
}

class JavaTarget final : public Generator {
 public:
  std::string_view name() const override { return "java"; }
  std::string_view description() const override {
    return "compact Java (leJOS-style): a class per action and net, interfaces for the robot API";
  }
  std::vector<GeneratedFile> Generate(const Program& program,
                                      const std::vector<const ModelSymbol*>& requested) const override;
};

std::vector<GeneratedFile> JavaTarget::Generate(const Program& program,
                                                const std::vector<const ModelSymbol*>& requested) const {
  const std::vector<const ModelSymbol*> models = ModelsUsedBy(program, requested);
  const std::string dir = "lightrocks/models/";
  const std::string header = "// generated by lightrocks; do not edit\n";
  std::vector<GeneratedFile> files;
  files.push_back({dir + "Engine.java", header + kRuntime});
  files.push_back({dir + "Pose.java", header + "package lightrocks.models;\n\n/** A taught pose, by name. */\npublic final class Pose {\n  public final String name;\n\n  public Pose(String name) {\n    this.name = name;\n  }\n}\n"});
  files.push_back({dir + "WorkObject.java", header + "package lightrocks.models;\n\n/** A domain object as the robot API knows it. */\npublic final class WorkObject {\n  public final String id;\n\n  public WorkObject(String id) {\n    this.id = id;\n  }\n}\n"});
  files.push_back({dir + "Stopped.java", header + "package lightrocks.models;\n\n/** The run-time system stops. */\npublic final class Stopped extends RuntimeException {\n  private static final long serialVersionUID = 1L;\n\n  public Stopped(String message) {\n    super(message);\n  }\n}\n"});
  files.push_back({dir + "Tracer.java", header + "package lightrocks.models;\n\n/** Told when an instance starts and finishes. */\npublic interface Tracer {\n  void started(String[] chain, int depth);\n\n  void finished(String[] chain, int depth, String outcome);\n}\n"});
  // Robot API interfaces the models use, and the devices that bind them.
  std::set<const InterfaceSymbol*> interfaces;
  std::function<void(const InterfaceSymbol*)> use = [&](const InterfaceSymbol* interface) {
    if (interface == nullptr || !interfaces.insert(interface).second) return;
    for (const InterfaceSymbol* base : program.BasesOf(interface)) use(base);
  };
  for (const ModelSymbol* model : models) {
    for (const ParamInfo& param : program.info(model).params) {
      if (param.type.is_robot_api()) use(param.type.interface);
    }
  }
  std::vector<const InterfaceSymbol*> sorted(interfaces.begin(), interfaces.end());
  std::sort(sorted.begin(), sorted.end(), [](const InterfaceSymbol* a, const InterfaceSymbol* b) {
    return a->qualified_name < b->qualified_name;
  });
  std::string devices = header + "package lightrocks.models;\n\n/** The devices the workcell binds the robot API to. */\npublic final class Devices {\n";
  for (const InterfaceSymbol* interface : sorted) {
    const std::string name = Flat(interface->qualified_name);
    devices += "  public " + name + " " + name + ";\n";
    std::string text = header + "package lightrocks.models;\n\n/** Robot API " + interface->qualified_name + ". */\npublic interface " + name;
    const auto& bases = program.BasesOf(interface);
    for (std::size_t b = 0; b < bases.size(); ++b) text += (b ? ", " : " extends ") + Flat(bases[b]->qualified_name);
    text += " {\n";
    for (const ast::Method& method : interface->decl->methods) {
      const MethodSignature* signature = program.FindSignature(&method);
      if (signature == nullptr) continue;
      std::string method_name = method.name.name;
      if (JavaKeywords().contains(method_name)) method_name += "_";
      text += "  " + JavaType(signature->result) + " " + method_name + "(";
      NameScope params(JavaKeywords());
      for (std::size_t p = 0; p < method.params.size() && p < signature->params.size(); ++p) {
        text += (p ? ", " : "") + JavaType(signature->params[p]) + " " +
                params.Get(method.params[p].name.name + UnitSuffix(signature->params[p]));
      }
      text += ");\n";
    }
    files.push_back({dir + name + ".java", text + "}\n"});
  }
  files.push_back({dir + "Devices.java", devices + "}\n"});

  for (const ModelSymbol* model : models) {
    if (model->kind == ast::ModelKind::kClassDiagram || model->kind == ast::ModelKind::kWorkcell) continue;
    const ModelInfo& info = program.info(model);
    NameScope names(JavaKeywords());
    std::map<std::string, std::string> members;
    for (const ParamInfo& param : info.params) members[param.decl->name.name] = names.Get(param.decl->name.name);
    const Scope scope{&info, &members};
    const std::string cls = Flat(model->qualified_name);
    std::string out = header + "package lightrocks.models;\n\n/** " + std::string(Spelling(model->kind)) + " " +
                      model->qualified_name + ". */\npublic final class " + cls + " {\n";
    for (const ParamInfo& param : info.params) {
      out += "  public " + JavaType(param.type) + " " + members[param.decl->name.name];
      if (param.decl->default_value) out += " = " + Expr(*param.decl->default_value, scope);
      out += ";\n";
    }
    out += "\n  public String run(Engine engine, Devices devices) {\n";
    if (const auto* action = std::get_if<ast::Action>(&model->file->model)) {
      for (const ast::EntryRule& entry : action->entries) {
        out += "    if (!(" + Expr(*entry.condition, scope) + ")) throw new Stopped(" +
               StringLiteral("precondition failed in " + model->name) + ");\n";
      }
      for (const ast::Statement& statement : action->execution) out += "    " + Expr(*statement.expr, scope) + ";\n";
      for (const ast::ExitRule& exit : action->exits) {
        out += "    if (" + Expr(*exit.condition, scope) + ") return " + StringLiteral(exit.outcome.name) + ";\n";
      }
      out += "    throw new Stopped(" + StringLiteral("no exit condition held in " + model->name) + ");\n";
    } else {
      out += NetBody(program, *model, scope);
    }
    out += "  }\n}\n";
    files.push_back({dir + cls + ".java", out});
  }
  return files;
}

}  // namespace

const Generator& JavaGenerator() {
  static const JavaTarget target;
  return target;
}

}  // namespace lr
