#pragma once
/// `lightrocks diff --workcell FILE`: RunDiff (pipeline/diff.h), and the workcell's taught poses
/// and the motions of the simulated paths compared between the versions. Only what the change
/// reaches is verified, in each version: the nets above a changed model, the nets that use a
/// taught pose whose definition changed, and every net when the robot, the tool, the obstacles or
/// a file they are read from changed (lr_pipeline_diff_kinematic links the verification
/// libraries, as lr_pipeline_kinematic does).

#include "pipeline/diff.h"
#include "verification/verify_options.h"

namespace lr {

/// @param max_cycles  how often one cycle of a net is run at most on an explored path (K)
DiffResult RunKinematicDiff(const DiffOptions& options, const VerifyOptions& verify,
                            int max_cycles = 2);

}  // namespace lr
