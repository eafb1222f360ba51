#pragma once
// The steps of LoadUrdf (robot_model.cc), one construct per file: reading and xacro
// (urdf_read.cc, xacro.cc), the tree (urdf_tree.cc), joints (urdf_joints.cc), links and their
// geometry (urdf_links.cc), mesh paths (urdf_paths.cc), the urdfdom build (urdf_build.cc), the
// chain (urdf_chain.cc), off-chain joints (urdf_open.cc), drake's collision filter groups
// (drake_filters.cc) and the SRDF (srdf.cc). Only the loader includes this header.

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "frontend/diagnostic.h"
#include "verification/internal/mesh.h"
#include "verification/internal/robot_model.h"

namespace lr::verification::detail {

/// URDF, SRDF and xacro output larger than this (64 MiB) are refused: a real description is a
/// few hundred kilobytes.
inline constexpr std::size_t kMaxDescriptionBytes = std::size_t{64} << 20;

/// One XML file of the SourceManager (a URDF or an SRDF) and the findings about it: LR610 at an
/// element's start tag, each with a note at the place that names the file.
class XmlFile {
 public:
  XmlFile(const SourceManager& sources, FileId file, DiagnosticSink& sink, Span named_at,
          std::string named_note);

  FileId file() const { return file_; }
  const std::string& path() const { return sources_.file(file_).path(); }
  std::string_view text() const { return sources_.file(file_).text(); }
  DiagnosticSink& sink() { return sink_; }
  Span named_at() const { return named_at_; }
  /// The start tag of `node`, from its `<` to its `>` (or the end of its line).
  Span SpanOf(const pugi::xml_node& node) const;
  Span SpanAt(std::size_t offset) const;
  std::uint32_t LineOf(const pugi::xml_node& node) const;
  /// An LR610 error with the note at `named_at`.
  Diagnostic& Report(Span span, std::string message);
  Diagnostic& Report(const pugi::xml_node& node, std::string message);
  /// Errors reported through this object.
  std::size_t errors() const { return errors_; }

 private:
  const SourceManager& sources_;
  FileId file_;
  DiagnosticSink& sink_;
  Span named_at_;
  std::string named_note_;
  std::size_t errors_ = 0;
};

/// Whitespace-separated numbers ("0 0.1 -2e-3"); nullopt when a word is not a number. "nan" and
/// "inf" parse (as non-finite numbers), so that the finding can say what is wrong.
std::optional<std::vector<double>> ParseNumbers(std::string_view text);

enum class Read { kAbsent, kBad, kOk };
/// Reads `count` finite numbers from attribute `attribute` of `node` into `out`. A malformed or
/// non-finite value, or the wrong count, is reported (`owner` names the element for the message,
/// e.g. "the `<origin>` of joint `j1`") and gives kBad.
Read ReadNumbers(XmlFile& file, const pugi::xml_node& node, const char* attribute,
                 std::size_t count, std::string_view owner, double* out);

/// `a`, `b` and `c` (backticked), at most `limit` names and then "and N more".
std::string ListNames(const std::vector<std::string>& names, std::size_t limit = 40);
/// The closest of `candidates` to `name` by edit distance, or empty when none is close.
std::string ClosestName(std::string_view name, const std::vector<std::string>& candidates);

// --- reading (urdf_read.cc, xacro.cc) ---

/// The outcome of running xacro: the expanded text, or a problem in words.
struct XacroRun {
  std::optional<std::string> output;
  std::string problem;
};
/// The first executable `program` in the folders of `PATH`; empty when there is none.
std::string FindOnPath(std::string_view program);
/// Runs `executable file` with the file's folder as working directory and no shell; stdout is
/// captured (at most `max_bytes`), stderr discarded; the process group is killed after
/// `timeout_seconds`.
XacroRun RunXacro(const std::string& executable, const std::string& file, double timeout_seconds,
                  std::size_t max_bytes);

/// Reads the robot description at `path` (UrdfOptions::overlays first, then the disk) into
/// `sources` (the expanded text for a xacro file, under the xacro file's path). nullopt, with a
/// finding, when there is no URDF text to load.
std::optional<FileId> ReadDescription(const std::string& path, const UrdfOptions& options,
                                      SourceManager& sources, DiagnosticSink& sink,
                                      Span referenced_at);

// --- checks of the XML before urdfdom sees it (urdf_tree.cc, urdf_joints.cc, urdf_links.cc) ---

/// Names are present and unique, joints name existing links, every link but one root has
/// exactly one parent joint, and there is no cycle. False when the tree is unusable.
bool CheckTree(XmlFile& file, const pugi::xml_node& robot);
/// Types, origins, axes, limits and mimic references of every joint (reported; see errors()).
void CheckJoints(XmlFile& file, const pugi::xml_node& robot);

/// How mesh URIs resolve and which folders they may lead to (urdf_paths.cc).
class MeshPaths {
 public:
  MeshPaths(const std::string& urdf_path, const UrdfOptions& options);
  struct Resolved {
    std::string path;     // canonical path of an existing, allowed file
    std::string problem;  // else why not, as a sentence for the finding
  };
  Resolved Resolve(const std::string& uri) const;
  /// The folder of the robot description's own tree (see urdf_paths.cc).
  const std::string& description_root() const { return description_root_; }

