#pragma once
// What `lightrocks report` gathers from the phases' results into the page's data
// (reports/html/report_data.h); the language server's net diagram uses it too. Split by job
// into report_findings.cc (nets and findings) and report_replay.cc (the replayed run and
// clearance profiles).

#include <map>
#include <string>
#include <vector>

#include "pipeline/check.h"
#include "reports/html/html_report.h"
#include "reports/kinematic_tables.h"
#include "sim/simulation.h"
#include "verification/kinematic_cell.h"
#include "verification/verify.h"

namespace lr::report {

/// The nets the page draws: every requested skill, task and process, and every net they use
/// (so that drill-down always finds a diagram). Requested ones first, then the top-level ones
/// (no drawn net uses them), then processes before tasks before skills, then by qualified name:
/// the page opens on the first, the top-level process.
std::vector<const ModelSymbol*> NetsToDraw(const CheckRun& run);

/// The page's default title: the top-level nets of the requested models and the folders and
/// files given (by name, `.` as the folder it is), without the workcell.
std::string DefaultTitle(const CheckRun& run, const std::vector<std::string>& paths,
                         const std::string& workcell);

/// The `contact A with B;` pairs of a workcell, as "A with B".
std::vector<std::string> CompliantContacts(const WorkcellValue& workcell);

/// Where an edge of a net diagram comes from in the source.
struct EdgeSpan {
  Span source;      // `node:outcome`, invalid for a `start` edge
  Span transition;  // the whole transition, with its assignments
};

/// The graph of one net: node 0 is `start`, then the net's nodes in source order, then its
/// outcomes. `edge_spans` gets where each edge comes from.
html::NetGraph NetGraphOf(const CheckRun& run, const ModelSymbol& model,
                          const std::map<const ModelSymbol*, int>& index,
                          const std::map<const ModelSymbol*, int>& action_index,
                          std::vector<EdgeSpan>& edge_spans);

/// Marks the nodes and edges finding number `finding` is about: a node for a finding in its
/// declaration or at a transition's `node:outcome`, the target node and the edge for one in a
/// transition's assignments.
void AttachFinding(const std::vector<const ModelSymbol*>& nets,
                   const std::vector<std::vector<EdgeSpan>>& edge_spans,
                   std::vector<html::NetGraph>& graphs, const Diagnostic& d, int finding,
                   html::Finding& out);

/// A finding as the page shows it, with its source excerpt.
html::Finding FindingOf(const Diagnostic& d, const SourceManager& sources);

/// What the replayed run knew at one motion: where it started, and what the tool held.
struct ReplayedMotion {
  Joints q0, q1;
  ObjectLayout layout;
  std::string kind;
};

/// One traced run turned into page steps; records the motions it made and what was held.
html::Trace TraceOf(const SimulationReport& report, KinematicCell& cell, const ModelSymbol& root,
                    const Program& program, const std::map<const ModelSymbol*, int>& net_index,
                    const std::string& mode, std::map<std::string, ReplayedMotion>& motions,
                    std::map<std::string, ObjectLayout>& held_layouts);

/// A row of the pose table as the page shows it (the words of reports/kinematic_tables.h).
html::PoseRow PoseRowOf(const PoseRow& row);

/// A row of the motion table as the page shows it, with the clearance along the motion (on the
/// replayed run as it ran, else between the taught poses it names).
html::MotionRow MotionRowOf(const MotionRow& motion, KinematicCell& cell,
                            const std::map<std::string, ReplayedMotion>& replayed,
                            const std::map<std::string, ObjectLayout>& held_layouts);

}  // namespace lr::report
