// C++20 of the requested models on the run-time system in runtime/lightrocks/runtime.h: an
// abstract interface per robot API interface (one pure virtual method per API method, SI
// doubles with the unit in the parameter name), a struct per action that checks its entry
// rules, makes its call and picks its outcome by its exits, and a struct per net that is a
// switch-based state machine with the parameter bindings of each transition. One header,
// `lightrocks_models.h`, in dependency order.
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

const std::set<std::string, std::less<>>& CppKeywords() {
  static const std::set<std::string, std::less<>> kWords = {
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break",
      "case", "catch", "char", "char8_t", "char16_t", "char32_t", "class", "compl", "concept",
      "const", "consteval", "constexpr", "constinit", "const_cast", "continue", "co_await",
      "co_return", "co_yield", "decltype", "default", "delete", "do", "double", "dynamic_cast",
      "else", "enum", "explicit", "export", "extern", "false", "float", "for", "friend", "goto",
      "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq",
      "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register",
      "reinterpret_cast", "requires", "return", "short", "signed", "sizeof", "static",
      "static_assert", "static_cast", "struct", "switch", "template", "this", "thread_local",
      "throw", "true", "try", "typedef", "typeid", "typename", "union", "unsigned", "using",
      "virtual", "void", "volatile", "wchar_t", "while", "xor", "xor_eq", "std", "lightrocks",
      "lightrocks_models", "lightrocks_robot_api", "Devices", "Forwarders", "Run", "RunModel", "at", "via",
      "outcome", "engine", "devices", "node", "robot_api_"};
  return kWords;
}

// One identifier part (package, model or interface name): keywords get `_`.
std::string Part(std::string_view name) {
  std::string id(name);
  if (CppKeywords().contains(id)) id += "_";
  return id;
}

std::string Qualified(std::string_view qualified) {
  std::string out = "::lightrocks_models";
  std::size_t begin = 0;
  while (begin <= qualified.size()) {
    const std::size_t dot = qualified.find('.', begin);
    out += "::" + Part(qualified.substr(begin, dot == std::string_view::npos ? std::string_view::npos : dot - begin));
    if (dot == std::string_view::npos) break;
    begin = dot + 1;
  }
  return out;
}

std::string Flat(std::string_view qualified) {
  std::string out(qualified);
  std::replace(out.begin(), out.end(), '.', '_');
  return Part(out);
}


std::string CppType(const Type& type) {
  switch (type.kind) {
    case Type::Kind::kVoid: return "void";
    case Type::Kind::kBoolean: return "bool";
    case Type::Kind::kInt: return "std::int64_t";
    case Type::Kind::kString: return "std::string";
    case Type::Kind::kPose: return "::lightrocks::Pose";
    case Type::Kind::kInterface:
      return type.is_robot_api() ? Qualified(type.interface->qualified_name) + "*" : "::lightrocks::Object";
    default: return "double";
  }
}



// The parameter list of a robot API method (`const ::lightrocks::Pose& target, double
// speed_m_per_s`) and its parameters' names, as the interface declares them and the forwarder
// of lightrocks_robot_api.h overrides them.
struct MethodParams {
  std::string list;
  std::vector<std::string> names;
  std::vector<Type> types;
};

MethodParams ParamsOf(const ast::Method& method, const MethodSignature& signature) {
  MethodParams out;
  NameScope params(CppKeywords());
  for (std::size_t p = 0; p < method.params.size() && p < signature.params.size(); ++p) {
    const Type& type = signature.params[p];
    const std::string cpp = CppType(type);
    const bool by_reference = type.kind == Type::Kind::kString || type.kind == Type::Kind::kPose ||
                              (type.kind == Type::Kind::kInterface && !type.is_robot_api());
    out.names.push_back(params.Get(method.params[p].name.name + UnitSuffix(type)));
    out.types.push_back(type);
    out.list += (p ? ", " : "") + (by_reference ? "const " + cpp + "&" : cpp) + " " + out.names.back();
  }
  return out;
}

// How a forwarder passes an argument to `RobotApi::Call` and converts its result back.
std::string ToValue(const Type& type, const std::string& name) {
  if (type.kind == Type::Kind::kInterface && type.is_robot_api()) return "::lightrocks::Value{}";
  return "::lightrocks::Value::Of(" + name + ")";
}

std::string FromValue(const Type& type) {
  switch (type.kind) {
    case Type::Kind::kBoolean: return ".AsBoolean()";
    case Type::Kind::kInt: return ".AsInteger()";
    case Type::Kind::kString: return ".AsString()";
    case Type::Kind::kPose: return ".AsPose()";
    case Type::Kind::kInterface: return type.is_robot_api() ? "" : ".AsObject()";
    default: return ".AsNumber()";
  }
}

