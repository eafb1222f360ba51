#include "frontend/loader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>
#include <thread>

#include "frontend/overlays.h"
#include "frontend/parser.h"

namespace lr {
namespace fs = std::filesystem;
namespace {

struct FoundFile {
  fs::path display;   // what we show
  fs::path absolute;  // lexically normal absolute path, the identity of the file
};

fs::path AbsoluteNormal(const fs::path& path) {
  std::error_code ec;
  fs::path absolute = fs::absolute(path, ec);
  if (ec) absolute = path;
  return absolute.lexically_normal();
}

std::string DisplayString(const fs::path& path) {
  std::string text = path.lexically_normal().generic_string();
  if (text.size() > 1 && text.back() == '/') text.pop_back();
  return text.empty() ? "." : text;
}

bool IsUnder(const fs::path& file, const fs::path& folder) {
  auto f = file.begin();
  for (auto d = folder.begin(); d != folder.end(); ++d, ++f) {
    if (d->empty()) continue;  // trailing separator
    if (f == file.end() || *f != *d) return false;
  }
  return true;
}

bool IsIdentifier(std::string_view text) {
  if (text.empty()) return false;
  auto start = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (!start(text[0])) return false;
  return std::all_of(text.begin(), text.end(),
                     [&](char c) { return start(c) || (c >= '0' && c <= '9'); });
}

// True if `file`, found while searching `start`, is excluded.
bool Excluded(const std::vector<std::string>& patterns, const fs::path& start,
              const fs::path& file) {
  const std::string path = file.generic_string();
  for (const std::string& pattern : patterns) {
    if (!GlobMatch(pattern, path)) continue;
    // `dir/**` does not exclude what the user pointed at inside `dir`.
    if (pattern.size() > 3 && pattern.ends_with("/**") &&
        IsUnder(start, fs::path(pattern.substr(0, pattern.size() - 3)))) {
      continue;
    }
    return true;
  }
  return false;
}

std::string TooLargeError(std::uintmax_t size, std::size_t max_bytes) {
  return "is " + std::to_string(size >> 20) + " MiB; model files are limited to " +
         std::to_string(max_bytes >> 20) + " MiB";
}

// One open, one fstat and (for a file of the size fstat gave) two reads, into the text itself:
// stdio's buffer per file, the copy out of it and the stats before it were over a quarter of a
// check of the 10,000-model library.
bool ReadFile(const fs::path& path, std::size_t max_bytes, std::string& text,
              std::string& error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    error = !ec && size > max_bytes ? TooLargeError(size, max_bytes) : "cannot be opened";
    return false;
  }
  struct ::stat info {};
  // The size is a hint (the file may change or be a pipe): read to the end whatever it says.
  std::size_t hint = 0;
  if (::fstat(fd, &info) == 0 && S_ISREG(info.st_mode)) {
    const auto size = static_cast<std::uintmax_t>(info.st_size);
    if (size > max_bytes) {
      ::close(fd);
      error = TooLargeError(size, max_bytes);
      return false;
    }
    hint = static_cast<std::size_t>(size);
  }
  text.clear();
  // Room for one byte more than the hint, so that the read that finds the end finds no data.
  text.resize(S_ISREG(info.st_mode) ? hint + 1 : 4096);
  std::size_t used = 0;
  bool failed = false;
  for (;;) {
    if (used == text.size()) {
      if (used > max_bytes) break;
      text.resize(std::min(text.size() * 2, max_bytes + 1));
    }
    const ::ssize_t n = ::read(fd, text.data() + used, text.size() - used);
    if (n < 0) {
      if (errno == EINTR) continue;
      failed = true;
      break;
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  ::close(fd);
  text.resize(used);
  if (failed) {
    error = "cannot be read";
    return false;
  }
  if (text.size() > max_bytes) {
    error = "is larger than " + std::to_string(max_bytes >> 20) + " MiB";
    return false;
  }
  return true;
}

// The files the loader sees: the overlays, over the disk unless LoadOptions::use_disk is false.
class FileView {
 public:
  FileView(const SourceOverlays* overlays, bool disk)
      : overlays_(overlays != nullptr && !overlays->empty() ? overlays : nullptr), disk_(disk) {}

  // As fs::status(path, ec).type(): symbolic links on disk are followed.
  fs::file_type Type(const fs::path& path, std::error_code& ec) const {
    ec.clear();
    if (overlays_ != nullptr) {
      const std::string key = SourceOverlays::Key(path.native());
      if (overlays_->Find(key) != nullptr) return fs::file_type::regular;
      if (overlays_->HoldsFolder(key)) return fs::file_type::directory;
    }
    if (!disk_) {
      ec = std::make_error_code(std::errc::no_such_file_or_directory);
      return fs::file_type::not_found;
    }
    return fs::status(path, ec).type();
  }
  bool IsFolder(const fs::path& path) const {
    std::error_code ec;
    return Type(path, ec) == fs::file_type::directory;
  }
  bool IsFile(const fs::path& path) const {
    std::error_code ec;
    return Type(path, ec) == fs::file_type::regular;
  }

  // The identity of a folder for loop detection: its canonical path on disk, else (a folder only
  // overlays make) its absolute normal path.
  fs::path Canonical(const fs::path& folder, std::error_code& ec) const {
    ec.clear();
    if (disk_) {
      fs::path canonical = fs::canonical(folder, ec);
      if (!ec) return canonical;
    }
    if (overlays_ != nullptr && overlays_->HoldsFolder(folder.native())) {
      ec.clear();
      return fs::path(SourceOverlays::Key(folder.native()));
    }
    if (!ec) ec = std::make_error_code(std::errc::no_such_file_or_directory);
    return {};
  }

  // The model files and the folders in `folder`, unsorted: those on disk, then those overlays
  // add. An overlay file stands in for a disk entry of the same name, even a folder. False, with
  // `error`, when the folder cannot be listed and no overlay lies in it.
  bool List(const fs::path& folder, std::vector<fs::path>& files, std::vector<fs::path>& folders,
            std::vector<IoProblem>& problems, std::error_code& error) const {
    error.clear();
    const bool overlaid = overlays_ != nullptr && overlays_->HoldsFolder(folder.native());
    if (disk_) {
      std::error_code ec;
      fs::directory_iterator it(folder, ec);
      if (ec && !overlaid) {
        error = ec;
        return false;
      }
      for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
        const fs::path& path = it->path();
        // The entry knows its type from the listing; only a symbolic link is looked up (and
        // followed), so a folder of files costs no stat per file.
        std::error_code status_ec;
        const bool is_folder = it->is_directory(status_ec);
        const bool is_file = !is_folder && !status_ec && it->is_regular_file(status_ec);
        if (status_ec) {
          if (IsModelFileName(path.filename().string())) {
            problems.push_back({"cannot read `" + DisplayString(path) + "`: " +
                                    status_ec.message(),
                                false});
          }
          continue;
        }
        if (is_folder) {
          folders.push_back(path);
        } else if (is_file && IsModelFileName(path.filename().string())) {
          files.push_back(path);
        }
      }
      if (ec && !overlaid) error = ec;
    }
    if (overlaid) {
      for (const SourceOverlays::Entry& entry : overlays_->List(folder.native())) {
        const fs::path path = folder / entry.name;
        if (entry.is_folder) {
          if (std::find(folders.begin(), folders.end(), path) == folders.end()) {
            folders.push_back(path);
          }
        } else if (IsModelFileName(entry.name)) {
          std::erase(folders, path);
          if (std::find(files.begin(), files.end(), path) == files.end()) files.push_back(path);
        }
      }
    }
    return !error;
  }

  // The text of `path`, at most `max_bytes`; false with `error` (a phrase) when there is none.
  bool Read(const fs::path& path, std::size_t max_bytes, std::string& text,
            std::string& error) const {
    if (overlays_ != nullptr) {
      if (const std::string* overlay = overlays_->Find(path.native())) {
        if (overlay->size() > max_bytes) {
          error = TooLargeError(overlay->size(), max_bytes);
          return false;
        }
        text = *overlay;
        return true;
      }
    }
    if (!disk_) {
      error = "cannot be opened";
      return false;
    }
    return ReadFile(path, max_bytes, text, error);
  }

 private:
  const SourceOverlays* overlays_;  // null when there are none
  bool disk_;
};

// Walks `folder` without recursion, following symbolic links to folders but never into a folder
// it has already entered (by its canonical path), so a symlink loop ends.
void Discover(const FileView& view, const fs::path& display_root,
              const std::vector<std::string>& exclude, std::vector<FoundFile>& found,
              std::vector<IoProblem>& problems) {
  const fs::path start = AbsoluteNormal(display_root);
  std::set<fs::path> entered;
  std::vector<fs::path> stack{display_root};
  while (!stack.empty()) {
    const fs::path folder = stack.back();
    stack.pop_back();
    std::error_code ec;
    const fs::path canonical = view.Canonical(folder, ec);
    if (ec) {
      problems.push_back({"cannot read folder `" + DisplayString(folder) + "`: " + ec.message(),
                          true});
      continue;
    }
    if (!entered.insert(canonical).second) {
      problems.push_back({"folder `" + DisplayString(folder) +
                              "` leads back to a folder already searched (symbolic link loop); "
                              "not followed",
                          false});
      continue;
    }
    std::vector<fs::path> files;
    std::vector<fs::path> folders;
    if (!view.List(folder, files, folders, problems, ec)) {
      problems.push_back({"cannot read folder `" + DisplayString(folder) + "`: " + ec.message(),
                          true});
      if (files.empty() && folders.empty()) continue;
    }
    std::sort(files.begin(), files.end());
    std::sort(folders.begin(), folders.end(), std::greater<>());  // stack: pop in name order
    // A listed name has no `.` or `..` part: the folder's absolute path, made once, joined
    // with it is the file's absolute normal path (one working-folder lookup per folder).
    const fs::path folder_absolute = files.empty() ? fs::path() : AbsoluteNormal(folder);
    for (const fs::path& file : files) {
      const fs::path absolute = folder_absolute / file.filename();
      if (!Excluded(exclude, start, absolute)) found.push_back({file, absolute});
    }
    for (const fs::path& sub : folders) stack.push_back(sub);
  }
}

// The root a lone file implies: the ancestor folder that makes its folder match its package.
fs::path InferRoot(const fs::path& file, const ast::ModelFile& parsed) {
  fs::path folder = file.parent_path();
  if (!parsed.package) return folder;
  fs::path candidate = folder;
  const auto& parts = parsed.package->parts;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    if (candidate.filename() != it->name) return folder;
    candidate = candidate.parent_path();
  }
  return candidate;
}

// The tree of `source` (file `id`) and the parser's findings, from `cache` when it holds this
// text, else parsed and stored there.
void ParseThroughCache(const SourceFile& source, FileId id, std::uint32_t error_limit,
                       ParseCache* cache, std::shared_ptr<const ast::ModelFile>& ast,
                       std::vector<Diagnostic>& diagnostics) {
  // The key needs the working folder for a relative path: only made when there is a cache.
  const std::string key = cache != nullptr ? SourceOverlays::Key(source.path()) : std::string();
  if (cache != nullptr) {
    if (auto entry = cache->Find(key, id, source.text(), error_limit)) {
      ast = entry->ast;
      diagnostics = entry->diagnostics;
      return;
    }
  }
  DiagnosticSink file_sink(error_limit);
  ast = std::make_shared<const ast::ModelFile>(Parse(source, id, file_sink));
  diagnostics = file_sink.Take();
  if (cache != nullptr) {
    auto entry = std::make_shared<ParseCache::Entry>();
    entry->id = id;
    entry->error_limit = error_limit;
    entry->text = std::string(source.text());
    entry->ast = ast;
    entry->diagnostics = diagnostics;
    cache->Store(key, std::move(entry));
  }
}

void CheckFileLayout(LoadedFile& loaded, DiagnosticSink& sink) {
  const ast::ModelFile& file = *loaded.ast;
  const fs::path path(loaded.display_path);
  // LR006: package against folder.
  const std::string declared = file.package ? file.package->ToString() : std::string();
  if (declared != loaded.folder_package) {
    auto as_folder = [](std::string package) {
      std::replace(package.begin(), package.end(), '.', '/');
      return package;
    };
    const std::string where =
        loaded.folder_package.empty()
            ? "the model root `" + loaded.root + "`"
            : "folder `" + as_folder(loaded.folder_package) + "` of the model root `" +
                  loaded.root + "`";
    Span span = Span{loaded.id, 0, 0};
    if (file.package) span = file.package->span;
    else if (file.has_model()) span = file.model_name()->span;
    Diagnostic& d = sink.Report(
        Code::LR006, span,
        file.package ? "package `" + declared + "` does not match the file's place: it lies in " +
                           where
                     : "file declares no package but lies in " + where);
    bool valid_package = true;
    std::size_t part_begin = 0;
    while (!loaded.folder_package.empty() && part_begin <= loaded.folder_package.size()) {
      std::size_t dot = loaded.folder_package.find('.', part_begin);
      if (dot == std::string::npos) dot = loaded.folder_package.size();
      valid_package = valid_package && IsIdentifier(std::string_view(loaded.folder_package)
                                                        .substr(part_begin, dot - part_begin));
      part_begin = dot + 1;
    }
    if (!valid_package) {
      d.notes.push_back({"a package is formed from the folder names, and `" +
                             as_folder(loaded.folder_package) + "` has a name that is not an "
                             "identifier",
                         Span{}});
    } else if (loaded.folder_package.empty()) {
      d.help = "remove the `package` line, or move the file into the folder `" +
               as_folder(declared) + "` under the root";
    } else if (file.package) {
      d.help = "write `package " + loaded.folder_package + ";`";
      d.fix = Fix{file.package->span, loaded.folder_package,
                  "write `package " + loaded.folder_package + ";`"};
    } else {
      d.help = "add `package " + loaded.folder_package + ";` as the first line";
      d.fix = Fix{Span{loaded.id, 0, 0}, "package " + loaded.folder_package + ";\n",
                  "add `package " + loaded.folder_package + ";`"};
    }
  }
  // LR005: model name and kind against the file name.
  if (!file.has_model()) return;
  const ast::Identifier& name = *file.model_name();
  if (name.name.empty()) return;  // a syntax error already said what is missing
  const std::string stem = path.stem().string();
  const std::string extension = path.extension().string();
  const ast::ModelKind kind = *file.kind();
  if (stem != name.name) {
    Diagnostic& d = sink.Report(
        Code::LR005, name.span,
        std::string(Spelling(kind)) + " `" + name.name + "` is in file `" +
            path.filename().string() + "`; a model's file is named after the model");
    // The models that use it know it by its file's name (docs/decisions.md), so renaming the
    // model is the edit that agrees with them: the help proposes it first, and the fix makes it.
    if (IsIdentifier(stem) && KeywordKind(stem) == TokenKind::kIdentifier) {
      d.help = "rename the model to `" + stem + "` (the models that use it know it by its " +
               "file's name), or the file to `" + name.name + std::string(FileExtension(kind)) +
               "`";
      d.fix = Fix{name.span, stem, "rename the model to `" + stem + "`"};
    } else {
      d.help = "rename the file to `" + name.name + std::string(FileExtension(kind)) + "`";
    }
  } else if (extension != FileExtension(kind)) {
    Diagnostic& d = sink.Report(Code::LR005, name.span,
                                "file `" + path.filename().string() + "` holds " +
                                    (kind == ast::ModelKind::kAction ? "an " : "a ") +
                                    std::string(Spelling(kind)) + "; its file name ends in `" +
                                    std::string(FileExtension(kind)) + "`");
    d.help = "rename the file to `" + name.name + std::string(FileExtension(kind)) + "`";
  }
}

}  // namespace

