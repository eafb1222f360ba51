#include "analysis/types.h"


namespace lr {

std::string TypeName(const Type& type) {
  switch (type.kind) {
    case Type::Kind::kError: return "<error>";
    case Type::Kind::kVoid: return "void";
    case Type::Kind::kBoolean: return "boolean";
    case Type::Kind::kInt: return "int";
    case Type::Kind::kDouble: return "double";
    case Type::Kind::kString: return "String";
    case Type::Kind::kPose: return "Pose";
    case Type::Kind::kQuantity:
      if (const QuantityType* q = QuantityTypeOf(type.dimension)) return std::string(q->name);
      return DimensionString(type.dimension);
    case Type::Kind::kInterface: return type.interface->decl->name.name;
  }
  return "?";
}

std::string DescribeType(const Type& type) {
  if (type.kind == Type::Kind::kQuantity) {
    if (const QuantityType* q = QuantityTypeOf(type.dimension)) {
      return "`" + std::string(q->name) + "` (" + std::string(q->si_unit) + ")";
    }
    return "a quantity in " + DimensionString(type.dimension);
  }
  if (type.kind == Type::Kind::kInterface) {
    return "`" + TypeName(type) + "` (" + (type.interface->robot_api ? "robot API" : "domain") +
           " interface)";
  }
  return "`" + TypeName(type) + "`";
}

}  // namespace lr
