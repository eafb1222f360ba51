#include "lsp/workspace.h"

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

namespace lr::lsp {
namespace fs = std::filesystem;

const LoadedFile* Snapshot::FileAt(std::string_view path) const {
  if (run == nullptr) return nullptr;
  const auto it = file_of_path->find(SourceOverlays::Key(path));
  return it == file_of_path->end() ? nullptr : &run->models.files[it->second];
}

std::string Snapshot::PathOf(FileId id) const {
  if (run == nullptr || id >= run->models.sources.size()) return {};
  return SourceOverlays::Key(run->models.sources.file(id).path());
}

const LineIndex& Snapshot::Lines(FileId id) const {
  std::lock_guard<std::mutex> lock(lines_mutex_);
  std::unique_ptr<LineIndex>& lines = lines_[id];
  if (lines == nullptr) lines = std::make_unique<LineIndex>(run->models.sources.file(id).text());
  return *lines;
}

void Workspace::Configure(const WorkspaceSettings& settings, std::string& error) {
  settings_ = settings;
  config_ = Config{};
  roots_.clear();
  workcell_.clear();
  error.clear();
  if (!settings.folder.empty()) {
    const fs::path toml = fs::path(settings.folder) / "lightrocks.toml";
    std::error_code ec;
    if (fs::is_regular_file(toml, ec)) {
      if (std::optional<Config> config = LoadConfig(toml.string(), error)) config_ = *config;
    }
    for (const std::string& root : config_.roots) roots_.push_back(SourceOverlays::Key(root));
    if (roots_.empty()) roots_.push_back(SourceOverlays::Key(settings.folder));
  }
  if (!settings.workcell.empty()) {
    const fs::path cell(settings.workcell);
    workcell_ = SourceOverlays::Key(
        (cell.is_absolute() || settings.folder.empty() ? cell : fs::path(settings.folder) / cell)
            .string());
  }
}

bool Workspace::InRoots(std::string_view path) const {
  const std::string key = SourceOverlays::Key(path);
  if (key == workcell_) return true;
  for (const std::string& root : roots_) {
    if (key.size() > root.size() && key.compare(0, root.size(), root) == 0 &&
        (root.back() == '/' || key[root.size()] == '/')) {
      return true;
    }
  }
  return false;
}

std::optional<std::vector<ChangedFile>> Workspace::EditsSince(const Snapshot& previous,
                                                               const SourceOverlays& overlays) const {
  std::vector<ChangedFile> edits;
  for (const auto& [path, text] : overlays.entries()) {
    const std::string* before = previous.overlays.Find(path);
    if (before == nullptr) {
      // Opened since: a file of the roots read from disk before, or a new file of its own.
      if (!InRoots(path)) return std::nullopt;
    } else if (*before == text) {
      continue;
    }
    edits.push_back({path, text});
  }
  for (const auto& [path, text] : previous.overlays.entries()) {
    if (overlays.Find(path) != nullptr) continue;
    // Closed since: the file is what the disk has again.
    if (!InRoots(path)) return std::nullopt;
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream disk;
    disk << in.rdbuf();
    edits.push_back({path, disk.str()});
  }
  return edits;
}

std::unique_ptr<Snapshot> Workspace::Check(const std::map<std::string, Document>& documents,
                                           std::uint64_t generation,
                                           const Snapshot* previous) const {
  auto snapshot = std::make_unique<Snapshot>();
  snapshot->generation = generation;
  CheckOptions options;
  options.roots = roots_;
  std::error_code ec;
  for (const std::string& root : roots_) {
    // A configured root that does not exist yet is no reason to check nothing at all.
    if (fs::is_directory(root, ec)) options.paths.push_back(root);
  }
  for (const auto& [path, document] : documents) {
    if (!IsModelFileName(fs::path(path).filename().string())) continue;
    snapshot->overlays.Set(path, document.text);
    snapshot->versions[path] = document.version;
    if (!InRoots(path)) options.paths.push_back(path);
  }
  options.exclude = config_.exclude;
  options.severity = config_.severity;
  options.workcell = workcell_;
  options.overlays = &snapshot->overlays;
  options.parse_cache = parse_cache_.get();
  const std::optional<std::vector<ChangedFile>> edits =
      previous == nullptr || previous->run == nullptr ? std::nullopt
                                                      : EditsSince(*previous, snapshot->overlays);
  if (edits) {
    snapshot->run = Recheck(*previous->run, *edits, options);
  } else {
    snapshot->run = RunCheck(options);
  }
  if (snapshot->run->incremental) {
    snapshot->file_of_path = previous->file_of_path;  // the same files
    snapshot->derived.lineage = previous->derived.lineage;  // its symbol index can be updated
  } else {
    auto file_of_path = std::make_shared<Snapshot::FileOfPath>();
    const std::vector<LoadedFile>& files = snapshot->run->models.files;
    for (std::size_t i = 0; i < files.size(); ++i) (*file_of_path)[snapshot->PathOf(files[i].id)] = i;
    snapshot->file_of_path = std::move(file_of_path);
  }
  return snapshot;
}

}  // namespace lr::lsp
