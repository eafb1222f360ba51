// `lightrocks robot acm`: the self-collision matrix of a robot description as a MoveIt SRDF of
// `<disable_collisions>` pairs, with a summary table.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "cli/commands.h"
#include "reports/html/html_writer.h"  // Escape: also right for XML attributes
#include "reports/text_report.h"
#include "verification/collision_matrix.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

std::string_view ReasonName(PairReason reason) {
  switch (reason) {
    case PairReason::kAdjacent:
      return "Adjacent";
    case PairReason::kAlways:
      return "Always";
    case PairReason::kDefault:
      return "Default";
    case PairReason::kNever:
      return "Never";
    case PairReason::kChecked:
      return "checked";
  }
  return "checked";
}


std::string RenderSrdf(const CollisionMatrix& matrix) {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<robot name=\"" + html::Escape(matrix.robot_name) + "\">\n";
  for (const ClassifiedPair& pair : matrix.pairs) {
    if (pair.reason == PairReason::kChecked) continue;
    out += "  <disable_collisions link1=\"" + html::Escape(pair.link_a) + "\" link2=\"" +
           html::Escape(pair.link_b) + "\" reason=\"" + std::string(ReasonName(pair.reason)) +
           "\"/>\n";
  }
  out += "</robot>\n";
  return out;
}

std::string RenderSummary(const CollisionMatrix& matrix, double seconds) {
  std::size_t count[5] = {};
  for (const ClassifiedPair& pair : matrix.pairs) ++count[static_cast<int>(pair.reason)];
  std::ostringstream out;
  out << "robot `" << matrix.robot_name << "`: " << matrix.links_with_geometry
      << " links with geometry, " << matrix.pairs.size() << " pairs\n\n"
      << "| reason | pairs |\n|---|---:|\n";
  for (PairReason reason : {PairReason::kAdjacent, PairReason::kAlways, PairReason::kDefault,
                            PairReason::kNever, PairReason::kChecked}) {
    out << "| " << ReasonName(reason) << " | " << count[static_cast<int>(reason)] << " |\n";
  }
  const double checks =
      static_cast<double>(matrix.sampled_pairs) * static_cast<double>(matrix.samples);
  char timing[128];
  std::snprintf(timing, sizeof timing, "%.2f s with loading: %.0f pairs/s", seconds,
                seconds > 0 ? checks / seconds : 0.0);
  out << "\n"
      << count[static_cast<int>(PairReason::kChecked)] << " pairs left to check; "
      << matrix.sampled_pairs << " pairs sampled in " << matrix.samples
      << " random configurations (seed " << matrix.seed << "); " << timing << "\n";
  return out.str();
}

}  // namespace

bool ParseCountOption(std::string_view flag, std::string_view text, std::uint64_t min,
                      std::uint64_t& value, std::ostream& err) {
  std::uint64_t parsed = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, parsed);
  if (ec == std::errc::result_out_of_range) {
    err << "lightrocks: error: `" << flag << " " << text << "`: the number is too large\n";
    return false;
  }
  if (text.empty() || ec != std::errc() || ptr != end) {
    err << "lightrocks: error: `" << flag << " " << text << "`: expected a whole number\n";
    return false;
  }
  if (parsed < min) {
    err << "lightrocks: error: `" << flag << "` must be at least " << min << "\n";
    return false;
  }
  value = parsed;
  return true;
}

int RunRobotAcmCommand(const RobotAcmCommandOptions& options, std::ostream& out,
                       std::ostream& err) {
  CollisionMatrixOptions request;
  request.robot_urdf = options.robot;
  request.tool_urdf = options.tool;
  request.mount_link = options.mount;
  request.samples = options.samples;
  request.seed = options.seed;
  if (options.samples == 0) {
    err << "lightrocks: error: `--samples` must be at least 1\n";
    return 2;
  }
  if (options.tool.empty() != options.mount.empty()) {
    err << "lightrocks: error: `--tool` and `--mount` go together: the tool is mounted on a "
           "link of the robot\n";
    return 2;
  }
  for (const std::string& file : {options.robot, options.tool}) {
    std::error_code ec;
    if (!file.empty() && !fs::is_regular_file(file, ec)) {
      err << "lightrocks: error: cannot read `" << file << "`\n";
      return 2;
    }
  }
  for (const std::string& package : options.packages) {
    const auto eq = package.find('=');
    if (eq == std::string::npos || eq == 0) {
      err << "lightrocks: error: `--package " << package << "`: expected NAME=DIR\n";
      return 2;
    }
    request.packages.push_back({package.substr(0, eq), package.substr(eq + 1)});
  }

  SourceManager sources;
  DiagnosticSink sink;
  const auto start = std::chrono::steady_clock::now();
  const std::optional<CollisionMatrix> matrix = ComputeCollisionMatrix(request, sources, sink);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!sink.diagnostics().empty()) {
    err << RenderText(sink.diagnostics(), sources, {options.color}) << SummaryLine(sink.diagnostics()) << "\n";
  }
  const bool errors =
      std::any_of(sink.diagnostics().begin(), sink.diagnostics().end(),
                  [](const Diagnostic& d) { return d.severity == Severity::kError; });
  if (!matrix) return 1;

  const std::string srdf = RenderSrdf(*matrix);
  const std::string summary = RenderSummary(*matrix, seconds);
  if (options.output.empty()) {
    out << srdf;
    err << summary;
    return errors ? 1 : 0;
  }
  std::ofstream file(options.output, std::ios::binary | std::ios::trunc);
  file << srdf;
  if (!file) {
    err << "lightrocks: error: cannot write `" << options.output << "`\n";
    return 2;
  }
  out << summary << "wrote `" << options.output << "`\n";
  return errors ? 1 : 0;
}

}  // namespace lr
