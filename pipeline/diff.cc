// `diff`: the two versions opened and checked, their files and models matched, their findings
// matched by fingerprint. The semantic comparison is in diff_semantic.cc.
#include "pipeline/diff.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <tuple>
#include <unordered_map>

#include "frontend/overlays.h"
#include "pipeline/internal/diff_session.h"
#include "reports/fingerprint.h"

namespace lr {
namespace internal {
namespace {

namespace fs = std::filesystem;

// The one form paths are compared in, as the loader's overlays compare them.
std::string Normal(const fs::path& path) { return SourceOverlays::Key(path.string()); }

std::string Relative(const std::string& path, const std::string& root) {
  return fs::path(Normal(path)).lexically_relative(root).generic_string();
}

std::string Join(const std::string& root, const std::string& relative) {
  return Normal((fs::path(root) / relative).string());
}

// Whether `path` (absolute) is a file or folder of the version.
bool Exists(const ModelTree& tree, const std::string& path) {
  if (const SourceOverlays* overlays = tree.overlays()) {
    if (overlays->Find(path) != nullptr || overlays->HoldsFolder(path)) return true;
  }
  std::error_code ec;
  return fs::exists(path, ec);
}

// The configuration of one version: `--config` read as if it lay at the version's root, else
// the version's own lightrocks.toml, else none.
bool ReadConfig(const DiffOptions& options, DiffSide& side, std::string& error) {
  std::optional<std::pair<std::string, std::string>> file;
  if (!options.config.empty()) {
    std::ifstream in(options.config, std::ios::binary);
    if (!in) {
      error = "configuration `" + options.config + "` does not exist";
      return false;
    }
    file = std::pair{
        side.tree->root() + "/lightrocks.toml",
        std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>())};
  } else {
    file = side.tree->FindConfig();
  }
  if (!file) return true;
  std::optional<Config> config = ParseConfig(file->first, file->second, error);
  if (!config) {
    // The error names the file in the temporary tree: name the version instead.
    const std::string shown = Relative(file->first, side.tree->top());
    for (std::size_t at = error.find(file->first); at != std::string::npos;
         at = error.find(file->first, at + shown.size())) {
      error.replace(at, file->first.size(), shown);
    }
    error = "`" + side.tree->spec() + "`: " + error;
    return false;
  }
  side.config = std::move(*config);
  return true;
}

// The check options of one version: the given paths where they exist in it, else the
// configured roots, else the whole root.
void PrepareCheck(const DiffOptions& options, ParseCache* cache, DiffSide& side) {
  const ModelTree& tree = *side.tree;
  CheckOptions& check = side.check;
  check.error_limit = options.error_limit;
  check.roots = side.config.roots;
  check.exclude = side.config.exclude;
  check.severity = side.config.severity;
  check.overlays = tree.overlays();
  check.parse_cache = cache;
  for (const std::string& path : options.paths) {
    const std::optional<std::string> absolute = tree.Locate(path);  // OpenVersions checked it
    if (absolute && Exists(tree, *absolute)) check.paths.push_back(*absolute);
  }
  if (options.paths.empty()) {
    check.paths =
        side.config.roots.empty() ? std::vector<std::string>{tree.root()} : side.config.roots;
  }
  if (!options.workcell.empty()) {
    const std::optional<std::string> absolute = tree.Locate(options.workcell);
    if (absolute && Exists(tree, *absolute)) {
      check.workcell = *absolute;
      side.workcell = *absolute;
    }
  }
}

// HEAD's check as BASE's re-checked (pipeline/check.h, Recheck) with the texts that changed,
// when both are revisions read under one path with the same options and the same model files:
// only the changed models and those above them are resolved and analysed again. Null when the
// versions differ in more than texts.
std::unique_ptr<CheckRun> Recheck(const DiffSide& base, const DiffSide& head) {
  const CheckOptions& a = base.check;
  const CheckOptions& b = head.check;
  if (!base.tree->in_memory() || !head.tree->in_memory() || base.tree->top() != head.tree->top() ||
      a.paths != b.paths || a.roots != b.roots || a.exclude != b.exclude ||
      a.severity != b.severity || a.workcell != b.workcell || a.error_limit != b.error_limit ||
      base.tree->model_paths() != head.tree->model_paths() || base.run->has_fatal_io_problem()) {
    return nullptr;
  }
  // The taught poses an SRDF adds are no text of a model: a changed SRDF is a whole check.
  if (base.tree->srdf_paths() != head.tree->srdf_paths()) return nullptr;
  for (const std::string& path : base.tree->srdf_paths()) {
    if (*base.tree->overlays()->Find(path) != *head.tree->overlays()->Find(path)) return nullptr;
  }
  std::vector<ChangedFile> changed;
  for (const LoadedFile& file : base.run->models.files) {
    const std::string* text = head.tree->overlays()->Find(file.display_path);
    if (text == nullptr) return nullptr;
    if (*text != base.run->models.sources.file(file.id).text())
      changed.push_back({file.display_path, *text});
  }
  return lr::Recheck(*base.run, changed, b);
}

// Where each loaded file and model of a checked version is.
void IndexVersion(DiffSide& side) {
  const ModelTree& tree = *side.tree;
  const std::vector<LoadedFile>& files = side.run->models.files;
  side.relative.reserve(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    side.relative.push_back(Relative(files[i].display_path, tree.root()));
    side.file_by_path.emplace(side.relative.back(), i);
  }
  for (const ModelSymbol& model : side.run->symbols->models()) {
    side.model_by_name.emplace(model.qualified_name, &model);
  }
}

DiffVersion VersionOf(const DiffSide& side) {
  DiffVersion version;
  version.spec = side.tree->spec();
  version.revision = side.tree->kind() == TreeKind::kRevision;
  version.commit = side.tree->commit();
  version.files = side.run->requested_files;
  for (const Diagnostic& d : side.run->diagnostics) {
    if (d.severity == Severity::kError) ++version.errors;
    if (d.severity == Severity::kWarning) ++version.warnings;
    if (d.severity == Severity::kNote) ++version.notes;
  }
  return version;
}

}  // namespace

bool IsNet(ast::ModelKind kind) {
  return kind == ast::ModelKind::kSkill || kind == ast::ModelKind::kTask ||
         kind == ast::ModelKind::kProcess;
}

bool OpenVersions(const DiffOptions& options, bool write_other_files, DiffSession& session) {
  session.options = options;
  DiffResult& result = session.result;
  result.werror = options.werror;
  session.temporary = TemporaryFolder::Create();
  if (!session.temporary) {
    result.problem = DiffProblem::kIo;
    result.problem_message = "cannot create a temporary folder (is TMPDIR a writable folder?)";
    return false;
  }
  // Without files on disk both revisions are read under one path, so that HEAD's check can
  // reuse BASE's syntax trees of every file whose text did not change.
  const std::string temporary = session.temporary->path();
  const std::string base_place = temporary + (write_other_files ? "/base" : "/tree");
  const std::string head_place = temporary + (write_other_files ? "/head" : "/tree");
  std::string error;
  TreeProblem problem = TreeProblem::kNone;
  session.base.tree = ModelTree::Open(options.base, options.repository, base_place,
                                      write_other_files, error, problem);
  if (session.base.tree) {
    session.head.tree = ModelTree::Open(options.head, options.repository, head_place,
                                        write_other_files, error, problem, session.base.tree.get());
  }
  if (!session.base.tree || !session.head.tree) {
    result.problem = problem == TreeProblem::kNoGit ? DiffProblem::kNoGit : DiffProblem::kVersion;
    result.problem_message = error;
    return false;
  }
  // A path of the command line must lie in both versions: elsewhere it would name the disk (a
  // revision's path outside the repository), not the version.
  std::vector<std::string> given = options.paths;
  if (!options.workcell.empty()) given.push_back(options.workcell);
  for (const DiffSide* side : {&session.base, &session.head}) {
    for (const std::string& path : given) {
      if (side->tree->Locate(path)) continue;
      result.problem = DiffProblem::kIo;
      result.problem_message = "`" + path + "` lies outside `" + side->tree->spec() + "`" +
                               (side->tree->kind() == TreeKind::kRevision
                                    ? " (its repository is `" + side->tree->repository_top() + "`)"
                                    : "");
      return false;
    }
  }
  for (DiffSide* side : {&session.base, &session.head}) {
    if (!ReadConfig(options, *side, error)) {
      result.problem = DiffProblem::kConfig;
      result.problem_message = error;
      return false;
    }
    // A folder beside a revision is read into memory at the revision's place too, so that
    // HEAD's check can re-check BASE's (the work tree against its last commit, say); its
    // configuration is then read again for the paths there.
    if (!write_other_files && side->tree->kind() == TreeKind::kFolder) {
      // What the check reads: the paths (a file's folder), the roots, the workcell's folder.
      std::vector<std::string> folders;
      const std::string root = side->tree->root();
      for (const std::string& path : options.paths) {
        const std::string absolute = *side->tree->Locate(path);
        std::error_code ec;
        const bool file = std::filesystem::is_regular_file(absolute, ec);
        const std::string relative = Relative(absolute, root);
        folders.push_back(file ? std::filesystem::path(relative).parent_path().string()
                               : relative);
      }
      for (const std::string& model_root : side->config.roots) {
        folders.push_back(Relative(model_root, root));
      }
      if (!options.workcell.empty()) {
        folders.push_back(
            std::filesystem::path(Relative(*side->tree->Locate(options.workcell), root))
                .parent_path()
                .string());
      }
      if (options.paths.empty() && side->config.roots.empty()) folders.push_back(".");
      for (std::string& folder : folders) {
        if (folder.empty()) folder = ".";
      }
      if (side->tree->ReadIntoMemory(folders, base_place, 64u << 20) &&
          !ReadConfig(options, *side, error)) {
        result.problem = DiffProblem::kConfig;
        result.problem_message = error;
        return false;
      }
    }
  }
  for (const std::string& path : given) {
    if (!Exists(*session.base.tree, *session.base.tree->Locate(path)) &&
        !Exists(*session.head.tree, *session.head.tree->Locate(path))) {
      result.problem = DiffProblem::kIo;
      result.problem_message =
          "`" + path + "` is in neither `" + options.base + "` nor `" + options.head + "`";
      return false;
    }
  }
  ParseCache shared;
  for (DiffSide* side : {&session.base, &session.head}) {
    if (write_other_files) {
      side->cache = std::make_unique<ParseCache>();
      PrepareCheck(options, side->cache.get(), *side);
    } else {
      PrepareCheck(options, &shared, *side);
    }
    if (side == &session.head) side->run = Recheck(session.base, session.head);
    if (side->run == nullptr) side->run = RunCheck(side->check);
    if (!write_other_files) side->check.parse_cache = nullptr;  // `shared` ends here
    IndexVersion(*side);
    for (const IoProblem& problem : side->run->io_problems) {
      if (!problem.fatal) continue;
      result.problem = DiffProblem::kIo;
      result.problem_message = "`" + side->tree->spec() + "`: " + problem.message;
      // Paths of a revision are in the temporary tree: show them from its top.
      const std::string top = side->tree->top() + "/";
      for (std::size_t at = result.problem_message.find(top); at != std::string::npos;
           at = result.problem_message.find(top, at)) {
        result.problem_message.erase(at, top.size());
      }
      return false;
    }
  }
  result.base = VersionOf(session.base);
  result.head = VersionOf(session.head);
  result.thresholds = session.head.config.diff;
  // Shown as HEAD has it, or as BASE had it when the change removed it.
  for (const DiffSide* side : {&session.head, &session.base}) {
    if (side->workcell.empty() || !result.workcell.empty()) continue;
    result.workcell = side->Shown(Relative(side->workcell, side->tree->root()));
  }
  return true;
}

namespace {

const ModelSymbol* ModelOfFile(const DiffSide& side, std::size_t index) {
  return side.run->symbols->ModelOfFile(index);
}

std::string_view TextOf(const DiffSide& side, std::size_t index) {
  return side.run->models.sources.file(side.run->models.files[index].id).text();
}

// Pairs BASE's files with HEAD's (session.base_to_head); returns HEAD's paired paths.
std::set<std::string> MatchFiles(DiffSession& session) {
  DiffSide& base = session.base;
  DiffSide& head = session.head;
  // Files: git's rename detection between two revisions, then the same path, then a model of the
  // same qualified name in a file of another path (moved between roots, or between folders).
  std::map<std::string, std::string> renames;
  if (base.tree->kind() == TreeKind::kRevision && head.tree->kind() == TreeKind::kRevision) {
    for (const auto& [from, to] :
         GitRenames(base.tree->repository_top(), base.tree->commit(), head.tree->commit())) {
      renames[Relative(Join(base.tree->top(), from), base.tree->root())] =
          Relative(Join(head.tree->top(), to), head.tree->root());
    }
  }
  std::set<std::string> mapped_heads;
  for (std::size_t i = 0; i < base.relative.size(); ++i) {
    const std::string& from = base.relative[i];
    auto renamed = renames.find(from);
    const std::string& to = renamed == renames.end() ? from : renamed->second;
    if (head.file_by_path.contains(to) && !mapped_heads.contains(to)) {
      session.base_to_head[from] = to;
      mapped_heads.insert(to);
    }
  }
  for (std::size_t i = 0; i < base.relative.size(); ++i) {
    if (session.base_to_head.contains(base.relative[i])) continue;
    const ModelSymbol* model = ModelOfFile(base, i);
    if (model == nullptr) continue;
    auto other = head.model_by_name.find(model->qualified_name);
    if (other == head.model_by_name.end()) continue;
    const std::string& to = head.relative[other->second->file_index];
    if (mapped_heads.insert(to).second) session.base_to_head[base.relative[i]] = to;
  }
  return mapped_heads;
}

// The files and models that changed (result.files, models; session.changed_*, base_of).
void ListChanges(DiffSession& session, const std::set<std::string>& mapped_heads) {
  DiffSide& base = session.base;
  DiffSide& head = session.head;
  DiffResult& result = session.result;
  auto model_change = [&](ModelChangeKind kind, const DiffSide& side, std::size_t index,
                          const ModelSymbol* previous) {
    const ModelSymbol* model = ModelOfFile(side, index);
    if (model == nullptr) return;
    ModelChange change;
    change.kind = kind;
    change.model_kind = model->kind;
    change.name = model->qualified_name;
    if (previous != nullptr && previous->qualified_name != model->qualified_name) {
      change.previous_name = previous->qualified_name;
    }
    change.path = side.Shown(side.relative[index]);
    result.models.push_back(std::move(change));
  };
  for (std::size_t i = 0; i < base.relative.size(); ++i) {
    auto it = session.base_to_head.find(base.relative[i]);
    if (it == session.base_to_head.end()) {
      result.files.push_back({FileChangeKind::kRemoved, base.Shown(base.relative[i]), "", true});
      model_change(ModelChangeKind::kRemoved, base, i, nullptr);
      if (const ModelSymbol* model = ModelOfFile(base, i)) session.changed_base.insert(model);
      continue;
    }
    const std::size_t j = head.file_by_path.at(it->second);
    const ModelSymbol* before = ModelOfFile(base, i);
    const ModelSymbol* after = ModelOfFile(head, j);
    if (before != nullptr && after != nullptr) session.base_of[after] = before;
    const bool text_changed = TextOf(base, i) != TextOf(head, j);
    const bool renamed = it->first != it->second;
    if (!text_changed && !renamed) continue;
    result.files.push_back({renamed ? FileChangeKind::kRenamed : FileChangeKind::kModified,
                            base.Shown(it->first), head.Shown(it->second), text_changed});
    const bool name_changed =
        before != nullptr && after != nullptr && before->qualified_name != after->qualified_name;
    if (!text_changed && !name_changed) {
      if (renamed) model_change(ModelChangeKind::kRenamed, head, j, before);
      continue;
    }
    model_change(renamed || name_changed ? ModelChangeKind::kRenamed : ModelChangeKind::kModified,
                 head, j, before);
    if (before != nullptr) session.changed_base.insert(before);
    if (after != nullptr) session.changed_head.insert(after);
  }
  for (std::size_t j = 0; j < head.relative.size(); ++j) {
    if (mapped_heads.contains(head.relative[j])) continue;
    result.files.push_back({FileChangeKind::kAdded, "", head.Shown(head.relative[j]), true});
    model_change(ModelChangeKind::kAdded, head, j, nullptr);
    if (const ModelSymbol* model = ModelOfFile(head, j)) session.changed_head.insert(model);
  }
  auto path_of = [](const FileChange& change) {
    return change.head_path.empty() ? change.base_path : change.head_path;
  };
  std::sort(result.files.begin(), result.files.end(),
            [&](const FileChange& a, const FileChange& b) { return path_of(a) < path_of(b); });
  std::sort(result.models.begin(), result.models.end(),
            [](const ModelChange& a, const ModelChange& b) { return a.name < b.name; });
}

// What the change reaches (session.reached_*, result.reached).
void FindReached(DiffSession& session) {
  DiffSide& base = session.base;
  DiffSide& head = session.head;
  DiffResult& result = session.result;
  // What the change reaches: everything above a changed model in HEAD, and what used a changed
  // or removed model in BASE (a net that lost a node is changed itself, so it is seeded too).
  std::map<const ModelSymbol*, const ModelSymbol*> head_of;
  for (const auto& [after, before] : session.base_of) head_of[before] = after;
  base.users = UsersOf(base.program());
  head.users = UsersOf(head.program());
  session.reached_base = UsersClosure(base.users, session.changed_base);
  std::set<const ModelSymbol*> seeds = session.changed_head;
  for (const ModelSymbol* model : session.reached_base) {
    if (auto it = head_of.find(model); it != head_of.end()) seeds.insert(it->second);
  }
  session.reached_head = UsersClosure(head.users, seeds);
  for (const ModelSymbol* model : session.reached_head) {
    if (auto it = session.base_of.find(model); it != session.base_of.end()) {
      session.reached_base.insert(it->second);
    }
  }

  // The blast radius, as the reviewer reads it: what is reached without being changed.
  constexpr std::size_t kMostThrough = 100;
  std::map<const ModelSymbol*, std::set<std::string>> through;
  if (session.changed_head.size() <= kMostThrough) {
    for (const ModelSymbol* changed : session.changed_head) {
      for (const ModelSymbol* user : UsersClosure(head.users, {changed})) {
        if (user != changed) through[user].insert(changed->qualified_name);
      }
    }
  }
  for (const ModelSymbol* model : session.reached_head) {
    if (session.changed_head.contains(model) || model->kind == ast::ModelKind::kClassDiagram ||
        model->kind == ast::ModelKind::kWorkcell) {
      continue;
    }
    ReachedModel reached;
    reached.kind = model->kind;
    reached.name = model->qualified_name;
    if (auto it = through.find(model); it != through.end()) {
      reached.through.assign(it->second.begin(), it->second.end());
    }
    reached.top_level = !head.users.contains(model);
    result.reached.push_back(std::move(reached));
  }
  std::sort(result.reached.begin(), result.reached.end(),
            [](const ReachedModel& a, const ReachedModel& b) { return a.name < b.name; });
}

}  // namespace

void CompareModels(DiffSession& session) {
  ListChanges(session, MatchFiles(session));
  FindReached(session);
}

namespace {

// One finding of one version, with what it is matched by.
struct Keyed {
  const DiffSide* side = nullptr;
  const Diagnostic* finding = nullptr;
  std::string path;     // as shown in HEAD (a BASE file's renamed path)
  std::string line;     // its first line's text, trimmed
  std::string message;  // without the folders the versions were read from
  std::string fingerprint;
  bool matched = false;
};

class FindingMatcher {
 public:
  explicit FindingMatcher(DiffSession& session) : session_(session) {}
  void Run();

