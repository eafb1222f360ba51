#pragma once
/// Generated C++ on the simulation: implements the run-time system's `RobotApi` (which the
/// generated `lightrocks_robot_api.h` forwards every robot API interface to) and `Tracer` on the
/// kinematic simulation of one root model. The generated program decides; the simulation acts:
///
///   - the program's action instances must be the ones the statechart runs next, in order;
///   - its execution call is performed in the workcell with the program's own argument values,
///     by the method's stereotype, exactly as the interpreter (`Simulate`) performs it;
///   - sensors the robot state decides read as the state says; the others read values that make
///     the program's exit rules pick the outcome a single run would take there (the scenario's,
///     else the decided or first possible one), found from the rules' thresholds;
///   - every step goes into a `SimulationReport` trace built as the interpreter builds it.
///
/// A program that follows its models therefore leaves the same trace as `Simulate` in the same
/// mode; every place it does not is listed in `divergences()`.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/lightrocks/runtime.h"
#include "sim/simulation.h"

namespace lr {

class SimulatedRobot final : public lightrocks::RobotApi, public lightrocks::Tracer {
 public:
  /// `options.mode` is kScenario (with `options.scenario`) or kFirst; `options.trace` keeps
  /// the step list. Findings of the run go to `sink`.
  SimulatedRobot(const Program& program, const ModelSymbol& root, KinematicCell& cell,
                 DiagnosticSink& sink, const SimOptions& options);
  ~SimulatedRobot() override;
  SimulatedRobot(const SimulatedRobot&) = delete;
  SimulatedRobot& operator=(const SimulatedRobot&) = delete;

  void Started(const std::vector<std::string_view>& chain) override;
  void Executing(const std::vector<std::string_view>& chain) override;
  void Deciding(const std::vector<std::string_view>& chain) override;
  void Finished(const std::vector<std::string_view>& chain, std::string_view outcome) override;
  lightrocks::Value Call(std::string_view interface, std::string_view method,
                         const std::vector<lightrocks::Value>& arguments) override;

  /// The run so far: trace, how it ended, cycle time.
  const SimulationReport& report() const;
  /// What the program did that its statechart does not, in the order it happened.
  const std::vector<std::string>& divergences() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lr
