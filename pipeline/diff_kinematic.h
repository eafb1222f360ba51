#pragma once
/// `lightrocks diff --workcell FILE`: RunDiff (pipeline/diff.h), and the workcell's taught poses
/// and the motions of the simulated paths compared between the versions. Each version is verified
/// as `lightrocks verify` verifies its paths, except that HEAD takes BASE's results for a
/// simulation root the change provably does not reach (the same models below it, the same
/// workcell, the same robot files); the simulated action durations give the expected cycle times,
/// as in `analyze --workcell` (lr_pipeline_diff_kinematic links the verification libraries, as
/// lr_pipeline_kinematic does).

#include "pipeline/diff.h"
#include "verification/verify_options.h"

namespace lr {

/// @param max_cycles  how often one cycle of a net is run at most on an explored path (K)
/// @param reuse  take BASE's results for the roots the change does not reach; false simulates
///   every root of HEAD again (what the tests and the benchmark compare it with)
DiffResult RunKinematicDiff(const DiffOptions& options, const VerifyOptions& verify,
                            int max_cycles = 2, bool reuse = true);

}  // namespace lr
