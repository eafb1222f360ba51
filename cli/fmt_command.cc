#include <algorithm>
#include <fstream>
#include <ostream>

#include "cli/commands.h"
#include "cli/unified_diff.h"
#include "frontend/printer.h"
#include "reports/text_report.h"

namespace lr {

int RunFmtCommand(const FmtCommandOptions& options, std::ostream& out, std::ostream& err) {
  DiagnosticSink sink;
  LoadOptions load;
  load.paths = options.paths;
  ModelSet models = LoadModels(load, sink);
  for (const IoProblem& problem : models.io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (std::any_of(models.io_problems.begin(), models.io_problems.end(),
                  [](const IoProblem& p) { return p.fatal; })) {
    return 2;
  }
  // Only syntax problems stop formatting; naming and package findings are `check`'s business.
  std::vector<Diagnostic> syntax;
  std::vector<bool> broken(models.sources.size(), false);
  for (Diagnostic& d : sink.Take()) {
    if (d.code == Code::LR001 || d.code == Code::LR002 || d.code == Code::LR003 ||
        d.code == Code::LR004) {
      if (d.span.valid()) broken[d.span.file] = true;
      syntax.push_back(std::move(d));
    }
  }
  SortDiagnostics(syntax, models.sources);
  if (!syntax.empty()) err << RenderText(syntax, models.sources, {options.color});

  int status = syntax.empty() ? 0 : 1;
  std::size_t requested = 0, differing = 0;
  for (const LoadedFile& file : models.files) requested += file.requested ? 1 : 0;
  for (const LoadedFile& file : models.files) {
    if (!file.requested || broken[file.id]) continue;
    const SourceFile& source = models.sources.file(file.id);
    const std::string formatted = PrintModelFile(*file.ast, source);
    const bool differs = formatted != source.text();
    if (options.check) {
      // The change `--write` would make, as a patch: `patch -p0` applies it.
      if (differs) {
        out << UnifiedDiff(source.text(), formatted, file.display_path, file.display_path);
        ++differing;
        status = 1;
      }
    } else if (options.write) {
      if (differs) {
        std::ofstream stream(file.display_path, std::ios::binary | std::ios::trunc);
        stream << formatted;
        if (!stream) {
          err << "lightrocks: error: cannot write `" << file.display_path << "`\n";
          return 2;
        }
        out << "formatted " << file.display_path << "\n";
      }
    } else {
      if (requested > 1) out << "==> " << file.display_path << " <==\n";
      out << formatted;
    }
  }
  if (differing > 0) {
    err << "lightrocks: " << differing << (differing == 1 ? " file is" : " files are")
        << " not in canonical layout; `lightrocks fmt --write` rewrites "
        << (differing == 1 ? "it" : "them") << "\n";
  }
  return status;
}

}  // namespace lr
