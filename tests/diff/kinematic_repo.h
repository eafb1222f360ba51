#pragma once
// A git repository for `diff --workcell` (built once for every test process, like diff_repo.h):
// the shipped models with two processes whose instances have the same names, a workcell whose
// gripper is a ROS-style package with a `package://` mesh, and one commit per kinematic change.
//
//   base    models/; assembly/twins/TwinA.process and TwinB.process (ScrewAssembly's net under two
//           names: instances `first` and `retry` in both); cells/TwinCell.workcell (ScrewCell with
//           a pose `farAway` out of reach, its gripper pkg/twin_gripper/urdf/gripper.urdf, whose
//           left finger is the mesh package://twin_gripper/meshes/finger.stl); a lightrocks.toml
//           with the root `models` and the gate max_cycle_time_increase = "100 ms"
//   twin    TwinA grasps its first screw at `farAway`
//   moved   TwinCell's `aboveScrew` 0.325 m higher (its text longer, so the poses after it in
//           the file move): every motion to and from it is longer
//   mesh    finger.stl 0.6 m long instead of 75 mm: the finger cuts through the table
//
// The work tree is left at `mesh`, so that a version read from disk instead of from its revision
// shows the long finger.

#include <cstdio>
#include <functional>
#include <string>

#include "tests/diff/diff_repo.h"

namespace lr::testing_diff {

inline constexpr const char* kTwinCell = "models/cells/TwinCell.workcell";
inline constexpr const char* kGripperPackage = "pkg/twin_gripper";

// An ASCII STL of a box with half-extents (x, y, z) around the origin: 12 facets.
inline std::string BoxStl(double x, double y, double z) {
  const double c[8][3] = {{-x, -y, -z}, {x, -y, -z}, {x, y, -z}, {-x, y, -z},
                          {-x, -y, z},  {x, -y, z},  {x, y, z},  {-x, y, z}};
  const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                            {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::string out = "solid box\n";
  char line[160];
  for (const auto& f : faces) {
    out += " facet normal 0 0 0\n  outer loop\n";
    for (const int v : f) {
      std::snprintf(line, sizeof line, "   vertex %.6f %.6f %.6f\n", c[v][0], c[v][1], c[v][2]);
      out += line;
    }
    out += "  endloop\n endfacet\n";
  }
  return out + "endsolid box\n";
}

inline Repo BuildKinematicRepoIn(const fs::path& dir) {
  Repo repo;
  repo.dir = dir;
  const fs::path source(LR_SOURCE_DIR);
  fs::copy(source / "models", dir / "models", fs::copy_options::recursive);
  WriteText(dir / "lightrocks.toml",
            "roots = [\"models\"]\n"
            "exclude = [\"models/examples/faulty/**\"]\n"
            "[diff]\n"
            "max_cycle_time_increase = \"100 ms\"\n");
  const std::string process = ReadText(source / "models/assembly/screwing/ScrewAssembly.process");
  bool ok = true;
  for (const std::string name : {"TwinA", "TwinB"}) {
    std::string text = process;
    auto replace = [&](const std::string& from, const std::string& to) {
      const std::size_t at = text.find(from);
      if (at == std::string::npos) return false;
      text.replace(at, from.size(), to);
      return true;
    };
    ok = ok && replace("package assembly.screwing;",
                       "package assembly.twins;\n\nimport assembly.screwing.GraspAndScrew;") &&
         replace("process ScrewAssembly", "process " + name);
    WriteText(dir / "models/assembly/twins" / (name + ".process"), text);
  }
  std::string cell = ReadText(source / "models/cells/ScrewCell.workcell");
  auto replace_in_cell = [&](const std::string& from, const std::string& to) {
    const std::size_t at = cell.find(from);
    if (at == std::string::npos) return false;
    cell.replace(at, from.size(), to);
    return true;
  };
  ok = ok && replace_in_cell("workcell ScrewCell", "workcell TwinCell") &&
       replace_in_cell("urdf \"../robots/parallel_gripper.urdf\"",
                       "urdf \"../../pkg/twin_gripper/urdf/gripper.urdf\"") &&
       replace_in_cell("  pose thread at",
                       "  pose farAway at (2.5 m, 0 m, 1.1 m) rpy (180 deg, 0 deg, 180 deg);\n"
                       "  pose thread at");
  WriteText(dir / kTwinCell, cell);
  const fs::path package = dir / kGripperPackage;
  WriteText(package / "package.xml", "<package format=\"3\"><name>twin_gripper</name></package>\n");
  std::string gripper = ReadText(source / "models/robots/parallel_gripper.urdf");
  const std::string finger_box =
      "<link name=\"finger_left\">\n    <collision>\n      <origin xyz=\"0 0 0.0375\" rpy=\"0 0 "
      "0\"/>\n      <geometry><box size=\"0.016 0.02 0.075\"/></geometry>";
  const std::size_t at = gripper.find(finger_box);
  ok = ok && at != std::string::npos;
  if (ok) {
    gripper.replace(at, finger_box.size(),
                    "<link name=\"finger_left\">\n    <collision>\n      <origin "
                    "xyz=\"0 0 0.0375\" rpy=\"0 0 0\"/>\n      <geometry><mesh "
                    "filename=\"package://twin_gripper/meshes/finger.stl\"/></geometry>");
  }
  WriteText(package / "urdf/gripper.urdf", gripper);
  WriteText(package / "meshes/finger.stl", BoxStl(0.008, 0.01, 0.0375));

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
  ok = ok && Run(git + "init -q").status == 0 && commit("base");
  ok = ok &&
       Edit(dir / "models/assembly/twins/TwinA.process",
            "start -> first (aboveScrew = @aboveScrew, screwPose = @graspScrew",
            "start -> first (aboveScrew = @aboveScrew, screwPose = @farAway") &&
       commit("twin");
  ok = ok &&
       Edit(dir / kTwinCell, "pose aboveScrew at (0.55 m, 0.25 m, 1.1 m)",
            "pose aboveScrew at (0.55 m, 0.25 m, 1.425 m)") &&
       commit("moved");
  WriteText(package / "meshes/finger.stl", BoxStl(0.008, 0.01, 0.3));
  ok = ok && commit("mesh");
  repo.ok = ok;
  if (!ok) repo.why = "building the kinematic test repository failed";
  return repo;
}

// Once for every test process, as BuildRepo: under a name that hashes this recipe and the
// shipped models.
inline Repo BuildKinematicRepo() {
  const std::string key =
      ModelsKey() + "-" +
      std::to_string(std::hash<std::string>{}(
          ReadText(fs::path(LR_SOURCE_DIR) / "tests/diff/kinematic_repo.h")));
  return SharedRepo(fs::temp_directory_path() / ("lr-diff-kinematic-" + key), 4, &BuildKinematicRepoIn);
}

}  // namespace lr::testing_diff
