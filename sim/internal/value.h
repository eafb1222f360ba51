#pragma once
// Values of parameters during a simulation, and the three-valued evaluation of expressions:
// what the simulation cannot know (a force the robot will measure) is `unknown`, and an exit
// whose condition is unknown is a branch.

#include <functional>
#include <string>
#include <vector>

#include "analysis/program.h"

namespace lr::sim {

struct Value {
  enum class Kind : std::uint8_t { kUnknown, kBool, kNumber, kString, kPose, kDevice };
  Kind kind = Kind::kUnknown;
  bool boolean = false;
  double number = 0;  // SI units
  std::string text;   // kString: the string; kPose: the taught pose; kDevice: the device
  Span origin;        // kPose: the `@pose` expression that chose it

  static Value Unknown() { return {}; }
  static Value Bool(bool b) { return {Kind::kBool, b, 0, {}, {}}; }
  static Value Number(double x) { return {Kind::kNumber, false, x, {}, {}}; }
  bool known() const { return kind != Kind::kUnknown; }
  bool is_true() const { return kind == Kind::kBool && boolean; }
  bool is_false() const { return kind == Kind::kBool && !boolean; }
  friend bool operator==(const Value&, const Value&) = default;
};

/// "unknown", "true", "0.02", "`aboveScrew`"
std::string Describe(const Value& value);

/// What an expression can see: the parameters of the model it belongs to, and (in entry and
/// exit rules) the sensors.
struct Scope {
  const ModelInfo* info = nullptr;
  const std::vector<Value>* params = nullptr;  // parallel to info->params
  /// A `<<sensor>>` call on a device; returns unknown for what the state cannot decide.
  std::function<Value(const CallSite& call, const Value& receiver, const std::vector<Value>& args)>
      sensor;
};

Value Evaluate(const ast::Expr& expr, const Scope& scope);

}  // namespace lr::sim
