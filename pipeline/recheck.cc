// Recheck (check.h): the check after an edit, re-doing only what the edit can change. An editor
// re-checks on every keystroke; on a library of thousands of models a whole check is hundreds of
// milliseconds, while an edit to one skill changes the findings of that skill and of the nets
// above it only.
//
// What makes the result exactly RunCheck's: a model's findings are a function of its own file
// and of the models its names resolved to (FileScope::used_models), as long as every name
// resolves as before — which holds while the symbol table declares the same models and
// interfaces. So the changed files are parsed again, the symbol table is built again (it is
// cheap) and compared, and the models that use a changed one, directly or through others, are
// resolved and analysed again with the others' results and findings taken over.
#include <algorithm>
#include <deque>

#include "analysis/net_analysis.h"
#include "analysis/resolve.h"
#include "frontend/overlays.h"
#include "pipeline/check.h"

namespace lr {
namespace {

// The models to resolve again: those of the changed files and every model that uses one of
// them, directly or through others (the reverse of Program::uses, closed transitively).
std::vector<bool> ModelsToRedo(const CheckRun& previous, const std::vector<std::size_t>& files) {
  const Program& program = *previous.program;
  const std::size_t count = program.infos().size();
  std::vector<std::vector<std::uint32_t>> used_by(count);
  for (std::size_t m = 0; m < count; ++m) {
    for (std::uint32_t used : program.uses()[m]) used_by[used].push_back(static_cast<std::uint32_t>(m));
  }
  std::vector<bool> redo(count, false);
  std::deque<std::uint32_t> queue;
  for (std::size_t file : files) {
    if (const ModelSymbol* model = previous.symbols->ModelOfFile(file)) {
      const auto index = static_cast<std::uint32_t>(model - previous.symbols->models().data());
      if (!redo[index]) {
        redo[index] = true;
        queue.push_back(index);
      }
    }
  }
  while (!queue.empty()) {
    const std::uint32_t model = queue.front();
    queue.pop_front();
    for (std::uint32_t user : used_by[model]) {
      if (!redo[user]) {
        redo[user] = true;
        queue.push_back(user);
      }
    }
  }
  return redo;
}

void Append(std::vector<Diagnostic>& to, const std::vector<Diagnostic>& from, auto keep) {
  for (const Diagnostic& d : from) {
    if (keep(d)) to.push_back(d);
  }
}

}  // namespace

std::unique_ptr<CheckRun> Recheck(const CheckRun& previous, const std::vector<ChangedFile>& changed,
                                  const CheckOptions& options) {
  if (previous.program == nullptr || previous.symbols == nullptr ||
      !previous.io_problems.empty()) {
    return RunCheck(options);
  }
  // The changed files by index; a text equal to what was checked is no change.
  std::map<std::string, std::size_t, std::less<>> index_of_path;
  for (std::size_t i = 0; i < previous.models.files.size(); ++i) {
    index_of_path.emplace(SourceOverlays::Key(previous.models.files[i].display_path), i);
  }
  std::vector<ChangedText> texts;
  for (const ChangedFile& change : changed) {
    const auto it = index_of_path.find(SourceOverlays::Key(change.path));
    if (it == index_of_path.end() || it->second == previous.workcell_file) return RunCheck(options);
    const LoadedFile& file = previous.models.files[it->second];
    if (file.id != kNoFile && previous.models.sources.file(file.id).text() == change.text) continue;
    texts.push_back({it->second, change.text});
  }

  auto run = std::make_unique<CheckRun>();
  DiagnosticSink load_sink(options.error_limit);
  std::optional<ModelSet> models =
      ReloadFiles(previous.models, texts, LoadOptions().max_file_bytes, options.parse_cache, load_sink);
  if (!models) return RunCheck(options);
  run->models = std::move(*models);
  run->io_problems = run->models.io_problems;

  std::vector<std::size_t> changed_files;
  std::vector<bool> file_changed(run->models.sources.size(), false);
  for (const ChangedText& text : texts) {
    changed_files.push_back(text.file_index);
    file_changed[run->models.files[text.file_index].id] = true;
  }

  // The symbol table: the previous one with the changed files' trees when they declare what they
  // did (most edits), which keeps its name indexes; built again otherwise. A model defined twice
  // involving a changed file is left to Build, which reports it.
  DiagnosticSink symbol_sink(options.error_limit);
  const auto touches_changed = [&](const Diagnostic& d) {
    if (d.span.valid() && file_changed[d.span.file]) return true;
    return std::any_of(d.notes.begin(), d.notes.end(), [&](const DiagnosticNote& note) {
      return note.span.valid() && file_changed[note.span.file];
    });
  };
  std::optional<SymbolTable> updated;
  if (std::none_of(previous.phases.symbols.begin(), previous.phases.symbols.end(), touches_changed)) {
    updated = SymbolTable::Update(*previous.symbols, run->models, changed_files, symbol_sink);
  }
  if (updated) {
    run->symbols = std::make_unique<SymbolTable>(std::move(*updated));
    run->phases.symbols = previous.phases.symbols;
  } else {
    run->symbols = std::make_unique<SymbolTable>(SymbolTable::Build(run->models, symbol_sink));
    if (!run->symbols->SameDeclarations(*previous.symbols)) return RunCheck(options);
  }
  const std::vector<bool> redo = ModelsToRedo(previous, changed_files);
  std::vector<bool> file_redone(run->models.sources.size(), false);
  for (std::size_t m = 0; m < redo.size(); ++m) {
    if (redo[m]) file_redone[run->models.files[run->symbols->models()[m].file_index].id] = true;
  }
  auto in_file = [](const std::vector<bool>& files) {
    return [&files](const Diagnostic& d) { return d.span.valid() && files[d.span.file]; };
  };
  auto not_in_file = [](const std::vector<bool>& files) {
    return [&files](const Diagnostic& d) { return !d.span.valid() || !files[d.span.file]; };
  };

  run->phases.load = load_sink.Take();
  Append(run->phases.load, previous.phases.load, not_in_file(file_changed));
  Append(run->phases.symbols, symbol_sink.Take(), [](const Diagnostic&) { return true; });
  run->workcell_file = previous.workcell_file;
  if (previous.poses) run->poses = std::make_unique<std::map<std::string, Span>>(*previous.poses);

  // The resolution sees, as in a whole check, the findings of the phases before it (and the
  // others' findings, which decide whether a finding about their declarations is kept).
  DiagnosticSink sink(options.error_limit);
  sink.Adopt(run->phases.load);
  sink.Adopt(run->phases.symbols);
  std::vector<Diagnostic> kept;
  Append(kept, previous.phases.analysis, not_in_file(file_redone));
  sink.Adopt(kept);
  const std::size_t before_analysis = sink.diagnostics().size();
  ResolveOptions resolve;
  resolve.poses = run->poses.get();
  resolve.previous = previous.program.get();
  resolve.redo = &redo;
  run->program = std::make_unique<Program>(Resolve(run->models, *run->symbols, resolve, sink));
  run->nets = AnalyzeNets(*run->program, sink, previous.nets, redo);
  run->phases.analysis = std::move(kept);
  std::vector<Diagnostic> all = sink.Take();
  // A redone model may report about another file (a note's file is its own); what lies in a
  // file that was not redone is already among its taken-over findings.
  for (std::size_t i = before_analysis; i < all.size(); ++i) {
    if (in_file(file_redone)(all[i]) || !all[i].span.valid()) run->phases.analysis.push_back(all[i]);
  }
  SortDiagnostics(run->phases.analysis, run->models.sources);  // and no finding twice
  run->incremental = true;
  run->id = NextRunId();
  {
    auto step = std::make_shared<CheckRun::RecheckStep>();
    step->from = previous.id;
    step->files = changed_files;
    for (std::size_t m = 0; m < redo.size(); ++m) {
      if (redo[m]) step->files.push_back(run->symbols->models()[m].file_index);
    }
    // A long session's history is cut: what is derived from a run that many edits back is made
    // again rather than updated.
    constexpr std::size_t kMaxHistory = 64;
    if (previous.history != nullptr && previous.history->depth < kMaxHistory) {
      step->earlier = previous.history;
      step->depth = previous.history->depth + 1;
    }
    run->history = std::move(step);
  }
  run->models_rechecked = static_cast<std::size_t>(std::count(redo.begin(), redo.end(), true));

  std::vector<Diagnostic> findings = run->phases.load;
  findings.insert(findings.end(), run->phases.symbols.begin(), run->phases.symbols.end());
  findings.insert(findings.end(), run->phases.analysis.begin(), run->phases.analysis.end());
  ReportRequested(*run, std::move(findings), options);
  return run;
}

}  // namespace lr