// lightrocks_robot_api.h: every interface implemented by forwarding its calls, with their
// arguments as values, to one ::lightrocks::RobotApi; `Forwarders` owns one of each and gives the
// Devices that point at them. A forwarder overrides its interface's methods and its bases'.
std::string Forwarders(const Program& program, const std::vector<const InterfaceSymbol*>& interfaces) {
  std::string out =
      "// generated by lightrocks; do not edit\n#pragma once\n\n#include <cstdint>\n#include <string>\n"
      "#include <vector>\n\n#include <lightrocks/runtime.h>\n\n#include \"lightrocks_models.h\"\n\n";
  for (const InterfaceSymbol* interface : interfaces) {
    const std::string q = Qualified(interface->qualified_name);  // ::lightrocks_models::a::B
    const std::size_t last = q.rfind("::");
    const std::string leaf = q.substr(last + 2);
    out += "namespace lightrocks_robot_api" + q.substr(std::string("::lightrocks_models").size(), last - std::string("::lightrocks_models").size()) +
           " {\nstruct " + leaf + " final : " + q + " {\n  explicit " + leaf +
           "(::lightrocks::RobotApi& api) : robot_api_(api) {}\n";
    // The methods of the interface and of all its bases, each once.
    std::vector<const InterfaceSymbol*> chain;
    std::set<const InterfaceSymbol*> seen;
    std::function<void(const InterfaceSymbol*)> collect = [&](const InterfaceSymbol* i) {
      if (i == nullptr || !seen.insert(i).second) return;
      chain.push_back(i);
      for (const InterfaceSymbol* base : program.BasesOf(i)) collect(base);
    };
    collect(interface);
    for (const InterfaceSymbol* declaring : chain) {
      for (const ast::Method& method : declaring->decl->methods) {
        const MethodSignature* signature = program.FindSignature(&method);
        if (signature == nullptr) continue;
        const MethodParams params = ParamsOf(method, *signature);
        std::string arguments;
        for (std::size_t p = 0; p < params.names.size(); ++p) {
          arguments += (p ? ", " : "") + ToValue(params.types[p], params.names[p]);
        }
        const std::string call = "robot_api_.Call(" + StringLiteral(interface->qualified_name) + ", " +
                                 StringLiteral(method.name.name) + ", {" + arguments + "})";
        out += "  " + CppType(signature->result) + " " + Part(method.name.name) + "(" + params.list + ") override {\n";
        if (signature->result.kind == Type::Kind::kVoid) {
          out += "    " + call + ";\n";
        } else if (signature->result.kind == Type::Kind::kInterface && signature->result.is_robot_api()) {
          out += "    " + call + ";\n    return nullptr;\n";
        } else {
          out += "    return " + call + FromValue(signature->result) + ";\n";
        }
        out += "  }\n";
      }
    }
    out += "\n private:\n  ::lightrocks::RobotApi& robot_api_;\n};\n}  // namespace\n\n";
  }
  out += "namespace lightrocks_robot_api {\n\n/// One forwarder per robot API interface, all to `api`.\nstruct Forwarders {\n"
         "  explicit Forwarders(::lightrocks::RobotApi& api)";
  for (std::size_t i = 0; i < interfaces.size(); ++i) {
    out += std::string(i ? ", " : " : ") + Flat(interfaces[i]->qualified_name) + "(api)";
  }
  out += " {\n    static_cast<void>(api);\n  }\n  ::lightrocks_models::Devices devices() {\n    ::lightrocks_models::Devices bound;\n";
  for (const InterfaceSymbol* interface : interfaces) {
    out += "    bound." + Flat(interface->qualified_name) + " = &" + Flat(interface->qualified_name) + ";\n";
  }
  out += "    return bound;\n  }\n";
  for (const InterfaceSymbol* interface : interfaces) {
    const std::string q = Qualified(interface->qualified_name);
    out += "  ::lightrocks_robot_api" + q.substr(std::string("::lightrocks_models").size()) + " " +
           Flat(interface->qualified_name) + ";\n";
  }
  out += "};\n\n}  // namespace lightrocks_robot_api\n";
  return out;
}

class CppTarget final : public Generator {
 public:
  std::string_view name() const override { return "cpp"; }
  std::string_view description() const override {
    return "C++20 on runtime/lightrocks/runtime.h: robot API interfaces, actions, nets as state "
           "machines (one header, lightrocks_models.h)";
  }
  std::vector<GeneratedFile> Generate(const Program& program,
                                      const std::vector<const ModelSymbol*>& models) const override;

 private:
  using Scope = ExprScope;
  static std::string Expr(const ast::Expr& expr, const Scope& scope);
  static std::string NetBody(const Program& program, const ModelSymbol& model, const Scope& scope);
};

