#include "pipeline/git_tree.h"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <system_error>

#include "frontend/loader.h"
#include "frontend/overlays.h"

extern char** environ;

namespace lr {
namespace {

namespace fs = std::filesystem;

// Closes a descriptor once.
struct Fd {
  int fd = -1;
  ~Fd() { Close(); }
  void Close() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

std::string TrimNewline(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

// The one form paths are compared in, as the loader's overlays compare them.
std::string Normal(const fs::path& path) { return SourceOverlays::Key(path.string()); }

bool IsHexCommit(std::string_view text) {
  if (text.size() != 40 && text.size() != 64) return false;
  for (const char c : text) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

// A MoveIt SRDF: `check --workcell` reads its group states as taught poses (LR109), through the
// overlays, so a version in memory holds them too.
bool IsSrdf(std::string_view name) { return name.ends_with(".srdf"); }

// One entry of `git ls-tree -r -z`: "MODE TYPE OID\tPATH".
struct TreeEntry {
  std::string mode;
  std::string oid;
  std::string path;
};

std::vector<TreeEntry> ParseLsTree(std::string_view out) {
  std::vector<TreeEntry> entries;
  std::size_t begin = 0;
  while (begin < out.size()) {
    std::size_t end = out.find('\0', begin);
    if (end == std::string_view::npos) end = out.size();
    const std::string_view record = out.substr(begin, end - begin);
    begin = end + 1;
    const std::size_t tab = record.find('\t');
    if (tab == std::string_view::npos) continue;
    const std::string_view head = record.substr(0, tab);
    const std::size_t first = head.find(' ');
    const std::size_t second = head.find(' ', first + 1);
    if (first == std::string_view::npos || second == std::string_view::npos) continue;
    if (head.substr(first + 1, second - first - 1) != "blob") continue;  // submodules
    entries.push_back({std::string(head.substr(0, first)), std::string(head.substr(second + 1)),
                       std::string(record.substr(tab + 1))});
  }
  return entries;
}

// Splits the output of `git cat-file --batch` ("OID blob SIZE\nBYTES\n" per object) into the
// objects' texts, in request order; false when it is not that.
bool ParseBatch(const std::string& out, std::size_t count, std::vector<std::string>& texts) {
  std::size_t at = 0;
  texts.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t line_end = out.find('\n', at);
    if (line_end == std::string::npos) return false;
    const std::string header = out.substr(at, line_end - at);
    const std::size_t space = header.rfind(' ');
    if (space == std::string::npos || header.find(" missing") != std::string::npos) return false;
    char* end = nullptr;
    const unsigned long long size = std::strtoull(header.c_str() + space + 1, &end, 10);
    at = line_end + 1;
    if (at + size > out.size()) return false;
    texts.push_back(out.substr(at, size));
    at += size + 1;  // the object and its newline
  }
  return true;
}

}  // namespace

ProcessResult RunProcess(const std::vector<std::string>& argv, const std::string& input) {
  ProcessResult result;
  if (argv.empty()) return result;
  int in_pipe[2], out_pipe[2], err_pipe[2];
  if (::pipe2(in_pipe, O_CLOEXEC) != 0) return result;
  Fd in_read{in_pipe[0]}, in_write{in_pipe[1]};
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) return result;
  Fd out_read{out_pipe[0]}, out_write{out_pipe[1]};
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) return result;
  Fd err_read{err_pipe[0]}, err_write{err_pipe[1]};

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_read.fd, STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out_write.fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_write.fd, STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return result;
  in_read.Close();
  out_write.Close();
  err_write.Close();

