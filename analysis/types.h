#pragma once
/// Semantic types of LightRocks values (docs/language.md, Types and units): primitives, `Pose`,
/// quantities by dimension and interfaces of class diagrams.

#include <string>

#include "frontend/ast.h"
#include "frontend/symbol_table.h"
#include "frontend/units.h"

namespace lr {

struct Type {
  enum class Kind : std::uint8_t {
    kError,  // already reported; never reported again
    kVoid, kBoolean, kInt, kDouble, kString, kPose, kQuantity, kInterface
  };
  Kind kind = Kind::kError;
  Dimension dimension;                         // kQuantity
  const InterfaceSymbol* interface = nullptr;  // kInterface

  static Type Error() { return {}; }
  static Type Of(Kind kind) { return Type{kind, {}, nullptr}; }
  static Type Quantity(Dimension dimension) {
    // A quantity whose dimensions cancel is a plain number.
    if (dimension.dimensionless()) return Of(Kind::kDouble);
    return Type{Kind::kQuantity, dimension, nullptr};
  }
  static Type Interface(const InterfaceSymbol* symbol) {
    return Type{Kind::kInterface, {}, symbol};
  }

  bool is_error() const { return kind == Kind::kError; }
  bool is_numeric() const { return kind == Kind::kInt || kind == Kind::kDouble; }
  bool is_robot_api() const { return kind == Kind::kInterface && interface->robot_api; }
  friend bool operator==(const Type& a, const Type& b) {
    return a.kind == b.kind && a.dimension == b.dimension && a.interface == b.interface;
  }
};

/// How a type is named in diagnostics: `Torque` (N·m), `int`, `Arm`, or a derived quantity
/// `kg·m^3/s^2`.
std::string TypeName(const Type& type);
/// `TypeName` with the unit for quantities: "`Torque` (N·m)".
std::string DescribeType(const Type& type);

}  // namespace lr
