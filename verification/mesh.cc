// Mesh files for collision geometry: size checks before assimp sees a file, then one import per
// file and scale for the whole process.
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
             const Eigen::Vector3d& scale, TriangleMesh& out, std::size_t& triangles) {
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
      out.vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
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
    Collect(scene, *node.mChildren[c], X, scale, out, triangles);
    if (triangles > kMaxMeshTriangles) return;
  }
}

MeshLoad Import(const fs::path& path, std::uintmax_t size, const Eigen::Vector3d& scale) {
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
  Collect(*scene, *scene->mRootNode, aiMatrix4x4(), scale, *mesh, triangles);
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

using CacheKey =
    std::tuple<std::string, std::uintmax_t, fs::file_time_type::rep, double, double, double>;

}  // namespace

MeshLoad LoadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  std::error_code ec;
  const fs::path canonical = fs::canonical(path, ec);
  if (ec || !fs::is_regular_file(canonical, ec)) return {nullptr, "the file does not exist"};
  const std::uintmax_t size = fs::file_size(canonical, ec);
  if (ec) return {nullptr, "the file cannot be read"};
  const auto modified = fs::last_write_time(canonical, ec).time_since_epoch().count();
  const CacheKey key{canonical.string(), size, modified, scale.x(), scale.y(), scale.z()};

  static std::mutex mutex;
  static std::map<CacheKey, MeshLoad> cache;
  {
    const std::lock_guard lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  // Imported outside the lock so that threads reading different meshes do not wait for each
  // other; two threads reading the same mesh at once both import it and the first one is kept.
  MeshLoad loaded = Import(canonical, size, scale);
  const std::lock_guard lock(mutex);
  return cache.emplace(key, std::move(loaded)).first->second;
}

}  // namespace lr::verification