 private:
  std::optional<std::string> FindPackage(const std::string& name, std::string& searched) const;
  bool Allowed(const std::string& canonical) const;
  std::string AllowedList() const;

  std::string urdf_folder_;
  std::string description_root_;
  std::vector<std::string> allowed_dirs_;                      // canonical
  std::vector<std::pair<std::string, std::string>> packages_;  // name -> canonical folder
  std::vector<std::string> ros_package_path_;
};

/// A collision mesh as checked and loaded: per link name, one entry per `<collision>` element
/// in order (empty for primitives).
struct CollisionMesh {
  std::string path;
  std::shared_ptr<const TriangleMesh> mesh;
};
using LinkMeshes = std::map<std::string, std::vector<CollisionMesh>>;

/// Collision geometry of every link: known kinds, positive dimensions, finite origins, meshes
/// that resolve, are allowed and load. Fills `meshes`.
void CheckLinks(XmlFile& file, const pugi::xml_node& robot, const MeshPaths& paths,
                LinkMeshes& meshes);
/// LR617, once: the links that have a `<visual>` or a positive `<inertial>` mass but no
/// `<collision>`.
void NoteLinksWithoutCollision(XmlFile& file, const pugi::xml_node& robot);

// --- the model (urdf_build.cc, urdf_chain.cc, urdf_open.cc) ---

/// Builds the model with urdfdom from the checked document (only what verification reads:
/// links with their collisions, joints). nullopt, reported at the `<robot>` line, if urdfdom
/// refuses what the checks let through.
std::optional<RobotModel> BuildModel(XmlFile& file, const pugi::xml_node& robot,
                                     const LinkMeshes& meshes);
/// Chooses the chain (tip_link, dof_joints, Joint::dof) as UrdfOptions::tip_link documents.
/// False, reported, when no chain can be chosen.
bool SelectChain(XmlFile& file, const pugi::xml_node& robot, const UrdfOptions& options,
                 RobotModel& model);
/// Gives every moving joint off the chain its position (`open`, else the measured farthest-apart
/// limits) and every mimic joint its position at those.
void PlaceOffChainJoints(XmlFile& file, const pugi::xml_node& robot, const UrdfOptions& options,
                         RobotModel& model);

// --- collision filters (drake_filters.cc, srdf.cc) ---

/// `<drake:collision_filter_group>` elements into `model.filtered_pairs`.
void ReadDrakeFilterGroups(XmlFile& file, const pugi::xml_node& robot, RobotModel& model);
/// The SRDF of `options.srdf_path` (UrdfOptions::overlays first, then the disk):
/// `disable_collisions` and `group_state`. Bad entries are reported and left out; the robot
/// stays usable.
void ReadSrdf(const UrdfOptions& options, SourceManager& sources, DiagnosticSink& sink,
              RobotModel& model);

}  // namespace lr::verification::detail
