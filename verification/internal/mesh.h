#pragma once
// Triangle meshes for collision geometry, read once per process with assimp. Eigen types:
// include only from verification/.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lr::verification {

/// A triangle soup in the mesh file's frame, scaled (metres once the URDF's `scale` is applied).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  // indices into `vertices`
  Eigen::AlignedBox3d bounds;                 // of `vertices`
};

/// The result of `LoadMesh`: a mesh, or (mesh null) a problem in words, such as "the file has no
/// triangles", for a finding.
struct MeshLoad {
  std::shared_ptr<const TriangleMesh> mesh;
  std::string problem;
};

/// Meshes with more triangles are refused: collision checks on them would take minutes.
inline constexpr std::size_t kMaxMeshTriangles = 2'000'000;
/// Mesh files larger than this (128 MiB) are refused before they are opened by assimp; a binary
/// STL of kMaxMeshTriangles triangles is 100 MB.
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{128} << 20;

/// Reads a mesh file (STL, OBJ, DAE, or any format assimp knows) and multiplies every vertex by
/// `scale` per axis. Node transforms inside the file are applied, except the root node's (which
/// holds a COLLADA file's up-axis rotation), as ROS's geometric_shapes does. Refused, with
/// `problem` set: a missing or unreadable file, a file over kMaxMeshFileBytes, a binary STL whose
/// header counts more than kMaxMeshTriangles triangles or more than the file holds (both before
/// importing), more than kMaxMeshTriangles triangles after importing, no triangles, non-finite
/// vertices (also once scaled). A file is imported once per process (per canonical path, size
/// and modification time), so a mesh used by several links, scales or runs is read once; the
/// same file at the same scale gives the same mesh while at most 256 scaled meshes are kept;
/// thread-safe.
MeshLoad LoadMesh(const std::string& path, const Eigen::Vector3d& scale);

}  // namespace lr::verification
