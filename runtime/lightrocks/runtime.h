#pragma once
// The run-time system that code from `lightrocks generate --target cpp` runs on (header only,
// C++20, no dependencies). Generated actions call the robot API through abstract interfaces; the
// engine keeps the active chain process → task → skill → action and reports it to a tracer.
// `lightrocks_robot_api.h` implements every generated interface by forwarding its calls to one
// `RobotApi`, so a simulator, a logger or a remote robot serves any robot API with one class.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace lightrocks {

/// A taught pose, by the name the workcell teaches it under.
struct Pose {
  std::string name;
  friend bool operator==(const Pose&, const Pose&) = default;
};

/// A domain object (a workpiece) as the program sees it: a handle the robot API understands.
struct Object {
  std::string id;
  friend bool operator==(const Object&, const Object&) = default;
};

/// The run-time system stops: an entry rule failed, no exit held, or an outcome is unhandled.
class Stopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Tracing hook: told when an instance starts and when it finishes with an outcome; for an
/// action also when its entry rules held and it makes its call (`Executing`), and when the call
/// returned and its exit rules are evaluated (`Deciding`).
class Tracer {
 public:
  virtual ~Tracer() = default;
  virtual void Started(const std::vector<std::string_view>& /*chain*/) {}
  virtual void Executing(const std::vector<std::string_view>& /*chain*/) {}
  virtual void Deciding(const std::vector<std::string_view>& /*chain*/) {}
  virtual void Finished(const std::vector<std::string_view>& /*chain*/, std::string_view /*outcome*/) {}
};

/// An argument or result of a robot API call made through `RobotApi`. Quantities in SI units.
struct Value {
  enum class Kind { kNone, kBoolean, kInteger, kNumber, kString, kPose, kObject };
  Kind kind = Kind::kNone;
  bool boolean = false;
  std::int64_t integer = 0;
  double number = 0;
  std::string text;  // kString: the string; kPose: the pose name; kObject: the object id

  static Value Of(bool b) { return {Kind::kBoolean, b, 0, 0, {}}; }
  static Value Of(std::int64_t i) { return {Kind::kInteger, false, i, 0, {}}; }
  static Value Of(double x) { return {Kind::kNumber, false, 0, x, {}}; }
  static Value Of(const std::string& s) { return {Kind::kString, false, 0, 0, s}; }
  static Value Of(const Pose& p) { return {Kind::kPose, false, 0, 0, p.name}; }
  static Value Of(const Object& o) { return {Kind::kObject, false, 0, 0, o.id}; }
  bool AsBoolean() const { return boolean; }
  std::int64_t AsInteger() const { return kind == Kind::kNumber ? static_cast<std::int64_t>(number) : integer; }
  double AsNumber() const { return kind == Kind::kInteger ? static_cast<double>(integer) : number; }
  std::string AsString() const { return text; }
  Pose AsPose() const { return Pose{text}; }
  Object AsObject() const { return Object{text}; }
};

/// One robot API for all interfaces: `interface` is the qualified name of the generated
/// interface the call was made through (`lbr.LBR.Arm`), `method` the method's name.
class RobotApi {
 public:
  virtual ~RobotApi() = default;
  virtual Value Call(std::string_view interface, std::string_view method,
                     const std::vector<Value>& arguments) = 0;
};

class Engine {
 public:
  explicit Engine(Tracer* tracer = nullptr, std::size_t max_steps = 1'000'000)
      : tracer_(tracer), max_steps_(max_steps) {}

  /// Runs `body` as the instance `name` inside the current chain; returns its outcome.
  template <typename Body>
  std::string_view Run(std::string_view name, Body&& body) {
    if (++steps_ > max_steps_) throw Stopped("step limit reached");
    chain_.push_back(name);
    if (tracer_ != nullptr) tracer_->Started(chain_);
    const std::string_view outcome = body();
    if (tracer_ != nullptr) tracer_->Finished(chain_, outcome);
    chain_.pop_back();
    return outcome;
  }
  /// Called by a generated action between its entry rules, its call and its exit rules.
  void Executing() {
    if (tracer_ != nullptr) tracer_->Executing(chain_);
  }
  void Deciding() {
    if (tracer_ != nullptr) tracer_->Deciding(chain_);
  }
  const std::vector<std::string_view>& chain() const { return chain_; }
  std::size_t steps() const { return steps_; }

 private:
  Tracer* tracer_;
  std::size_t max_steps_;
  std::size_t steps_ = 0;
  std::vector<std::string_view> chain_;
};

}  // namespace lightrocks
