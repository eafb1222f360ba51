// Mesh files for collision geometry: size checks before assimp sees a file, then one import per
// file for the whole process, scaled per use.
#include "verification/internal/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <tuple>

namespace lr::verification {
namespace {

namespace fs = std::filesystem;

std::string Grouped(std::uintmax_t n) {
  std::string digits = std::to_string(n);
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3) {
    digits.insert(static_cast<std::size_t>(i), ",");
  }
  return digits;
}

bool HasStlExtension(const fs::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension == ".stl";
}

// A binary STL states its triangle count in its header (80 bytes, then a little-endian uint32,
// then 50 bytes per triangle): a file that claims millions is refused before assimp allocates
// for them. An ASCII STL starts with "solid" and is bounded by the file-size cap instead.
std::string CheckStlHeader(const fs::path& path, std::uintmax_t size) {
  if (size < 84) return {};
  std::ifstream in(path, std::ios::binary);
  char header[84];
  if (!in.read(header, sizeof header)) return {};
  const auto* b = reinterpret_cast<const unsigned char*>(header + 80);
  const std::uintmax_t count = std::uintmax_t{b[0]} | (std::uintmax_t{b[1]} << 8) |
                               (std::uintmax_t{b[2]} << 16) | (std::uintmax_t{b[3]} << 24);
  const bool binary = std::strncmp(header, "solid", 5) != 0 || 84 + 50 * count == size;
  if (!binary) return {};
  if (count > kMaxMeshTriangles) {
    return "its binary STL header counts " + Grouped(count) + " triangles; meshes of more than " +
           Grouped(kMaxMeshTriangles) + " are refused";
  }
  if (84 + 50 * count > size) {
    return "its binary STL header counts " + Grouped(count) + " triangles, but the file of " +
           Grouped(size) + " bytes holds only " + Grouped((size - 84) / 50);
  }
  return {};
}

void Collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& X_parent,
             TriangleMesh& out, std::size_t& triangles) {
  // The root node's transform is left out: for COLLADA it rotates Z-up files to Y-up, which
  // URDF tools (ROS geometric_shapes, RViz) undo the same way.
  const aiMatrix4x4 X = &node == scene.mRootNode ? X_parent : X_parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      if (mesh.mFaces[f].mNumIndices == 3) ++triangles;
    }
    if (triangles > kMaxMeshTriangles) return;
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = X * mesh.mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines have no surface
      out.triangles.push_back({base + static_cast<int>(face.mIndices[0]),
                               base + static_cast<int>(face.mIndices[1]),
                               base + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    Collect(scene, *node.mChildren[c], X, out, triangles);
    if (triangles > kMaxMeshTriangles) return;
  }
}

MeshLoad Import(const fs::path& path, std::uintmax_t size) {
  if (size > kMaxMeshFileBytes) {
    return {nullptr, "the file has " + Grouped(size) + " bytes; mesh files of more than " +
                         Grouped(kMaxMeshFileBytes) + " bytes are refused"};
  }
  if (HasStlExtension(path)) {
    if (std::string problem = CheckStlHeader(path, size); !problem.empty())
      return {nullptr, problem};
  }
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    const std::string why = importer.GetErrorString();
    return {nullptr, "assimp cannot read it" + (why.empty() ? std::string() : ": " + why)};
  }
  auto mesh = std::make_shared<TriangleMesh>();
  std::size_t triangles = 0;
  Collect(*scene, *scene->mRootNode, aiMatrix4x4(), *mesh, triangles);
  if (triangles > kMaxMeshTriangles) {
    return {nullptr, "it has more than " + Grouped(kMaxMeshTriangles) +
                         " triangles, the most a collision mesh may have"};
  }
  if (mesh->triangles.empty()) return {nullptr, "it has no triangles"};
  for (const Eigen::Vector3d& v : mesh->vertices) {
    if (!v.allFinite()) return {nullptr, "it has a vertex that is not a finite number"};
    mesh->bounds.extend(v);
  }
  return {mesh, {}};
}

// The imported file, unscaled: by canonical path, size and modification time.
using ImportKey = std::tuple<std::string, std::uintmax_t, fs::file_time_type::rep>;
// A scaled mesh: the import and the factors.
using ScaledKey = std::tuple<const TriangleMesh*, double, double, double>;

// Scaled meshes kept: the same file at the same scale gives the same mesh (so links and runs
// share it and its collision geometry), while a stream of ever new scales, as a fuzzer sends,
// cannot grow the cache without bound.
constexpr std::size_t kMaxScaledMeshes = 256;

MeshLoad Scaled(const TriangleMesh& mesh, const Eigen::Vector3d& scale) {
  auto scaled = std::make_shared<TriangleMesh>();
  scaled->triangles = mesh.triangles;
  scaled->vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) {
    const Eigen::Vector3d p = v.cwiseProduct(scale);
    if (!p.allFinite()) return {nullptr, "it has a vertex that is not a finite number once scaled"};
    scaled->vertices.push_back(p);
    scaled->bounds.extend(p);
  }
  return {scaled, {}};
}

}  // namespace

MeshLoad LoadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  std::error_code ec;
  const fs::path canonical = fs::canonical(path, ec);
  if (ec || !fs::is_regular_file(canonical, ec)) return {nullptr, "the file does not exist"};
  const std::uintmax_t size = fs::file_size(canonical, ec);
  if (ec) return {nullptr, "the file cannot be read"};
  const auto modified = fs::last_write_time(canonical, ec).time_since_epoch().count();
  const ImportKey key{canonical.string(), size, modified};

  static std::mutex mutex;
  static std::map<ImportKey, MeshLoad> imports;
  static std::map<ScaledKey, std::shared_ptr<const TriangleMesh>> scaled;
  MeshLoad imported;
  bool found = false;
  {
    const std::lock_guard lock(mutex);
    if (auto it = imports.find(key); it != imports.end()) {
      imported = it->second;
      found = true;
    }
  }
  if (!found) {
    // Imported outside the lock so that threads reading different meshes do not wait for each
    // other; two threads reading the same mesh at once both import it and the first one is kept.
    MeshLoad loaded = Import(canonical, size);
    const std::lock_guard lock(mutex);
    imported = imports.emplace(key, std::move(loaded)).first->second;
  }
  if (!imported.mesh || scale == Eigen::Vector3d::Ones()) return imported;
  const ScaledKey scaled_key{imported.mesh.get(), scale.x(), scale.y(), scale.z()};
  {
    const std::lock_guard lock(mutex);
    if (auto it = scaled.find(scaled_key); it != scaled.end()) return {it->second, {}};
  }
  MeshLoad result = Scaled(*imported.mesh, scale);
  if (!result.mesh) return result;
  const std::lock_guard lock(mutex);
  if (scaled.size() >= kMaxScaledMeshes) scaled.clear();
  return {scaled.emplace(scaled_key, result.mesh).first->second, {}};
}

}  // namespace lr::verification
