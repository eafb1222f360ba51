// The resolve driver: builds the scopes, then runs the passes in dependency order so that every
// pass sees finished results of the ones before (interfaces before signatures before bodies).
#include "analysis/resolve.h"

#include <algorithm>

#include "analysis/internal/resolve_context.h"

namespace lr {
namespace internal {

Type ResolveContext::ResolveType(const ast::TypeRef& type, FileScope& scope) {
  using K = Type::Kind;
  switch (type.primitive) {
    case ast::PrimitiveType::kVoid: return Type::Of(K::kVoid);
    case ast::PrimitiveType::kBoolean: return Type::Of(K::kBoolean);
    case ast::PrimitiveType::kInt: return Type::Of(K::kInt);
    case ast::PrimitiveType::kDouble: return Type::Of(K::kDouble);
    case ast::PrimitiveType::kString: return Type::Of(K::kString);
    case ast::PrimitiveType::kNone: break;
  }
  if (type.name.parts.empty()) return Type::Error();
  if (type.name.parts.size() == 1) {
    const std::string& name = type.name.parts[0].name;
    if (name == "Pose") return Type::Of(K::kPose);
    if (const QuantityType* quantity = FindQuantityType(name)) {
      return Type::Quantity(quantity->dimension);
    }
  }
  if (const InterfaceSymbol* found = scope.FindInterface(type.name)) {
    return Type::Interface(found);
  }
  // A model is not a type: say so precisely rather than "cannot find".
  if (const ModelSymbol* model = type.name.parts.size() == 1
                                     ? nullptr
                                     : program.symbols().FindModel(type.name.ToString())) {
    sink.Report(Code::LR101, type.span,
                "`" + type.name.ToString() + "` is " + std::string(Spelling(model->kind)) +
                    ", not a type; types are interfaces, primitives, `Pose` and quantities");
    return Type::Error();
  }
  const InterfaceSymbol* found = scope.ResolveInterface(type.name);
  return found ? Type::Interface(found) : Type::Error();
}

std::vector<ParamInfo> ResolveContext::ResolveParameters(const ast::ParameterBlock& block,
                                                         FileScope& scope,
                                                         bool robot_api_allowed,
                                                         std::string_view where) {
  std::vector<ParamInfo> params;
  for (const ast::ParameterDecl& decl : block.parameters) {
    if (decl.name.name.empty()) continue;
    Type type = ResolveType(decl.type, scope);
    if (type.is_robot_api() && !robot_api_allowed) {
      Diagnostic& d = sink.Report(Code::LR204, decl.type.span,
                                  "parameter `" + decl.name.name + "` of " + std::string(where) +
                                      " has the robot API type `" + TypeName(type) +
                                      "`; only actions may use the robot API");
      d.notes.push_back({"`" + TypeName(type) + "` belongs to the robot API `" +
                             type.interface->diagram->qualified_name + "`",
                         type.interface->decl->name.span});
      d.help = "move the robot access into an action; skills, tasks and processes use domain "
               "types only";
    }
    if (type.kind == Type::Kind::kVoid) {
      sink.Report(Code::LR301, decl.type.span,
                  "parameter `" + decl.name.name + "` cannot have type `void`");
      type = Type::Error();
    }
    bool duplicate = false;
    for (const ParamInfo& earlier : params) {
      if (earlier.decl->name.name == decl.name.name) {
        Diagnostic& d = sink.Report(Code::LR102, decl.name.span,
                                    "parameter `" + decl.name.name + "` is declared twice in " +
                                        std::string(where));
        d.notes.push_back({"first declared here", earlier.decl->name.span});
        duplicate = true;
      }
    }
    if (decl.default_value) {
      ExprEnv env;
      env.where = std::string(where);
      env.names_allowed = false;
      env.names_forbidden_reason = "a default value is a constant (literals and taught poses)";
      const Type value = checker.Check(*decl.default_value, env);
      checker.CheckAssignable(type, value, *decl.default_value, Code::LR301,
                              "the default of parameter `" + decl.name.name + "`");
    }
    if (!duplicate) params.push_back(ParamInfo{&decl, type});
  }
  return params;
}

Diagnostic& ResolveContext::ReportAbout(const ModelSymbol& about, Code code, Span span,
                                        std::string message) {
  if (about.file->file == span.file) return sink.Report(code, span, std::move(message));
  deferred.emplace_back(&about, Diagnostic{code, Info(code).default_severity, std::move(message),
                                           span, {}, {}, {}, {}, {}});
  return deferred.back().second;
}

void ResolveContext::ReportDeferred() {
  // Decided on the errors reported directly, before any held-back one is added.
  std::vector<Diagnostic> kept;
  for (auto& [about, diagnostic] : deferred) {
    if (sink.ErrorCount(about->file->file) == 0) kept.push_back(std::move(diagnostic));
  }
  deferred.clear();
  sink.Adopt(std::move(kept));
}

}  // namespace internal

std::map<std::string, Span> TaughtPoses(const ast::Workcell& workcell) {
  std::map<std::string, Span> poses;
  for (const ast::WorkcellItem& item : workcell.items) {
    if (const auto* pose = std::get_if<ast::PoseItem>(&item.item)) {
      poses.try_emplace(pose->name.name, pose->name.span);
    }
  }
  return poses;
}

auto Resolve(const ModelSet& models, const SymbolTable& symbols, const ResolveOptions& options,
             DiagnosticSink& sink) -> Program {
  Program program(models, symbols);
  program.poses = options.poses;
  const bool partial = options.previous != nullptr && options.redo != nullptr;
  if (partial) program.AdoptResolved(*options.previous, *options.redo);
  auto redone = [&](const ModelSymbol& model) {
    return !partial || (*options.redo)[static_cast<std::size_t>(&model - symbols.models().data())];
  };
  internal::ResolveContext context{program, sink, internal::ExprChecker(program, sink), {}, {}};
  context.scopes.resize(models.files.size());
  for (std::size_t i = 0; i < models.files.size(); ++i) {
    const ModelSymbol* self = symbols.ModelOfFile(i);
    if (self == nullptr || !redone(*self)) continue;
    const FileId id = models.files[i].id;
    const std::string_view text =
        id == kNoFile ? std::string_view() : models.sources.file(id).text();
    context.scopes[i] = std::make_unique<FileScope>(symbols, *models.files[i].ast, self, sink, text);
  }
  auto each = [&](auto&& pass, std::initializer_list<ast::ModelKind> kinds) {
    for (const ModelSymbol& model : symbols.models()) {
      for (ast::ModelKind kind : kinds) {
        if (model.kind == kind && redone(model)) pass(context, model);
      }
    }
  };
  using MK = ast::ModelKind;
  each(internal::ResolveClassDiagramBases, {MK::kClassDiagram});
  each(internal::ResolveClassDiagramSignatures, {MK::kClassDiagram});
  each(internal::ResolveActionInterface, {MK::kAction});
  each(internal::ResolveNetInterface, {MK::kSkill, MK::kTask, MK::kProcess});
  each(internal::CheckActionBody, {MK::kAction});
  each(internal::CheckNetBody, {MK::kSkill, MK::kTask, MK::kProcess});
  each(internal::CheckWorkcell, {MK::kWorkcell});
  context.ReportDeferred();
  for (std::size_t i = 0; i < context.scopes.size(); ++i) {
    const std::unique_ptr<FileScope>& scope = context.scopes[i];
    if (!scope) continue;
    scope->ReportUnusedImports();
    std::vector<std::uint32_t> uses = scope->used_models();
    std::sort(uses.begin(), uses.end());
    uses.erase(std::unique(uses.begin(), uses.end()), uses.end());
    const ModelSymbol* self = symbols.ModelOfFile(i);
    program.uses()[static_cast<std::size_t>(self - symbols.models().data())] = std::move(uses);
  }
  return program;
}

}  // namespace lr
