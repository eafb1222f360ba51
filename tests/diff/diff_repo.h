#pragma once
// A git repository built in a temporary folder (once for every test process, see BuildRepo): the
// shipped models, then one commit per kind of change `lightrocks diff` has to tell apart.
//
//   shipped   models/ and a lightrocks.toml with two roots (`models`, `lib`) and `[diff]` gates;
//             a typo (`thraed`) in a comment of Screwing.skill
//   typo      the typo fixed
//   dropped   `release -> back (angle = 90 deg);` dropped from Screwing.skill
//   likely    Spin's likelihoods of `tightened` and `notTightened` 0.7/0.2 changed to 0.6/0.3
//   pose      ScrewCell's `aboveThread` moved 1.4 m further out, out of the arm's reach
//   renamed   Screwing.skill moved unchanged from the root `models` to the root `lib`

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace lr::testing_diff {

namespace fs = std::filesystem;

struct Shell {
  int status = -1;
  std::string out;
};

// Runs `command` with sh; stderr joins stdout (the command's own redirections come first).
inline Shell Run(const std::string& command) {
  FILE* pipe = popen(("(" + command + ") 2>&1").c_str(), "r");
  Shell result;
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe))
    result.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline std::string Quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// Replaces the one occurrence of `from` in the file by `to`; false when it is not there once.
inline bool Edit(const fs::path& path, const std::string& from, const std::string& to) {
  std::string text = ReadText(path);
  const std::size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) return false;
  text.replace(at, from.size(), to);
  WriteText(path, text);
  return true;
}

struct Repo {
  bool ok = false;
  std::string why;  // when not ok
  fs::path dir;
  std::map<std::string, std::string> commit;  // by the names above
};

inline bool HaveGit() { return Run("git --version").status == 0; }

// Builds the repository in the empty folder `dir`.
inline Repo BuildRepoIn(const fs::path& dir_path) {
  Repo repo;
  repo.dir = dir_path;
  const fs::path& dir = repo.dir;
  fs::copy(fs::path(LR_SOURCE_DIR) / "models", dir / "models", fs::copy_options::recursive);
  WriteText(dir / "lightrocks.toml",
            "roots = [\"models\", \"lib\"]\n"
            "exclude = [\"models/examples/faulty/**\"]\n"
            "[diff]\n"
            "max_success_probability_drop = 0.01\n"
            "max_cycle_time_growth = \"5 %\"\n");
  WriteText(dir / "lib/README.md", "Models that moved out of models/.\n");
  const fs::path screwing = dir / "models/assembly/screwing/Screwing.skill";
  const std::string git = "git -C " + Quote(dir.string()) +
                          " -c user.name=test -c user.email=test@example.invalid "
                          "-c commit.gpgsign=false -c core.hooksPath=/dev/null ";
  auto commit = [&](const std::string& name) {
    if (Run(git + "add -A").status != 0 || Run(git + "commit -q -m " + name).status != 0) {
      return false;
    }
    const Shell sha = Run(git + "rev-parse HEAD");
    repo.commit[name] = sha.out.substr(0, 40);
    return sha.status == 0;
  };
  bool ok =
      Edit(screwing, "Tighten a held screw in its thread", "Tighten a held screw in its thraed") &&
      Run(git + "init -q").status == 0 && commit("shipped");
  ok = ok && Edit(screwing, "its thraed", "its thread") && commit("typo");
  ok = ok && Edit(screwing, "  release -> back (angle = 90 deg);\n", "") && commit("dropped");
  const fs::path spin = dir / "models/assembly/screwing/Spin.action";
  ok = ok && Edit(spin, "exit tightened (p = 0.7)", "exit tightened (p = 0.6)") &&
       Edit(spin, "exit notTightened (p = 0.2)", "exit notTightened (p = 0.3)") && commit("likely");
  ok = ok &&
       Edit(dir / "models/cells/ScrewCell.workcell", "pose aboveThread at (0.55 m,",
            "pose aboveThread at (1.95 m,") &&
       commit("pose");
  fs::create_directories(dir / "lib/assembly/screwing");
  ok = ok &&
       Run(git + "mv models/assembly/screwing/Screwing.skill lib/assembly/screwing/Screwing.skill")
               .status == 0 &&
       commit("renamed");
  repo.ok = ok;
  if (!ok) repo.why = "building the test repository failed";
  return repo;
}

// FNV-1a over the recipe and the shipped models, so that a changed model makes a new repository.
inline std::string ModelsKey() {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  auto mix = [&](std::string_view text) {
    for (unsigned char c : text) {
      hash ^= c;
      hash *= 0x100000001b3ull;
    }
  };
  mix(ReadText(fs::path(LR_SOURCE_DIR) / "tests/diff/diff_repo.h"));
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(LR_SOURCE_DIR) / "models")) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    mix(file.string());
    mix(ReadText(file));
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(hash));
  return buffer;
}

// A test repository at `shared`, built once for every test process (ctest runs each test in its
// own): in the temporary folder under a name that hashes its inputs, made by `build` in a folder
// of its own and renamed into place when complete. Its commits (`commits` of them) are listed in
// `.git/lr-diff-commits`. The tests only read it; it stays for the next run.
inline Repo SharedRepo(const fs::path& shared, std::size_t commits, Repo (*build)(const fs::path&)) {
  Repo repo;
  if (!HaveGit()) {
    repo.why = "git is not on PATH (Debian package git)";
    return repo;
  }
  auto load = [&]() {
    std::ifstream in(shared / ".git/lr-diff-commits");
    std::string name, sha;
    Repo found;
    found.dir = shared;
    while (in >> name >> sha) found.commit[name] = sha;
    found.ok = found.commit.size() == commits;
    return found;
  };
  if (Repo found = load(); found.ok) return found;
  std::string pattern = (fs::temp_directory_path() / "lr-diff-build-XXXXXX").string();  // mkdtemp's template
  if (mkdtemp(pattern.data()) == nullptr) {
    repo.why = "cannot create a temporary folder";
    return repo;
  }
  repo = build(pattern);
  if (!repo.ok) return repo;
  std::string list;
  for (const auto& [name, sha] : repo.commit) list += name + " " + sha + "\n";
  WriteText(repo.dir / ".git/lr-diff-commits", list);
  std::error_code ec;
  fs::rename(repo.dir, shared, ec);
  if (ec) fs::remove_all(repo.dir, ec);  // another test process was first
  Repo found = load();
  if (!found.ok) found.why = "the shared test repository at " + shared.string() + " is incomplete";
  return found;
}

// The shipped models' repository, under a name that hashes them.
inline Repo BuildRepo() {
  return SharedRepo(fs::temp_directory_path() / ("lr-diff-repo-" + ModelsKey()), 6, &BuildRepoIn);
}

}  // namespace lr::testing_diff
