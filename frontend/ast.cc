#include "frontend/ast.h"

namespace lr::ast {

std::string QualifiedName::ToString() const {
  std::string result;
  for (const Identifier& part : parts) {
    if (!result.empty()) result += '.';
    result += part.name;
  }
  return result;
}

std::string_view Spelling(UnaryOp op) { return op == UnaryOp::kNot ? "!" : "-"; }

std::string_view Spelling(BinaryOp op) {
  switch (op) {
    case BinaryOp::kOr: return "||";
    case BinaryOp::kAnd: return "&&";
    case BinaryOp::kEqual: return "==";
    case BinaryOp::kNotEqual: return "!=";
    case BinaryOp::kLess: return "<";
    case BinaryOp::kLessEqual: return "<=";
    case BinaryOp::kGreater: return ">";
    case BinaryOp::kGreaterEqual: return ">=";
    case BinaryOp::kAdd: return "+";
    case BinaryOp::kSubtract: return "-";
    case BinaryOp::kMultiply: return "*";
    case BinaryOp::kDivide: return "/";
  }
  return "?";
}

int Precedence(BinaryOp op) {
  switch (op) {
    case BinaryOp::kOr: return 1;
    case BinaryOp::kAnd: return 2;
    case BinaryOp::kAdd:
    case BinaryOp::kSubtract: return 4;
    case BinaryOp::kMultiply:
    case BinaryOp::kDivide: return 5;
    default: return 3;
  }
}

std::string_view Spelling(PrimitiveType type) {
  switch (type) {
    case PrimitiveType::kVoid: return "void";
    case PrimitiveType::kBoolean: return "boolean";
    case PrimitiveType::kInt: return "int";
    case PrimitiveType::kDouble: return "double";
    case PrimitiveType::kString: return "String";
    case PrimitiveType::kNone: break;
  }
  return "";
}

std::string TypeRef::ToString() const {
  return primitive == PrimitiveType::kNone ? name.ToString() : std::string(Spelling(primitive));
}

bool Stereotypes::Has(std::string_view wanted) const {
  for (const Identifier& name : names) {
    if (name.name == wanted) return true;
  }
  return false;
}

std::string_view Spelling(NetKind kind) {
  switch (kind) {
    case NetKind::kSkill: return "skill";
    case NetKind::kTask: return "task";
    case NetKind::kProcess: return "process";
  }
  return "skill";
}

std::string_view Spelling(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::kBox: return "box";
    case ShapeKind::kCylinder: return "cylinder";
    case ShapeKind::kSphere: return "sphere";
    case ShapeKind::kMesh: return "mesh";
  }
  return "box";
}

std::string_view Spelling(ModelKind kind) {
  switch (kind) {
    case ModelKind::kClassDiagram: return "class diagram";
    case ModelKind::kAction: return "action";
    case ModelKind::kSkill: return "skill";
    case ModelKind::kTask: return "task";
    case ModelKind::kProcess: return "process";
    case ModelKind::kWorkcell: return "workcell";
  }
  return "model";
}

std::string_view FileExtension(ModelKind kind) {
  switch (kind) {
    case ModelKind::kClassDiagram: return ".cd";
    case ModelKind::kAction: return ".action";
    case ModelKind::kSkill: return ".skill";
    case ModelKind::kTask: return ".task";
    case ModelKind::kProcess: return ".process";
    case ModelKind::kWorkcell: return ".workcell";
  }
  return "";
}

std::optional<ModelKind> ModelKindForExtension(std::string_view extension) {
  for (ModelKind kind : {ModelKind::kClassDiagram, ModelKind::kAction, ModelKind::kSkill,
                         ModelKind::kTask, ModelKind::kProcess, ModelKind::kWorkcell}) {
    if (FileExtension(kind) == extension) return kind;
  }
  return std::nullopt;
}

std::optional<ModelKind> ModelFile::kind() const {
  if (const auto* net = std::get_if<Net>(&model)) {
    switch (net->kind) {
      case NetKind::kSkill: return ModelKind::kSkill;
      case NetKind::kTask: return ModelKind::kTask;
      case NetKind::kProcess: return ModelKind::kProcess;
    }
  }
  if (std::holds_alternative<ClassDiagram>(model)) return ModelKind::kClassDiagram;
  if (std::holds_alternative<Action>(model)) return ModelKind::kAction;
  if (std::holds_alternative<Workcell>(model)) return ModelKind::kWorkcell;
  return std::nullopt;
}

const Identifier* ModelFile::model_name() const {
  return std::visit(
      [](const auto& m) -> const Identifier* {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::monostate>) {
          return nullptr;
        } else {
          return &m.name;
        }
      },
      model);
}

Span ModelFile::model_span() const {
  return std::visit(
      [](const auto& m) -> Span {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::monostate>) {
          return Span{};
        } else {
          return m.span;
        }
      },
      model);
}

}  // namespace lr::ast
