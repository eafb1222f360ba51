#pragma once
// Sensor readings that make a generated program take the outcome the simulation chose. The
// simulation decides some sensors from the robot state (`holding()`, `reached(pose)`); the rest
// (a torque, a travelled distance) it leaves unknown, and an exit that depends on them is a
// branch. A program that reads real sensors needs values: these are found by trying, for each
// unknown reading, the thresholds it is compared with in the rules (just below, at and just
// above each) until the rules come out as wanted.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/internal/value.h"

namespace lr::sim {

/// `device.method(arguments)` with exact numbers: the identity of one reading.
std::string ReadingKey(const std::string& device, const std::string& method, const std::vector<Value>& args);

/// Readings by key: decided ones as the state decides them, the others chosen.
using Readings = std::map<std::string, Value>;

/// What the rules must come out as: every `hold` rule true, every `fail` rule false, then
/// `first_true` (when given) true.
struct ReadingGoal {
  std::vector<const ast::Expr*> hold;
  std::vector<const ast::Expr*> fail;
  const ast::Expr* first_true = nullptr;
};

/// Readings under which the goal's rules evaluate as wanted in `scope` (whose `sensor` gives the
/// decided readings and unknown for the others), covering every reading the rules make; nullopt
/// when no combination of candidate values does.
std::optional<Readings> RealiseReadings(const ReadingGoal& goal, const Scope& scope, const Program& program);

}  // namespace lr::sim
