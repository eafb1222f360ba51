#pragma once
// `diff --workcell`: what changed in the workcell between the versions — each taught pose's
// definition, and everything else the verification reads (the robot, the tool, the bodies, the
// bindings, and every file the robot descriptions may read). Not for other phases:
// pipeline/diff_kinematic.h is the entry.

#include <set>
#include <string>

#include "pipeline/internal/diff_session.h"
#include "verification/verify_options.h"

namespace lr::internal {

/// Every `@pose` a model names (parameter defaults, statements, rules, transitions).
std::set<std::string> PosesOf(const ModelSymbol& model);

struct CellChange {
  std::set<std::string> poses;  // taught poses whose definition changed, or in one version only
  bool cell = false;            // anything else changed: every net's verification may differ
  std::string why;              // what changed first, when `cell` (for the tests and the log)
};

/// Compares the workcells of the versions, each side's files as its verification reads them
/// (`verify` of that side: its mesh folders and package folders).
CellChange CompareCells(const DiffSession& session, const VerifyOptions& base_verify,
                        const VerifyOptions& head_verify);

}  // namespace lr::internal
