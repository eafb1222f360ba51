#include "sim/program_cell.h"

#include <algorithm>
#include <functional>
#include <set>
#include <stdexcept>
#include <tuple>

namespace lr {
namespace {

bool Requested(const Program& program, const std::vector<bool>& requested,
               const ModelSymbol& model) {
  const FileId id = program.models().files[model.file_index].id;
  return id < requested.size() && requested[id];
}

// Every `@pose` in the requested models, in file and source order.
std::vector<KinematicDemands::PoseUse> PoseUses(const Program& program,
                                                const std::vector<bool>& requested) {
  struct Use {
    std::string file;
    std::uint32_t offset;
    std::string name;
    Span span;
  };
  std::vector<Use> uses;
  std::function<void(const ast::Expr*, const std::string&)> visit =
      [&](const ast::Expr* expr, const std::string& file) {
        if (expr == nullptr) return;
        if (const auto* pose = std::get_if<ast::PoseRef>(&expr->node)) {
          uses.push_back({file, expr->span.begin, pose->name.name, expr->span});
        } else if (const auto* unary = std::get_if<ast::UnaryExpr>(&expr->node)) {
          visit(unary->operand.get(), file);
        } else if (const auto* binary = std::get_if<ast::BinaryExpr>(&expr->node)) {
          visit(binary->lhs.get(), file);
          visit(binary->rhs.get(), file);
        } else if (const auto* member = std::get_if<ast::MemberExpr>(&expr->node)) {
          visit(member->base.get(), file);
          for (const auto& argument : member->arguments) visit(argument.get(), file);
        }
      };
  for (const ModelSymbol& model : program.symbols().models()) {
    if (!Requested(program, requested, model)) continue;
    const std::string& file = program.models().files[model.file_index].display_path;
    const ast::ParameterBlock* parameters = nullptr;
    if (const auto* net = std::get_if<ast::Net>(&model.file->model)) {
      parameters = &net->parameters;
      for (const ast::Transition& t : net->transitions) {
        for (const ast::Assignment& a : t.assignments) visit(a.value.get(), file);
      }
    } else if (const auto* action = std::get_if<ast::Action>(&model.file->model)) {
      parameters = &action->parameters;
    }
    if (parameters) {
      for (const ast::ParameterDecl& p : parameters->parameters) visit(p.default_value.get(), file);
    }
  }
  std::stable_sort(uses.begin(), uses.end(), [](const Use& a, const Use& b) {
    return std::tie(a.file, a.offset) < std::tie(b.file, b.offset);
  });
  std::vector<KinematicDemands::PoseUse> out;
  for (Use& use : uses) out.push_back({std::move(use.name), use.span});
  return out;
}

// The robot API parameters of every action on the paths of the requested models.
std::vector<KinematicDemands::InterfaceUse> InterfaceUses(const Program& program,
                                                          const std::vector<bool>& requested) {
  std::set<const ModelSymbol*> actions;  // symbol order: they lie in one vector
  std::vector<const ModelSymbol*> work;
  for (const ModelSymbol& model : program.symbols().models()) {
    if (Requested(program, requested, model)) work.push_back(&model);
  }
  std::set<const ModelSymbol*> seen;
  while (!work.empty()) {
    const ModelSymbol* model = work.back();
    work.pop_back();
    if (!seen.insert(model).second) continue;
    if (model->kind == ast::ModelKind::kAction) actions.insert(model);
    for (const ModelSymbol* node : program.info(model).node_models) {
      if (node) work.push_back(node);
    }
  }
  std::vector<KinematicDemands::InterfaceUse> out;
  for (const ModelSymbol* action : actions) {
    for (const ParamInfo& param : program.info(action).params) {
      if (!param.type.is_robot_api()) continue;
      out.push_back({param.type.interface->decl->name.name, param.type.interface->qualified_name,
                     param.decl->name.name, action->name, param.decl->type.span});
    }
  }
  return out;
}

}  // namespace

KinematicDemands DemandsOf(const Program& program, const std::vector<bool>& requested) {
  return {PoseUses(program, requested), InterfaceUses(program, requested)};
}

std::unique_ptr<KinematicCell> BuildKinematicCell(const Program& program,
                                                  const ModelSymbol& workcell,
                                                  SourceManager& sources, DiagnosticSink& sink,
                                                  const VerifyOptions& options) {
  auto it = program.workcells.find(&workcell);
  if (it == program.workcells.end()) {
    throw std::invalid_argument("BuildKinematicCell: the program resolved no workcell `" +
                                workcell.name + "`");
  }
  return KinematicCell::Build(it->second, sources, sink, options);
}

auto Verify(const Program& program, KinematicCell& cell, const std::vector<bool>& requested,
            DiagnosticSink& sink) -> VerifyReport {
  return Verify(cell, DemandsOf(program, requested), sink);
}

}  // namespace lr
