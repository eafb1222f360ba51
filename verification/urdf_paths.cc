// Where a collision mesh URI leads, and whether the loader may read it there.
//
// `package://NAME/rest`: NAME is looked up in UrdfOptions::packages (`--package NAME=DIR`, the
// first pair with that name), then in the roots of the `ROS_PACKAGE_PATH` environment variable
// (colon-separated, in order). Under each root, NAME is the shallowest folder at depth 0 to 3
// (the root itself, its subfolders, …; siblings in name order; not below another package) that
// holds a `package.xml` whose `<name>` is NAME, else the folder `ROOT/NAME` when it exists.
// `file:///abs/path` and plain absolute paths are taken as they are; other relative paths are
// relative to the URDF's folder. Other URI schemes are refused.
//
// The canonical target (symbolic links resolved) must lie inside one of: the robot description's
// own tree, which is the URDF's folder or, when that folder is named `urdf`, its parent (the
// description package, as in `panda_description/urdf/panda.urdf` with
// `panda_description/meshes/`); a folder of UrdfOptions::allowed_dirs (the model roots); a
// package folder of UrdfOptions::packages or the ROS package the URI names.
#include <algorithm>
#include <cstdlib>
#include <deque>
#include <filesystem>

#include "verification/internal/urdf_loader.h"

namespace lr::verification::detail {
namespace {

namespace fs = std::filesystem;

// A bound on the folders one ROS_PACKAGE_PATH root may cost, so that a root such as `/` cannot
// stall a run.
constexpr std::size_t kMaxFoldersPerRoot = 10'000;
constexpr int kMaxPackageDepth = 3;

std::string Canonical(const fs::path& path) {
  std::error_code ec;
  fs::path out = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) out = fs::absolute(path, ec).lexically_normal();
  return out.string();
}

bool Inside(const std::string& path, const std::string& folder) {
  const fs::path rel = fs::path(path).lexically_relative(folder);
  return !rel.empty() && *rel.begin() != "..";
}

std::string PackageName(const fs::path& manifest) {
  pugi::xml_document xml;
  if (!xml.load_file(manifest.c_str())) return {};
  std::string name = xml.child("package").child("name").text().as_string();
  const auto begin = name.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return {};
  return name.substr(begin, name.find_last_not_of(" \t\r\n") - begin + 1);
}

std::optional<std::string> FindUnderRoot(const fs::path& root, const std::string& name) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return std::nullopt;
  std::deque<std::pair<fs::path, int>> queue{{root, 0}};
  std::size_t visited = 0;
  while (!queue.empty() && visited < kMaxFoldersPerRoot) {
    const auto [folder, depth] = queue.front();
    queue.pop_front();
    ++visited;
    if (fs::is_regular_file(folder / "package.xml", ec)) {
      if (PackageName(folder / "package.xml") == name) return Canonical(folder);
      continue;  // ROS packages do not nest
    }
    if (depth == kMaxPackageDepth) continue;
    std::vector<fs::path> children;
    for (fs::directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec), end;
         !ec && it != end; it.increment(ec)) {
      const std::string leaf = it->path().filename().string();
      if (!leaf.empty() && leaf[0] != '.' && it->is_directory(ec)) children.push_back(it->path());
    }
    std::sort(children.begin(), children.end());
    for (const fs::path& child : children) queue.emplace_back(child, depth + 1);
  }
  if (fs::is_directory(root / name, ec)) return Canonical(root / name);
  return std::nullopt;
}

}  // namespace