bool GlobMatch(std::string_view pattern, std::string_view path) {
  // Iterative matcher with backtracking points for `*` (within a part) and `**` (across parts).
  std::size_t p = 0, s = 0;
  std::size_t star_p = std::string_view::npos, star_s = 0;
  bool star_crosses = false;
  while (s < path.size()) {
    if (p + 1 < pattern.size() && pattern[p] == '*' && pattern[p + 1] == '*') {
      p += 2;
      if (p < pattern.size() && pattern[p] == '/') ++p;
      star_p = p;
      star_s = s;
      star_crosses = true;
      continue;
    }
    if (p < pattern.size() && pattern[p] == '*') {
      ++p;
      star_p = p;
      star_s = s;
      star_crosses = false;
      continue;
    }
    if (p < pattern.size() && (pattern[p] == path[s] || (pattern[p] == '?' && path[s] != '/'))) {
      ++p;
      ++s;
      continue;
    }
    if (star_p != std::string_view::npos && (star_crosses || path[star_s] != '/')) {
      p = star_p;
      s = ++star_s;
      continue;
    }
    return false;
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool IsModelFileName(std::string_view filename) {
  const auto dot = filename.rfind('.');
  if (dot == std::string_view::npos || dot == 0) return false;
  return ast::ModelKindForExtension(filename.substr(dot)).has_value();
}

const LoadedFile* ModelSet::FindByPath(std::string_view display_path) const {
  for (const LoadedFile& file : files) {
    if (file.display_path == display_path) return &file;
  }
  return nullptr;
}

auto LoadModels(const LoadOptions& options, DiagnosticSink& sink) -> ModelSet {
  ModelSet set;
  const FileView view(options.overlays, options.use_disk);
  struct Request {
    fs::path display;
    fs::path absolute;
    bool is_folder;
  };
  std::vector<Request> requests;
  for (const std::string& path : options.paths) {
    std::error_code ec;
    const fs::file_type type = view.Type(path, ec);
    if (ec || type == fs::file_type::not_found || type == fs::file_type::none) {
      set.io_problems.push_back({"`" + path + "` does not exist", true});
      continue;
    }
    const bool is_folder = type == fs::file_type::directory;
    requests.push_back({fs::path(path), AbsoluteNormal(path), is_folder});
    if (!is_folder && !IsModelFileName(fs::path(path).filename().string())) {
      set.io_problems.push_back({"`" + path +
                                     "` is not a model file (expected one of .cd, .action, "
                                     ".skill, .task, .process, .workcell)",
                                 true});
      requests.pop_back();
    }
  }

  // Roots: given, else the requested folders (lone files get theirs after parsing).
  struct Root {
    fs::path display;
    fs::path absolute;
  };
  std::vector<Root> roots;
  for (const std::string& root : options.roots) {
    if (!view.IsFolder(root)) {
      set.io_problems.push_back({"model root `" + root + "` is not a folder", true});
      continue;
    }
    roots.push_back({fs::path(root), AbsoluteNormal(root)});
  }
  if (options.roots.empty()) {
    for (const Request& request : requests) {
      if (request.is_folder) roots.push_back({request.display, request.absolute});
    }
  }

  // An excluded `dir/**` is not excluded when the user points at something inside it: then the
  // whole folder is what they are working on, including the siblings its models refer to.
  std::vector<std::string> exclude;
  for (const std::string& pattern : options.exclude) {
    const std::string absolute = AbsoluteNormal(pattern).generic_string();
    const bool folder_pattern = absolute.size() > 3 && absolute.ends_with("/**");
    const fs::path folder = folder_pattern ? fs::path(absolute.substr(0, absolute.size() - 3))
                                           : fs::path();
    const bool inside = folder_pattern &&
                        std::any_of(requests.begin(), requests.end(), [&](const Request& r) {
                          return IsUnder(r.absolute, folder);
                        });
    if (!inside) exclude.push_back(absolute);
  }
  // Every file under a root or a request, once.
  std::vector<FoundFile> found;
  std::set<fs::path> searched;
  for (const Root& root : roots) {
    if (searched.insert(root.absolute).second) Discover(view, root.display, exclude, found, set.io_problems);
  }
  for (const Request& request : requests) {
    if (request.is_folder) {
      if (searched.insert(request.absolute).second) {
        Discover(view, request.display, exclude, found, set.io_problems);
      }
    } else {
      found.push_back({request.display, request.absolute});
    }
  }
  for (const std::string& extra : options.extra_files) {
    if (!view.IsFile(extra)) {
      set.io_problems.push_back({"`" + extra + "` does not exist", true});
      continue;
    }
    found.push_back({fs::path(extra), AbsoluteNormal(extra)});
  }
  std::set<fs::path> seen;
  std::vector<FoundFile> unique;
  for (FoundFile& file : found) {
    if (seen.insert(file.absolute).second) unique.push_back(std::move(file));
  }

  // Read and parse in parallel: each file gets its own sink, merged in file order afterwards,
  // so the result does not depend on the schedule.
  struct Parsed {
    bool ok = false;
    std::string error;
    std::shared_ptr<const ast::ModelFile> ast;
    std::vector<Diagnostic> diagnostics;
  };
  std::vector<Parsed> parsed(unique.size());
  const FileId first_id = set.sources.Reserve(unique.size());
  {
    std::atomic<std::size_t> next{0};
    auto work = [&]() {
      for (std::size_t i = next++; i < unique.size(); i = next++) {
        std::string text;
        Parsed& result = parsed[i];
        result.ok = view.Read(unique[i].display, options.max_file_bytes, text, result.error);
        const auto id = static_cast<FileId>(first_id + i);
        set.sources.Fill(id, DisplayString(unique[i].display),
                         result.ok ? std::move(text) : std::string());
        if (!result.ok) continue;
        ParseThroughCache(set.sources.file(id), id, sink.error_limit(), options.parse_cache,
                          result.ast, result.diagnostics);
      }
    };
    // Starting a thread costs about as much as parsing a small file: a few files (an editor's
    // check, a fuzzer's input) are parsed on this thread alone.
    // The core count is read once: glibc reads it from sysfs on every call, which cost a tenth
    // of a fuzzer's check of one small input.
    constexpr std::size_t kFilesPerWorker = 16;
    static const unsigned cores = std::clamp<unsigned>(std::thread::hardware_concurrency(), 1, 8);
    const unsigned workers = static_cast<unsigned>(
        std::min<std::size_t>(cores, (unique.size() + kFilesPerWorker - 1) / kFilesPerWorker));
    std::vector<std::thread> threads;
    for (unsigned w = 1; w < workers && w < unique.size(); ++w) threads.emplace_back(work);
    work();
    for (std::thread& thread : threads) thread.join();
  }

  for (std::size_t index = 0; index < unique.size(); ++index) {
    const FoundFile& file = unique[index];
    Parsed& result = parsed[index];
    LoadedFile loaded;
    loaded.id = static_cast<FileId>(first_id + index);
    loaded.display_path = set.sources.file(loaded.id).path();
    loaded.requested = std::any_of(requests.begin(), requests.end(), [&](const Request& r) {
      return r.is_folder ? IsUnder(file.absolute, r.absolute) : r.absolute == file.absolute;
    });
    if (!result.ok) {
      const std::string& error = result.error;
      if (error.find("limited") != std::string::npos || error.find("larger") != std::string::npos) {
        sink.Report(Code::LR001, Span{loaded.id, 0, 0},
                    "file `" + loaded.display_path + "` " + error + "; it was not read");
      } else {
        set.io_problems.push_back({"`" + loaded.display_path + "` " + error, true});
      }
      auto empty = std::make_shared<ast::ModelFile>();
      empty->file = loaded.id;
      loaded.ast = std::move(empty);
      set.files.push_back(std::move(loaded));
      continue;
    }
    loaded.ast = std::move(result.ast);
    sink.Adopt(std::move(result.diagnostics));

    // The root this file lies under: the deepest one containing it.
    const Root* best = nullptr;
    for (const Root& root : roots) {
      if (IsUnder(file.absolute, root.absolute) &&
          (best == nullptr ||
           std::distance(root.absolute.begin(), root.absolute.end()) >
               std::distance(best->absolute.begin(), best->absolute.end()))) {
        best = &root;
      }
    }
    fs::path root_display;
    fs::path root_absolute;
    if (best != nullptr) {
      root_display = best->display;
      root_absolute = best->absolute;
    } else {
      const fs::path inferred = InferRoot(file.absolute, *loaded.ast);
      root_absolute = inferred;
      root_display = inferred.lexically_relative(AbsoluteNormal(".")) ;
      if (root_display.empty() || root_display.begin()->string() == "..") root_display = inferred;
      roots.push_back({root_display, root_absolute});
    }
    loaded.root = DisplayString(root_display);
    const fs::path relative_folder =
        file.absolute.parent_path().lexically_relative(root_absolute);
    std::string package;
    for (const fs::path& part : relative_folder) {
      const std::string piece = part.string();
      if (piece.empty() || piece == ".") continue;
      if (!package.empty()) package += '.';
      package += piece;
    }
    loaded.folder_package = package;
    CheckFileLayout(loaded, sink);
    set.files.push_back(std::move(loaded));
  }
  for (const Root& root : roots) set.roots.push_back(DisplayString(root.display));
  if (options.parse_cache != nullptr) {
    std::vector<std::string> paths;
    paths.reserve(set.files.size());
    for (const LoadedFile& file : set.files) paths.push_back(SourceOverlays::Key(file.display_path));
    options.parse_cache->Retain(paths);
  }
  return set;
}

std::optional<ModelSet> ReloadFiles(const ModelSet& previous, const std::vector<ChangedText>& changed,
                                    std::size_t max_file_bytes, ParseCache* parse_cache,
                                    DiagnosticSink& sink) {
  auto package_of = [](const ast::ModelFile& file) {
    return file.package ? file.package->ToString() : std::string();
  };
  ModelSet set = previous;
  for (const ChangedText& change : changed) {
    if (change.file_index >= set.files.size() || change.text.size() > max_file_bytes) {
      return std::nullopt;
    }
    LoadedFile& file = set.files[change.file_index];
    if (file.id == kNoFile) return std::nullopt;
    set.sources.Replace(file.id, change.text);
    std::shared_ptr<const ast::ModelFile> tree;
    std::vector<Diagnostic> diagnostics;
    ParseThroughCache(set.sources.file(file.id), file.id, sink.error_limit(), parse_cache, tree,
                      diagnostics);
    if (package_of(*tree) != package_of(*file.ast)) return std::nullopt;
    file.ast = std::move(tree);
    sink.Adopt(std::move(diagnostics));
    CheckFileLayout(file, sink);
  }
  return set;
}

std::shared_ptr<const ParseCache::Entry> ParseCache::Find(const std::string& path, FileId id,
                                                          std::string_view text,
                                                          std::uint32_t error_limit) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = entries_.find(path);
  if (it == entries_.end() || it->second->id != id || it->second->error_limit != error_limit ||
      it->second->text != text) {
    return nullptr;
  }
  return it->second;
}

void ParseCache::Store(const std::string& path, std::shared_ptr<const Entry> entry) {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_[path] = std::move(entry);
}

void ParseCache::Retain(const std::vector<std::string>& paths) {
  const std::set<std::string, std::less<>> keep(paths.begin(), paths.end());
  std::lock_guard<std::mutex> lock(mutex_);
  std::erase_if(entries_, [&](const auto& entry) { return keep.count(entry.first) == 0; });
}

std::size_t ParseCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

}  // namespace lr