std::string CppTarget::Expr(const ast::Expr& expr, const Scope& scope) {
  static const ExprSpelling kSpelling{
      [](std::int64_t value) { return "std::int64_t{" + std::to_string(value) + "}"; },
      [](const std::string& value) { return "std::string(" + StringLiteral(value) + ")"; },
      [](const std::string& name) { return "::lightrocks::Pose{" + StringLiteral(name) + "}"; },
      [](const std::string& receiver, const std::string& method) { return "(" + receiver + ")->" + Part(method); }};
  return WriteExpr(expr, scope, kSpelling);
}

// The body of a net's `Run` (codegen/net_plan.h) in C++.
std::string CppTarget::NetBody(const Program& program, const ModelSymbol& model, const Scope& scope) {
  NetSpelling spelling;
  spelling.at_once_prologue = "    static_cast<void>(engine);\n    static_cast<void>(devices);\n";
  spelling.after_locals = "    static_cast<void>(via);\n";
  spelling.loop_head = "    for (;;) {\n      std::string_view outcome;\n";
  spelling.declare_node = [](const ModelSymbol& node) { return Qualified(node.qualified_name) + " node;"; };
  spelling.run_node = [](const std::string& name) {
    return "          outcome = engine.Run(" + name + ", [&] { return node.Run(engine, devices); });\n";
  };
  spelling.outcome_is = [](const std::string& literal) { return "outcome == " + literal; };
  spelling.stop = [](const std::string& literal) { return "throw ::lightrocks::Stopped(" + literal + ")"; };
  spelling.unhandled = [](const std::string& net) {
    return "throw ::lightrocks::Stopped(\"unhandled outcome `\" + std::string(outcome) + " +
           StringLiteral("` in " + net) + ");";
  };
  spelling.device = [](const std::string& qualified) { return Flat(qualified); };
  spelling.value = [&](const ast::Expr& expr) { return Expr(expr, scope); };
  spelling.string = [](const std::string& text) { return StringLiteral(text); };
  spelling.keywords = &CppKeywords();
  return WriteNetBody(program, model, *scope.members, spelling);
}

