#pragma once
/// The resolved program meets the kinematic cell: the cell of a workcell model built from its
/// resolved value (Program::workcells), and what the requested models ask of it. Verification
/// reads no analysis result (verification/verify.h); the simulation, which may read both, is
/// where the two are joined.

#include <memory>
#include <vector>

#include "analysis/program.h"
#include "frontend/diagnostic.h"
#include "verification/kinematic_cell.h"
#include "verification/verify.h"

namespace lr {

/// The `@pose` uses of the requested models (by file, then source order) and the robot API
/// parameters of the actions their nets run (by action, then parameter).
/// @param requested  by FileId: which loaded files are checked (others are context)
KinematicDemands DemandsOf(const Program& program, const std::vector<bool>& requested);

/// Builds the cell of workcell model `workcell` from its resolved value; LR610 findings (and
/// LR601 for a Cartesian `home` without IK solution) into `sink`.
/// @throws std::invalid_argument when `program` resolved no workcell `workcell`
std::unique_ptr<KinematicCell> BuildKinematicCell(const Program& program,
                                                  const ModelSymbol& workcell,
                                                  SourceManager& sources, DiagnosticSink& sink,
                                                  const VerifyOptions& options);

/// `Verify(cell, DemandsOf(program, requested), sink)`.
auto Verify(const Program& program, KinematicCell& cell, const std::vector<bool>& requested,
            DiagnosticSink& sink) -> VerifyReport;

}  // namespace lr