MeshPaths::MeshPaths(const std::string& urdf_path, const UrdfOptions& options) {
  fs::path folder = fs::path(urdf_path).parent_path();
  if (folder.empty()) folder = ".";
  urdf_folder_ = Canonical(folder);
  description_root_ = fs::path(urdf_folder_).filename() == "urdf"
                          ? fs::path(urdf_folder_).parent_path().string()
                          : urdf_folder_;
  for (const std::string& dir : options.allowed_dirs) {
    if (!dir.empty()) allowed_dirs_.push_back(Canonical(dir));
  }
  for (const auto& [name, dir] : options.packages) packages_.emplace_back(name, Canonical(dir));
  if (const char* ros = std::getenv("ROS_PACKAGE_PATH")) {
    std::string_view rest(ros);
    while (!rest.empty()) {
      const std::size_t colon = rest.find(':');
      if (colon != 0) ros_package_path_.emplace_back(rest.substr(0, colon));
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
}

std::optional<std::string> MeshPaths::FindPackage(const std::string& name,
                                                  std::string& searched) const {
  for (const auto& [package, dir] : packages_) {
    if (package == name) return dir;
  }
  std::vector<std::string> given;
  for (const auto& [package, dir] : packages_) given.push_back(package);
  searched =
      given.empty() ? "no `--package` was given" : "the `--package` names are " + ListNames(given);
  if (ros_package_path_.empty()) {
    searched += ", and `ROS_PACKAGE_PATH` is not set";
    return std::nullopt;
  }
  for (const std::string& root : ros_package_path_) {
    if (auto found = FindUnderRoot(root, name)) return found;
  }
  searched += ", and no package of that name is under the `ROS_PACKAGE_PATH` folders " +
              ListNames(ros_package_path_);
  return std::nullopt;
}

bool MeshPaths::Allowed(const std::string& canonical) const {
  if (Inside(canonical, description_root_)) return true;
  for (const std::string& dir : allowed_dirs_) {
    if (Inside(canonical, dir)) return true;
  }
  for (const auto& [name, dir] : packages_) {
    if (Inside(canonical, dir)) return true;
  }
  return false;
}

std::string MeshPaths::AllowedList() const {
  std::string out = "`" + description_root_ + "` (the robot description's folder)";
  for (const std::string& dir : allowed_dirs_) out += ", `" + dir + "` (a model root)";
  for (const auto& [name, dir] : packages_) out += ", `" + dir + "` (package `" + name + "`)";
  return out;
}

MeshPaths::Resolved MeshPaths::Resolve(const std::string& uri) const {
  fs::path target;
  std::string package_dir, package_note;
  if (uri.starts_with("package://")) {
    const std::string rest = uri.substr(10);
    const std::size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    if (name.empty() || slash == std::string::npos || slash + 1 == rest.size()) {
      return {{}, "cannot be found: a `package://` URI is `package://NAME/path`"};
    }
    std::string searched;
    const std::optional<std::string> dir = FindPackage(name, searched);
    if (!dir)
      return {{}, "cannot be found: package `" + name + "` is not known (" + searched + ")"};
    package_dir = *dir;
    package_note = " (package `" + name + "` is `" + *dir + "`)";
    target = fs::path(*dir) / rest.substr(slash + 1);
  } else if (uri.starts_with("file://")) {
    const std::string rest = uri.substr(7);
    if (rest.empty() || rest[0] != '/') {
      return {{}, "cannot be found: a `file://` URI is `file:///absolute/path`"};
    }
    target = rest;
  } else if (const std::size_t scheme = uri.find("://"); scheme != std::string::npos) {
    return {{},
            "cannot be found: the loader reads files, not `" + uri.substr(0, scheme) +
                "://` URIs; use a path, `package://` or `file://`"};
  } else if (fs::path(uri).is_absolute()) {
    target = uri;
  } else {
    target = fs::path(urdf_folder_) / uri;
  }
  const std::string canonical = Canonical(target);
  if (!Allowed(canonical) && (package_dir.empty() || !Inside(canonical, package_dir))) {
    return {{},
            "lies outside the folders meshes may come from: it is `" + canonical +
                "`; allowed are " + AllowedList() +
                (package_dir.empty() ? "" : " and `" + package_dir + "` (its package)")};
  }
  std::error_code ec;
  if (!fs::is_regular_file(canonical, ec)) {
    return {{}, "cannot be found: `" + canonical + "` does not exist" + package_note};
  }
  return {canonical, {}};
}

}  // namespace lr::verification::detail