std::vector<GeneratedFile> CppTarget::Generate(const Program& program,
                                               const std::vector<const ModelSymbol*>& requested) const {
  // Everything the requested models use, in layer order: diagrams, actions, skills, tasks,
  // processes; within a layer by qualified name.
  std::vector<const ModelSymbol*> models = ModelsUsedBy(program, requested);
  auto layer = [](const ModelSymbol* m) {
    switch (m->kind) {
      case ast::ModelKind::kAction: return 1;
      case ast::ModelKind::kSkill: return 2;
      case ast::ModelKind::kTask: return 3;
      case ast::ModelKind::kProcess: return 4;
      default: return 9;
    }
  };
  std::sort(models.begin(), models.end(), [&](const ModelSymbol* a, const ModelSymbol* b) {
    return std::make_pair(layer(a), a->qualified_name) < std::make_pair(layer(b), b->qualified_name);
  });
  std::string out = "// generated by lightrocks; do not edit\n#pragma once\n\n#include <cstdint>\n"
                    "#include <optional>\n#include <string>\n#include <string_view>\n\n#include <lightrocks/runtime.h>\n\n";
  // Robot API interfaces used by the actions, bases first.
  std::vector<const InterfaceSymbol*> interfaces;
  std::set<const InterfaceSymbol*> seen;
  std::function<void(const InterfaceSymbol*)> use = [&](const InterfaceSymbol* interface) {
    if (interface == nullptr || !seen.insert(interface).second) return;
    auto& bases = program.BasesOf(interface);
    for (const InterfaceSymbol* base : bases) use(base);
    interfaces.push_back(interface);
  };
  for (const ModelSymbol* model : models) {
    for (const ParamInfo& param : program.info(model).params) {
      if (param.type.is_robot_api()) use(param.type.interface);
    }
    for (const CallSite& call : program.info(model).execution_calls) use(call.robot_api ? call.interface : nullptr);
    for (const CallSite& call : program.info(model).rule_calls) use(call.robot_api ? call.interface : nullptr);
  }
  auto open = [&](std::string_view qualified) {
    // `namespace lightrocks_models::a::b {` for the package of `qualified`.
    const std::string q = Qualified(qualified);
    const std::size_t last = q.rfind("::");
    return "namespace " + q.substr(2, last - 2) + " {\n";
  };
  auto leaf = [](std::string_view qualified) {
    return Part(qualified.substr(qualified.rfind('.') + 1));
  };
  for (const InterfaceSymbol* interface : interfaces) {
    out += open(interface->qualified_name);
    out += "struct " + leaf(interface->qualified_name);
    const auto& bases = program.BasesOf(interface);
    for (std::size_t b = 0; b < bases.size(); ++b) {
      out += std::string(b ? ", " : " : ") + "virtual public " + Qualified(bases[b]->qualified_name);
    }
    out += " {\n  virtual ~" + leaf(interface->qualified_name) + "() = default;\n";
    for (const ast::Method& method : interface->decl->methods) {
      const MethodSignature* signature = program.FindSignature(&method);
      if (signature == nullptr) continue;
      out += "  virtual " + CppType(signature->result) + " " + Part(method.name.name) + "(" +
             ParamsOf(method, *signature).list + ") = 0;\n";
    }
    out += "};\n}  // namespace\n\n";
  }
  out += "namespace lightrocks_models {\n\n/// The devices the workcell binds the robot API interfaces to.\nstruct Devices {\n";
  for (const InterfaceSymbol* interface : interfaces) {
    out += "  " + Qualified(interface->qualified_name) + "* " + Flat(interface->qualified_name) + " = nullptr;\n";
  }
  out += "};\n\n}  // namespace lightrocks_models\n\n";

  for (const ModelSymbol* model : models) {
    if (model->kind == ast::ModelKind::kClassDiagram || model->kind == ast::ModelKind::kWorkcell) continue;
    const ModelInfo& info = program.info(model);
    NameScope names(CppKeywords());
    std::map<std::string, std::string> members;
    for (const ParamInfo& param : info.params) members[param.decl->name.name] = names.Get(param.decl->name.name);
    const Scope scope{&info, &members};
    out += open(model->qualified_name);
    out += "struct " + leaf(model->qualified_name) + " {\n";
    for (const ParamInfo& param : info.params) {
      out += "  " + CppType(param.type) + " " + members[param.decl->name.name];
      if (param.decl->default_value) {
        out += " = " + Expr(*param.decl->default_value, scope);
      } else if (param.type.kind == Type::Kind::kInterface && param.type.is_robot_api()) {
        out += " = nullptr";
      } else {
        out += "{}";
      }
      out += ";" + (UnitSuffix(param.type).empty() ? std::string() : "  // " + DimensionString(param.type.dimension)) + "\n";
    }
    out += "\n  std::string_view Run(::lightrocks::Engine& engine, const ::lightrocks_models::Devices& devices) const {\n";
    if (const auto* action = std::get_if<ast::Action>(&model->file->model)) {
      out += "    static_cast<void>(devices);\n";
      for (const ast::EntryRule& entry : action->entries) {
        out += "    if (!(" + Expr(*entry.condition, scope) + ")) throw ::lightrocks::Stopped(" +
               StringLiteral("precondition failed in " + model->name) + ");\n";
      }
      out += "    engine.Executing();\n";
      for (const ast::Statement& statement : action->execution) {
        out += "    " + Expr(*statement.expr, scope) + ";\n";
      }
      out += "    engine.Deciding();\n";
      for (const ast::ExitRule& exit : action->exits) {
        out += "    if (" + Expr(*exit.condition, scope) + ") return " + StringLiteral(exit.outcome.name) + ";\n";
      }
      out += "    throw ::lightrocks::Stopped(" + StringLiteral("no exit condition held in " + model->name) + ");\n";
    } else {
      out += NetBody(program, *model, scope);
    }
    out += "  }\n};\n}  // namespace\n\n";
  }
  // Entry points by name, for a run-time system that is told which model to run.
  out += "namespace lightrocks_models {\n\n/// Runs the generated model `qualified_name` as the root instance with its defaults; its robot\n"
         "/// API parameters are bound to `devices`. Empty when no such model was generated.\n"
         "inline std::optional<std::string_view> RunModel(std::string_view qualified_name, ::lightrocks::Engine& engine,\n"
         "                                                const Devices& devices) {\n";
  for (const ModelSymbol* model : models) {
    const bool net = model->kind == ast::ModelKind::kSkill || model->kind == ast::ModelKind::kTask ||
                     model->kind == ast::ModelKind::kProcess;
    if (!net || std::find(requested.begin(), requested.end(), model) == requested.end()) continue;
    out += "  if (qualified_name == " + StringLiteral(model->qualified_name) + ") {\n    " +
           Qualified(model->qualified_name) + " root;\n";
    NameScope names(CppKeywords());
    for (const ParamInfo& param : program.info(model).params) {
      const std::string member = names.Get(param.decl->name.name);
      if (param.type.is_robot_api()) {
        out += "    root." + member + " = devices." + Flat(param.type.interface->qualified_name) + ";\n";
      }
    }
    out += "    return root.Run(engine, devices);\n  }\n";
  }
  out += "  static_cast<void>(engine);\n  static_cast<void>(devices);\n  return std::nullopt;\n}\n\n}  // namespace lightrocks_models\n";
  return {{"lightrocks_models.h", out}, {"lightrocks_robot_api.h", Forwarders(program, interfaces)}};
}

}  // namespace

const Generator& CppGenerator() {
  static const CppTarget target;
  return target;
}

}  // namespace lr
