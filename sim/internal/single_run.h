#pragma once
// The pieces of a single run (scenario or first-outcome mode) that the interpreter's loop
// (sim/simulate.cc) and a generated program driving the simulation (sim/simulated_robot.h) share,
// so that both make the same decisions and write the same trace.

#include <optional>
#include <string>
#include <vector>

#include "sim/internal/machine.h"

namespace lr::sim {

/// Which outcome a single run takes at each action: the scenario's line when it names this
/// action, else the only possible one, else (first-outcome mode, no scenario) the first.
class OutcomeChooser {
 public:
  OutcomeChooser(const Scenario* scenario, DiagnosticSink& sink) : scenario_(scenario), sink_(sink) {}

  /// The outcome to take, or nullopt after an LR614 finding (the run stops there).
  std::optional<std::string> Choose(const std::vector<std::string>& chain, const std::string& path,
                                    const std::vector<std::string>& possible,
                                    const std::vector<WitnessStep>& witness);
  /// The run ended with the root's `outcome`: scenario lines left over are LR614.
  void Ended(const std::string& outcome, const std::vector<WitnessStep>& witness);

 private:
  const Scenario* scenario_;
  DiagnosticSink& sink_;
  std::size_t line_ = 0;
};

/// Instance names joined with `/`: `ScrewAssembly/first/pick`.
std::string JoinPath(const std::vector<std::string>& names);

/// The trace step of an executed action; `time` is the run's time at its end. The clearance is
/// computed only when `with_clearance` (it is a distance query in the workcell).
TraceStep StepOf(const Machine& machine, KinematicCell& cell, const State& state,
                 const Execution& execution, double time, bool with_clearance);

}  // namespace lr::sim