 private:
  std::vector<Keyed> KeyAll(const DiffSide& side, bool is_base);
  std::string RelativeOf(const DiffSide& side, FileId file);
  void Add(FindingState state, const Keyed& keyed, const Keyed* before);
  Span Remap(const DiffSide& side, Span span);

  DiffSession& session_;
  std::map<std::pair<const DiffSide*, FileId>, std::string> relative_;
  std::map<std::pair<const DiffSide*, FileId>, FileId> remapped_;
};

std::string FindingMatcher::RelativeOf(const DiffSide& side, FileId file) {
  auto [it, inserted] = relative_.try_emplace({&side, file});
  if (inserted)
    it->second = Relative(side.run->models.sources.file(file).path(), side.tree->root());
  return it->second;
}

std::vector<Keyed> FindingMatcher::KeyAll(const DiffSide& side, bool is_base) {
  std::vector<Keyed> all;
  const SourceManager& sources = side.run->models.sources;
  const std::string root = side.tree->root() + "/";
  const std::string top = side.tree->top() + "/";
  for (const Diagnostic& d : side.run->diagnostics) {
    Keyed keyed;
    keyed.side = &side;
    keyed.finding = &d;
    keyed.message = d.message;
    for (const std::string& folder : {root, top}) {
      for (std::size_t at = keyed.message.find(folder); at != std::string::npos;
           at = keyed.message.find(folder, at)) {
        keyed.message.erase(at, folder.size());
      }
    }
    if (d.span.valid()) {
      std::string relative = RelativeOf(side, d.span.file);
      if (is_base) {
        if (auto it = session_.base_to_head.find(relative); it != session_.base_to_head.end()) {
          relative = it->second;
        }
      }
      keyed.path = session_.head.Shown(relative);
      const SourceFile& file = sources.file(d.span.file);
      keyed.line = std::string(TrimBlanks(file.Line(file.Locate(d.span.begin).line)));
    }
    // As `check` fingerprints it, with the path HEAD shows (a renamed file's new one).
    keyed.fingerprint =
        Fingerprint(d.code, d.span.valid() ? &keyed.path : nullptr, keyed.line, keyed.message);
    all.push_back(std::move(keyed));
  }
  return all;
}

Span FindingMatcher::Remap(const DiffSide& side, Span span) {
  if (!span.valid()) return span;
  auto [it, inserted] = remapped_.try_emplace({&side, span.file});
  if (inserted) {
    const SourceFile& file = side.run->models.sources.file(span.file);
    it->second = session_.result.sources.Add(side.Shown(RelativeOf(side, span.file)),
                                             std::string(file.text()));
  }
  span.file = it->second;
  return span;
}

void FindingMatcher::Add(FindingState state, const Keyed& keyed, const Keyed* before) {
  auto remap = [&](const Keyed& from) {
    Diagnostic d = *from.finding;
    d.span = Remap(*from.side, d.span);
    for (DiagnosticNote& note : d.notes) note.span = Remap(*from.side, note.span);
    for (WitnessStep& step : d.witness) step.span = Remap(*from.side, step.span);
    if (d.fix) d.fix->span = Remap(*from.side, d.fix->span);
    return d;
  };
  FindingChange change;
  change.state = state;
  change.finding = remap(keyed);
  if (before != nullptr) change.before = remap(*before);
  change.fingerprint = keyed.fingerprint;
  session_.result.findings.push_back(std::move(change));
}

void FindingMatcher::Run() {
  std::vector<Keyed> base = KeyAll(session_.base, true);
  std::vector<Keyed> head = KeyAll(session_.head, false);
  // Unchanged: the same fingerprint (as many times as both have it).
  std::unordered_multimap<std::string, std::size_t> by_fingerprint;
  for (std::size_t i = 0; i < base.size(); ++i) by_fingerprint.emplace(base[i].fingerprint, i);
  std::vector<std::pair<std::size_t, std::size_t>> unchanged, updated;
  for (std::size_t j = 0; j < head.size(); ++j) {
    auto [begin, end] = by_fingerprint.equal_range(head[j].fingerprint);
    for (auto it = begin; it != end; ++it) {
      if (base[it->second].matched) continue;
      base[it->second].matched = head[j].matched = true;
      unchanged.emplace_back(it->second, j);
      break;
    }
  }
  // Updated: the same code in the same file, on a line of the same text (the message changed,
  // a probability in it say) or with the same message (the line was edited).
  auto pair_by = [&](auto key) {
    std::multimap<decltype(key(base[0])), std::size_t> left;
    for (std::size_t i = 0; i < base.size(); ++i) {
      if (!base[i].matched) left.emplace(key(base[i]), i);
    }
    for (std::size_t j = 0; j < head.size(); ++j) {
      if (head[j].matched) continue;
      auto it = left.find(key(head[j]));
      if (it == left.end()) continue;
      base[it->second].matched = head[j].matched = true;
      updated.emplace_back(it->second, j);
      left.erase(it);
    }
  };
  if (!base.empty()) {
    pair_by([](const Keyed& k) {
      return std::make_tuple(k.finding->code, k.path, k.line, k.finding->span.valid());
    });
    pair_by([](const Keyed& k) {
      return std::make_tuple(k.finding->code, k.path, k.message, k.finding->span.valid());
    });
  }
  for (std::size_t j = 0; j < head.size(); ++j) {
    if (!head[j].matched) Add(FindingState::kNew, head[j], nullptr);
  }
  for (const auto& [i, j] : updated) Add(FindingState::kUpdated, head[j], &base[i]);
  for (std::size_t i = 0; i < base.size(); ++i) {
    if (!base[i].matched) Add(FindingState::kAbsent, base[i], nullptr);
  }
  for (const auto& [i, j] : unchanged) Add(FindingState::kUnchanged, head[j], nullptr);

  // Each group by file, position, code and message.
  DiffResult& result = session_.result;
  auto key = [&](const FindingChange& change) {
    const Diagnostic& d = change.finding;
    std::string path;
    LineCol at{};
    if (d.span.valid()) {
      const SourceFile& file = result.sources.file(d.span.file);
      path = file.path();
      at = file.Locate(d.span.begin);
    }
    return std::make_tuple(static_cast<int>(change.state), path, at.line, at.column,
                           static_cast<int>(d.code), d.message);
  };
  std::stable_sort(result.findings.begin(), result.findings.end(),
                   [&](const FindingChange& a, const FindingChange& b) { return key(a) < key(b); });
}

}  // namespace

void CompareFindings(DiffSession& session) {
  // Counted again: a later phase (the kinematic comparison) added its findings to the runs.
  session.result.base = VersionOf(session.base);
  session.result.head = VersionOf(session.head);
  FindingMatcher(session).Run();
}

}  // namespace internal

DiffResult RunDiff(const DiffOptions& options) {
  internal::DiffSession session;
  if (internal::OpenVersions(options, false, session)) {
    internal::CompareModels(session);
    internal::CompareSemantics(session);
    internal::CompareFindings(session);
  }
  return std::move(session.result);
}

}  // namespace lr
