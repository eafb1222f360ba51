#pragma once
// The run-time system that code from `lightrocks generate --target cpp` runs on (header only,
// C++20, no dependencies). Generated actions call the robot API through abstract interfaces; the
// engine keeps the active chain process → task → skill → action and reports it to a tracer.

#include <cstddef>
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

/// Tracing hook: told when an instance starts and when it finishes with an outcome.
class Tracer {
 public:
  virtual ~Tracer() = default;
  virtual void Started(const std::vector<std::string_view>& /*chain*/) {}
  virtual void Finished(const std::vector<std::string_view>& /*chain*/, std::string_view /*outcome*/) {}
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
  const std::vector<std::string_view>& chain() const { return chain_; }
  std::size_t steps() const { return steps_; }

 private:
  Tracer* tracer_;
  std::size_t max_steps_;
  std::size_t steps_ = 0;
  std::vector<std::string_view> chain_;
};

}  // namespace lightrocks