  // A child that exits before reading all its input must not end this process with SIGPIPE:
  // the signal is blocked for this thread while it writes, and a pending one is taken back.
  sigset_t pipe_signal, old_mask;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old_mask);
  // Write the input and read both outputs at once, so that neither side waits for the other
  // with a full pipe.
  std::size_t written = 0;
  if (input.empty()) in_write.Close();
  if (in_write.fd >= 0) ::fcntl(in_write.fd, F_SETFL, O_NONBLOCK);
  char buffer[65536];
  while (out_read.fd >= 0 || err_read.fd >= 0) {
    pollfd fds[3];
    nfds_t count = 0;
    int in_index = -1, out_index = -1, err_index = -1;
    if (in_write.fd >= 0) {
      in_index = static_cast<int>(count);
      fds[count++] = {in_write.fd, POLLOUT, 0};
    }
    if (out_read.fd >= 0) {
      out_index = static_cast<int>(count);
      fds[count++] = {out_read.fd, POLLIN, 0};
    }
    if (err_read.fd >= 0) {
      err_index = static_cast<int>(count);
      fds[count++] = {err_read.fd, POLLIN, 0};
    }
    if (::poll(fds, count, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (in_index >= 0 && fds[in_index].revents != 0) {
      const ssize_t n = ::write(in_write.fd, input.data() + written, input.size() - written);
      if (n > 0) written += static_cast<std::size_t>(n);
      if ((n < 0 && errno != EAGAIN && errno != EINTR) || written == input.size()) in_write.Close();
    }
    auto drain = [&](int index, Fd& fd, std::string& into) {
      if (index < 0 || fds[index].revents == 0) return;
      const ssize_t n = ::read(fd.fd, buffer, sizeof buffer);
      if (n > 0) {
        into.append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
        fd.Close();
      }
    };
    drain(out_index, out_read, result.out);
    drain(err_index, err_read, result.err);
  }
  // Closed before the wait: a child still writing (after a failed poll) then ends with EPIPE
  // instead of waiting for a reader forever.
  in_write.Close();
  out_read.Close();
  err_read.Close();
  const timespec no_wait{0, 0};
  while (sigtimedwait(&pipe_signal, nullptr, &no_wait) > 0) {
  }
  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.started = true;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

std::optional<GitCheckout> FindGitCheckout(const std::string& folder, std::string* why) {
  const ProcessResult r =
      RunProcess({"git", "-C", folder, "rev-parse", "--show-toplevel", "--show-prefix"});
  if (!r.started || r.exit_code != 0) {
    // "fatal: detected dubious ownership in repository …" says more than "no repository".
    if (why != nullptr && r.started) *why = TrimNewline(r.err.substr(0, r.err.find('\n')));
    return std::nullopt;
  }
  const std::size_t newline = r.out.find('\n');
  if (newline == std::string::npos) return std::nullopt;
  GitCheckout checkout;
  checkout.top = r.out.substr(0, newline);
  checkout.prefix = TrimNewline(r.out.substr(newline + 1));
  if (checkout.top.empty()) return std::nullopt;
  return checkout;
}

std::optional<std::string> ResolveCommit(const std::string& top, const std::string& revision) {
  if (revision.empty() || revision.front() == '-') return std::nullopt;
  const ProcessResult r = RunProcess({"git", "-C", top, "rev-parse", "--verify", "--quiet",
                                      "--end-of-options", revision + "^{commit}"});
  if (!r.started || r.exit_code != 0) return std::nullopt;
  std::string commit = TrimNewline(r.out);
  if (!IsHexCommit(commit)) return std::nullopt;
  return commit;
}

std::map<std::string, std::string> GitRenames(const std::string& top, const std::string& base,
                                              const std::string& head) {
  std::map<std::string, std::string> renames;
  // `--no-color`: a `color.ui = always` of the user's configuration would colour the statuses.
  const ProcessResult r =
      RunProcess({"git", "-C", top, "diff", "--no-color", "--no-ext-diff", "--no-textconv",
                  "--name-status", "-z", "-M", base, head});
  if (!r.started || r.exit_code != 0) return renames;
  // "R087\0old\0new\0", "M\0path\0", …
  std::vector<std::string> fields;
  std::size_t begin = 0;
  while (begin < r.out.size()) {
    std::size_t end = r.out.find('\0', begin);
    if (end == std::string::npos) end = r.out.size();
    fields.push_back(r.out.substr(begin, end - begin));
    begin = end + 1;
  }
  for (std::size_t i = 0; i < fields.size();) {
    const std::string& status = fields[i];
    const bool two_paths = !status.empty() && (status[0] == 'R' || status[0] == 'C');
    if (two_paths && i + 2 < fields.size() && status[0] == 'R') {
      renames[fields[i + 1]] = fields[i + 2];
    }
    i += two_paths ? 3 : 2;
  }
  return renames;
}

std::unique_ptr<TemporaryFolder> TemporaryFolder::Create() {
  // TMPDIR naming no folder is a null folder here, not the exception temp_directory_path throws.
  std::error_code ec;
  const fs::path temporary = fs::temp_directory_path(ec);
  if (ec) return nullptr;
  std::string pattern = (temporary / "lightrocks-diff-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) return nullptr;
  return std::unique_ptr<TemporaryFolder>(new TemporaryFolder(pattern));
}

TemporaryFolder::~TemporaryFolder() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::unique_ptr<ModelTree> ModelTree::Open(const std::string& spec, const std::string& repository,
                                           const std::string& place, bool write_other_files,
                                           std::string& error, TreeProblem& problem,
                                           const ModelTree* reuse) {
  problem = TreeProblem::kNone;
  std::unique_ptr<ModelTree> tree(new ModelTree());
  tree->spec_ = spec;
  std::error_code ec;
  if (!spec.empty() && fs::is_directory(spec, ec)) {
    tree->kind_ = TreeKind::kFolder;
    tree->root_ = Normal(spec);
    tree->top_ = tree->root_;
    const std::string shown = fs::path(spec).lexically_normal().generic_string();
    if (shown != "." && shown != "./") {
      tree->display_prefix_ = shown.back() == '/' ? shown : shown + "/";
    }
    return tree;
  }
  const std::string from = repository.empty() ? std::string(".") : repository;
  std::string why;
  const std::optional<GitCheckout> checkout = FindGitCheckout(from, &why);
  if (!checkout && !RunProcess({"git", "--version"}).started) {
    error = "`" + spec +
            "` is no folder, and git, which would read it as a revision, cannot be "
            "run (is it on PATH?)";
    problem = TreeProblem::kNoGit;
    return nullptr;
  }
  if (!checkout) {
    const bool plain = why.empty() || why.find("not a git repository") != std::string::npos;
    error = "`" + spec + "` is no folder, and `" + from +
            "` is in no git repository whose revision it could be" +
            (plain ? std::string() : " (git: " + why + ")");
    problem = TreeProblem::kNotAVersion;
    return nullptr;
  }
  const std::optional<std::string> commit = ResolveCommit(checkout->top, spec);
  if (!commit) {
    error = "`" + spec + "` is neither a folder nor a revision of the git repository at `" +
            checkout->top + "`";
    problem = TreeProblem::kNotAVersion;
    return nullptr;
  }
  tree->kind_ = TreeKind::kRevision;
  tree->in_memory_ = true;
  tree->commit_ = *commit;
  tree->repository_top_ = checkout->top;
  if (!tree->ReadRevision(*checkout, place, write_other_files, reuse, error)) {
    problem = TreeProblem::kUnreadable;
    return nullptr;
  }
  return tree;
}

bool ModelTree::ReadRevision(const GitCheckout& checkout, const std::string& place,
                             bool write_other_files, const ModelTree* reuse, std::string& error) {
  // An empty folder: the revision's model files are found there only in memory, and nothing on
  // disk can be mistaken for them.
  top_ = Normal(place);
  std::error_code ec;
  fs::create_directories(top_, ec);
  if (ec || !fs::is_empty(top_, ec)) {
    if (write_other_files || ec) {
      error = "cannot read revision `" + spec_ + "` into `" + top_ + "`";
      return false;
    }
  }
  root_ = Normal(fs::path(top_) / checkout.prefix);

  const ProcessResult listing =
      RunProcess({"git", "-C", checkout.top, "ls-tree", "-r", "-z", "--full-tree", commit_});
  if (!listing.started || listing.exit_code != 0) {
    error = "cannot list revision `" + spec_ + "`: " + TrimNewline(listing.err);
    return false;
  }
  std::vector<TreeEntry> entries = ParseLsTree(listing.out);
  std::erase_if(entries,
                [](const TreeEntry& entry) { return entry.path.find('\n') != std::string::npos; });
  // Folders that hold no model file exist only on disk (a model root that is still empty): as
  // empty folders, so that the version has them too.
  std::set<std::string> folders;
  for (const TreeEntry& entry : entries) {
    for (fs::path folder = fs::path(entry.path).parent_path(); !folder.empty();
         folder = folder.parent_path()) {
      if (!folders.insert(folder.generic_string()).second) break;
    }
  }
  std::erase_if(entries, [&](const TreeEntry& entry) {
    const std::string name = fs::path(entry.path).filename().string();
    return !IsModelFileName(name) && !IsSrdf(name) && name != "lightrocks.toml" &&
           !write_other_files;
  });
  // Blobs `reuse` read already (the other revision's, most of them when a change is small) are
  // taken from it; git reads the others, all at once.
  std::vector<std::string> texts(entries.size());
  std::vector<std::size_t> wanted;
  std::string request;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (reuse != nullptr) {
      auto it = reuse->blobs_.find(entries[i].path);
      if (it != reuse->blobs_.end() && it->second.first == entries[i].oid) {
        texts[i] = *it->second.second;
        continue;
      }
    }
    wanted.push_back(i);
    request += entries[i].oid + "\n";
  }
  if (!wanted.empty()) {
    const ProcessResult blobs =
        RunProcess({"git", "-C", checkout.top, "cat-file", "--batch", "--buffer"}, request);
    std::vector<std::string> read;
    if (!blobs.started || blobs.exit_code != 0 || !ParseBatch(blobs.out, wanted.size(), read)) {
      error = "cannot read the files of revision `" + spec_ + "`: " + TrimNewline(blobs.err);
      return false;
    }
    for (std::size_t k = 0; k < wanted.size(); ++k) texts[wanted[k]] = std::move(read[k]);
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const TreeEntry& entry = entries[i];
    const std::string path = top_ + "/" + entry.path;
    const std::string name = fs::path(entry.path).filename().string();
    if (entry.mode == "120000") {
      if (write_other_files) {
        // A symbolic link: its blob is the target.
        std::error_code ec;
        fs::create_directories(fs::path(path).parent_path(), ec);
        fs::create_symlink(texts[i], path, ec);
      }
      continue;
    }
    if (IsModelFileName(name) || (IsSrdf(name) && !write_other_files)) {
      overlays_.Set(path, std::move(texts[i]));
      blobs_[entry.path] = {entry.oid, overlays_.Find(path)};
      (IsSrdf(name) ? srdf_paths_ : model_paths_).push_back(Normal(path));
      continue;
    }
    if (name == "lightrocks.toml") other_texts_[entry.path] = texts[i];
    if (write_other_files) {
      std::error_code ec;
      fs::create_directories(fs::path(path).parent_path(), ec);
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out << texts[i];
      if (!out) {
        error = "cannot write `" + path + "` of revision `" + spec_ + "`";
        return false;
      }
    }
  }
  std::sort(model_paths_.begin(), model_paths_.end());
  std::sort(srdf_paths_.begin(), srdf_paths_.end());
  for (const std::string& folder : folders) {
    const std::string path = top_ + "/" + folder;
    if (!overlays_.HoldsFolder(path)) {
      std::error_code ec;
      fs::create_directories(path, ec);
    }
  }
  return true;
}

bool ModelTree::ReadIntoMemory(const std::vector<std::string>& folders, const std::string& place,
                               std::size_t max_bytes) {
  if (kind_ != TreeKind::kFolder || in_memory_) return false;
  SourceOverlays overlays;
  std::vector<std::string> paths, srdf_paths;
  std::set<std::string> empty_folders;
  const std::string new_root = Normal(place);
  // Each folder once, and none inside another.
  std::vector<fs::path> wanted;
  for (const std::string& folder : folders) wanted.push_back(fs::path(folder).lexically_normal());
  std::sort(wanted.begin(), wanted.end());
  std::erase_if(wanted, [&](const fs::path& folder) {
    return std::any_of(wanted.begin(), wanted.end(), [&](const fs::path& other) {
      const std::string inside = folder.lexically_relative(other).generic_string();
      return other != folder && !inside.empty() && !inside.starts_with("..") && inside != ".";
    });
  });
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  for (const fs::path& relative : wanted) {
    if (relative.is_absolute() || relative.generic_string().starts_with("..")) return false;
    std::error_code ec;
    const fs::path start = fs::path(root_) / relative;
    if (!fs::is_directory(start, ec)) {
      if (fs::exists(start, ec)) return false;  // a file given as a path: read it from disk
      continue;
    }
    if (fs::is_symlink(start, ec)) return false;
    empty_folders.insert(Normal(fs::path(new_root) / relative));
    for (fs::recursive_directory_iterator it(start, ec), end; it != end; it.increment(ec)) {
      if (ec) return false;
      const fs::file_status status = it->symlink_status(ec);
      if (ec || fs::is_symlink(status)) return false;  // the loader follows them: do not guess
      const fs::path inside = fs::path(it->path()).lexically_relative(root_);
      if (fs::is_directory(status)) {
        empty_folders.insert(Normal(fs::path(new_root) / inside));
        continue;
      }
      const std::string name = it->path().filename().string();
      if (!fs::is_regular_file(status) || !(IsModelFileName(name) || IsSrdf(name))) continue;
      if (it->file_size(ec) > max_bytes || ec) return false;
      std::ifstream in(it->path(), std::ios::binary);
      if (!in) return false;
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      const std::string path = Normal(fs::path(new_root) / inside);
      overlays.Set(path, std::move(text));
      (IsSrdf(name) ? srdf_paths : paths).push_back(path);
    }
  }
  std::error_code ec;
  fs::create_directories(new_root, ec);
  for (const std::string& folder : empty_folders) {
    if (!overlays.HoldsFolder(folder)) fs::create_directories(folder, ec);
  }
  std::sort(paths.begin(), paths.end());
  std::sort(srdf_paths.begin(), srdf_paths.end());
  srdf_paths_ = std::move(srdf_paths);
  folder_ = root_;
  root_ = top_ = new_root;
  overlays_ = std::move(overlays);
  model_paths_ = std::move(paths);
  in_memory_ = true;
  return true;
}

std::optional<std::string> ModelTree::Locate(const std::string& path) const {
  auto inside = [](const fs::path& relative) {
    return relative.empty() || (*relative.begin() != ".." && !relative.is_absolute());
  };
  const fs::path given(path);
  if (!given.is_absolute()) {
    const std::string absolute = Normal(fs::path(root_) / given);
    if (!inside(fs::path(absolute).lexically_relative(top_))) return std::nullopt;
    return absolute;
  }
  // An absolute path names the disk: the user's work tree for a revision, the folder itself for
  // a folder version (read into memory, its files are at another place).
  // Both canonical: git names its top with symbolic links resolved.
  const std::string disk_top =
      kind_ == TreeKind::kRevision ? repository_top_ : (folder_.empty() ? root_ : folder_);
  std::error_code ec;
  const fs::path canonical_top = fs::weakly_canonical(disk_top, ec);
  if (ec) return std::nullopt;
  const fs::path canonical = fs::weakly_canonical(given, ec);
  if (ec) return std::nullopt;
  const fs::path relative = canonical.lexically_relative(canonical_top);
  if (relative.empty() || !inside(relative)) return std::nullopt;
  return Normal(fs::path(top_) / relative);
}

std::optional<std::string> ModelTree::ReadFile(const std::string& path) const {
  const std::string absolute = Normal(fs::path(root_) / path);
  if (in_memory_) {
    if (const std::string* text = overlays_.Find(absolute)) return *text;
    const std::string relative = fs::path(absolute).lexically_relative(top_).generic_string();
    if (auto it = other_texts_.find(relative); it != other_texts_.end()) return it->second;
  }
  // A folder read into memory has its other files where they are.
  const std::string on_disk = folder_.empty() ? absolute : Normal(fs::path(folder_) / path);
  std::ifstream in(on_disk, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::optional<std::pair<std::string, std::string>> ModelTree::FindConfig() const {
  if (kind_ == TreeKind::kFolder) {
    const std::string path = root_ + "/lightrocks.toml";
    std::error_code ec;
    if (!fs::is_regular_file((folder_.empty() ? root_ : folder_) + "/lightrocks.toml", ec)) {
      return std::nullopt;
    }
    if (std::optional<std::string> text = ReadFile("lightrocks.toml"))
      return std::pair{path, *text};
    return std::nullopt;
  }
  fs::path folder = fs::path(root_).lexically_relative(top_);
  for (;;) {
    const std::string relative =
        (folder.empty() || folder == "." ? fs::path("lightrocks.toml") : folder / "lightrocks.toml")
            .lexically_normal()
            .generic_string();
    if (auto it = other_texts_.find(relative); it != other_texts_.end()) {
      return std::pair{top_ + "/" + relative, it->second};
    }
    if (folder.empty() || folder == "." || folder.generic_string().starts_with("..")) break;
    folder = folder.parent_path();
  }
  return std::nullopt;
}

}  // namespace lr
