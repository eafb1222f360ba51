#include "sim/internal/readings.h"

#include <cmath>
#include <cstdio>
#include <set>

namespace lr::sim {
namespace {

// The number of combinations tried before giving up: rules name few unknown readings (one to
// three in the case studies), each with a handful of candidates.
constexpr std::size_t kMaxCombinations = 100'000;

bool IsComparison(ast::BinaryOp op) {
  return op == ast::BinaryOp::kLess || op == ast::BinaryOp::kLessEqual || op == ast::BinaryOp::kGreater ||
         op == ast::BinaryOp::kGreaterEqual || op == ast::BinaryOp::kEqual || op == ast::BinaryOp::kNotEqual;
}

// The key of a sensor call expression, evaluated in `scope` (receiver and arguments).
std::optional<std::string> KeyOf(const ast::Expr& expr, const Scope& scope) {
  const auto* member = std::get_if<ast::MemberExpr>(&expr.node);
  if (member == nullptr || !member->is_call) return std::nullopt;
  const Value receiver = Evaluate(*member->base, scope);
  if (receiver.kind != Value::Kind::kDevice) return std::nullopt;
  std::vector<Value> args;
  for (const auto& argument : member->arguments) args.push_back(Evaluate(*argument, scope));
  return ReadingKey(receiver.text, member->member.name, args);
}

// Candidate values of each unknown reading: both truth values for a boolean; for a number the
// values it is compared with, and a little below and above each.
class Candidates {
 public:
  explicit Candidates(const Scope& scope) : scope_(scope) {}

  void Collect(const ast::Expr& expr) {
    std::visit(
        [&](const auto& node) {
          using T = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<T, ast::BinaryExpr>) {
            if (IsComparison(node.op)) {
              Threshold(*node.lhs, *node.rhs);
              Threshold(*node.rhs, *node.lhs);
            }
            Collect(*node.lhs);
            Collect(*node.rhs);
          } else if constexpr (std::is_same_v<T, ast::UnaryExpr>) {
            Collect(*node.operand);
          }
        },
        expr.node);
  }

  std::vector<Value> For(const Value& shape, const std::string& key) const {
    if (shape.kind == Value::Kind::kBool) return {Value::Bool(true), Value::Bool(false)};
    std::vector<Value> out;
    std::set<double> values{0.0};
    if (auto it = thresholds_.find(key); it != thresholds_.end()) {
      for (double c : it->second) {
        const double d = std::max(std::abs(c) * 1e-3, 1e-6);
        values.insert({c - d, c, c + d});
      }
    }
    for (double v : values) out.push_back(Value::Number(v));
    return out;
  }

 private:
  void Threshold(const ast::Expr& sensor, const ast::Expr& other) {
    const std::optional<std::string> key = KeyOf(sensor, scope_);
    if (!key) return;
    Scope pure = scope_;
    pure.sensor = nullptr;  // the other side without sensors: a parameter or a constant
    const Value value = Evaluate(other, pure);
    if (value.kind == Value::Kind::kNumber) thresholds_[*key].insert(value.number);
  }

  const Scope& scope_;
  std::map<std::string, std::set<double>> thresholds_;
};

}  // namespace

std::string ReadingKey(const std::string& device, const std::string& method, const std::vector<Value>& args) {
  std::string key = device + "." + method + "(";
  for (std::size_t a = 0; a < args.size(); ++a) {
    if (a > 0) key += ", ";
    if (args[a].kind == Value::Kind::kNumber) {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.17g", args[a].number);
      key += buffer;
    } else {
      key += Describe(args[a]);
    }
  }
  return key + ")";
}

std::optional<Readings> RealiseReadings(const ReadingGoal& goal, const Scope& scope, const Program& program) {
  std::vector<const ast::Expr*> rules = goal.hold;
  rules.insert(rules.end(), goal.fail.begin(), goal.fail.end());
  if (goal.first_true != nullptr) rules.push_back(goal.first_true);
  // The unknown readings, in the order the rules first make them. Unknown operands are
  // evaluated on both sides (Kleene), so this finds every reading a combination may need.
  std::vector<std::string> unknown;
  std::map<std::string, Value> shape;  // an unknown reading's type: bool or number
  Scope discover = scope;
  discover.sensor = [&](const CallSite& call, const Value& receiver, const std::vector<Value>& args) {
    const Value decided = scope.sensor(call, receiver, args);
    if (decided.known()) return decided;
    const std::string key = ReadingKey(receiver.text, call.method->name.name, args);
    if (!shape.contains(key)) {
      unknown.push_back(key);
      const MethodSignature* signature = program.FindSignature(call.method);
      const bool boolean = signature != nullptr && signature->result.kind == Type::Kind::kBoolean;
      shape[key] = boolean ? Value::Bool(false) : Value::Number(0);
    }
    return Value::Unknown();
  };
  for (const ast::Expr* rule : rules) Evaluate(*rule, discover);
  Candidates candidates(scope);
  for (const ast::Expr* rule : rules) candidates.Collect(*rule);
  std::vector<std::vector<Value>> choices;
  for (const std::string& key : unknown) choices.push_back(candidates.For(shape[key], key));

  std::vector<std::size_t> at(unknown.size(), 0);
  for (std::size_t tried = 0; tried < kMaxCombinations; ++tried) {
    Readings readings;
    Scope trial = scope;
    trial.sensor = [&](const CallSite& call, const Value& receiver, const std::vector<Value>& args) {
      const std::string key = ReadingKey(receiver.text, call.method->name.name, args);
      Value value = scope.sensor(call, receiver, args);
      if (!value.known()) {
        for (std::size_t k = 0; k < unknown.size(); ++k) {
          if (unknown[k] == key) value = choices[k][at[k]];
        }
      }
      readings[key] = value;
      return value;
    };
    bool ok = true;
    for (const ast::Expr* rule : goal.hold) ok = ok && Evaluate(*rule, trial).is_true();
    for (const ast::Expr* rule : goal.fail) ok = ok && Evaluate(*rule, trial).is_false();
    if (ok && goal.first_true != nullptr) ok = Evaluate(*goal.first_true, trial).is_true();
    if (ok) return readings;
    // The next combination (an odometer over the candidates).
    std::size_t k = 0;
    while (k < at.size() && ++at[k] == choices[k].size()) at[k++] = 0;
    if (k == at.size()) break;
  }
  return std::nullopt;
}

}  // namespace lr::sim
