// Class diagrams: base interfaces, method signatures, duplicates, and LR207 (a domain diagram
// must not reference the robot API).
#include "analysis/internal/resolve_context.h"

namespace lr::internal {
namespace {

const ast::ClassDiagram& DiagramOf(const ModelSymbol& model) {
  return std::get<ast::ClassDiagram>(model.file->model);
}

void CheckNotRobotApi(ResolveContext& context, const ast::ClassDiagram& diagram,
                      const Type& type, Span span, std::string_view where) {
  if (diagram.IsRobotApi() || !type.is_robot_api()) return;
  Diagnostic& d = context.sink.Report(
      Code::LR207, span,
      std::string(where) + " of domain class diagram `" + diagram.name.name +
          "` references the robot API type `" + TypeName(type) + "`");
  d.notes.push_back({"`" + TypeName(type) + "` is declared in the robot API `" +
                         type.interface->diagram->qualified_name + "`",
                     type.interface->decl->name.span});
  d.help = "domain types must stay platform-independent; move this interface into a "
           "`<<robot>>` class diagram or use a domain type";
}

}  // namespace

void ResolveClassDiagramBases(ResolveContext& context, const ModelSymbol& model) {
  FileScope& scope = *context.scopes[model.file_index];
  const ast::ClassDiagram& diagram = DiagramOf(model);
  for (const InterfaceSymbol* interface : context.program.symbols().InterfacesOf(model)) {
    auto& bases = context.program.bases(interface);
    for (const ast::QualifiedName& base : interface->decl->extends) {
      const InterfaceSymbol* resolved = scope.ResolveInterface(base);
      if (resolved == nullptr) continue;
      if (resolved == interface) {
        context.sink.Report(Code::LR101, base.span,
                            "interface `" + interface->decl->name.name + "` extends itself");
        continue;
      }
      CheckNotRobotApi(context, diagram, Type::Interface(resolved), base.span,
                       "interface `" + interface->decl->name.name + "`");
      bases.push_back(resolved);
    }
  }
}

void ResolveClassDiagramSignatures(ResolveContext& context, const ModelSymbol& model) {
  FileScope& scope = *context.scopes[model.file_index];
  const ast::ClassDiagram& diagram = DiagramOf(model);
  for (const InterfaceSymbol* interface : context.program.symbols().InterfacesOf(model)) {
    const ast::Interface& decl = *interface->decl;
    for (std::size_t m = 0; m < decl.methods.size(); ++m) {
      const ast::Method& method = decl.methods[m];
      for (std::size_t earlier = 0; earlier < m; ++earlier) {
        if (decl.methods[earlier].name.name == method.name.name) {
          Diagnostic& d = context.sink.Report(Code::LR102, method.name.span,
                                              "method `" + method.name.name +
                                                  "` is declared twice in interface `" +
                                                  decl.name.name + "`");
          d.notes.push_back({"first declared here", decl.methods[earlier].name.span});
          d.help = "methods are identified by name; give the second one another name";
          break;
        }
      }
      MethodSignature& signature = context.program.signature(&method);
      signature.result = context.ResolveType(method.return_type, scope);
      CheckNotRobotApi(context, diagram, signature.result, method.return_type.span,
                       "method `" + decl.name.name + "." + method.name.name + "`");
      for (std::size_t p = 0; p < method.params.size(); ++p) {
        const ast::MethodParam& param = method.params[p];
        for (std::size_t earlier = 0; earlier < p; ++earlier) {
          if (method.params[earlier].name.name == param.name.name) {
            Diagnostic& d = context.sink.Report(Code::LR102, param.name.span,
                                                "parameter `" + param.name.name +
                                                    "` is declared twice in method `" +
                                                    method.name.name + "`");
            d.notes.push_back({"first declared here", method.params[earlier].name.span});
          }
        }
        Type type = context.ResolveType(param.type, scope);
        if (type.kind == Type::Kind::kVoid) {
          context.sink.Report(Code::LR301, param.type.span,
                              "method parameter `" + param.name.name +
                                  "` cannot have type `void`");
          type = Type::Error();
        }
        CheckNotRobotApi(context, diagram, type, param.type.span,
                         "method `" + decl.name.name + "." + method.name.name + "`");
        signature.params.push_back(type);
      }
    }
  }
}

}  // namespace lr::internal
