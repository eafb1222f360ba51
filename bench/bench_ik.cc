// IK benchmark (issue 16, goal 3; numbers only, never assertions): seeded random reachable poses
// (FK of joints drawn uniformly within the limits, std::mt19937_64 seeded 20261214, as
// lr_bench_verification draws them) solved from q = 0 on
//   - the shipped iiwa14 (TCP 0.12 m past the flange),
//   - the shared drake Panda with its hand's TCP (../shared/robots; skipped when absent),
//   - the UR5-like arm with a spherical wrist (tests/verification/robots), in closed form and by
//     the numerical search alone,
//   - the UR5 as its DH table gives it (no spherical wrist: the numerical search),
// each beside KDL's ChainIkSolverPos_NR_JL on the same poses, all judged by the same tolerance
// (0.1 mm, 0.01°, within the joint limits). Usage: lr_bench_ik [ROOT [POSES...]]; ROOT is the
// checkout (default .), POSES the pose counts (default 10000 100000; KDL runs on the first only:
// at 0.3–1 ms a pose, 100,000 would take minutes per robot).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include "frontend/source.h"
#include "verification/internal/ik_closed_form.h"
#include "verification/internal/kinematics.h"
#include "verification/internal/robot_model.h"

using namespace lr::verification;
using Clock = std::chrono::steady_clock;

namespace {

KDL::Frame ToKdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

bool WithinTolerance(const Kinematics& kin, const Eigen::VectorXd& q, const Eigen::Isometry3d& target) {
  const Eigen::Isometry3d X = kin.X_WT(q);
  return (X.translation() - target.translation()).norm() <= 1e-4 &&
         Eigen::AngleAxisd(X.linear() * target.linear().transpose()).angle() <= 0.01 * M_PI / 180 &&
         (q.array() >= kin.lower().array() - 1e-9).all() &&
         (q.array() <= kin.upper().array() + 1e-9).all();
}

struct Row {
  int solved = 0;
  std::vector<double> us;
};

void Print(const std::string& robot, const std::string& solver, const Row& row) {
  std::vector<double> v = row.us;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  const std::size_t n = v.size();
  std::printf("| %s | %s | %zu | %.2f %% (%zu unsolved) | %.1f | %.1f | %.1f | %.0f |\n", robot.c_str(),
              solver.c_str(), n, 100.0 * row.solved / static_cast<double>(n),
              n - static_cast<std::size_t>(row.solved), sum / static_cast<double>(n), v[n / 2],
              v[std::min(n - 1, n * 99 / 100)], v.back());
  std::fflush(stdout);
}

std::vector<Eigen::Isometry3d> Targets(const Kinematics& kin, int count) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> unit(0, 1);
  const auto n = static_cast<Eigen::Index>(kin.dof());
  std::vector<Eigen::Isometry3d> targets;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd q(n);
    for (Eigen::Index j = 0; j < n; ++j) q[j] = kin.lower()[j] + unit(rng) * (kin.upper()[j] - kin.lower()[j]);
    targets.push_back(kin.X_WT(q));
  }
  return targets;
}

Row Ours(const Kinematics& kin, const std::vector<Eigen::Isometry3d>& targets, bool closed_form) {
  IkOptions options;
  options.closed_form = closed_form;
  const Eigen::VectorXd seed = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(kin.dof()));
  Row row;
  for (const Eigen::Isometry3d& target : targets) {
    const auto t0 = Clock::now();
    const IkVerdict verdict = kin.Solve(target, seed, {}, nullptr, options);
    const auto t1 = Clock::now();
    row.us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (const auto* r = std::get_if<Reachable>(&verdict)) row.solved += WithinTolerance(kin, r->q, target);
  }
  return row;
}

Row Kdl(const RobotModel& robot, const Kinematics& kin, const Eigen::Isometry3d& X_ET,
        const std::vector<Eigen::Isometry3d>& targets) {
  KDL::Chain chain;
  for (int j : robot.dof_joints) {
    const Joint& joint = robot.joints[j];
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), ToKdl(joint.X_PJ)));
    chain.addSegment(KDL::Segment(
        KDL::Joint(KDL::Vector::Zero(), KDL::Vector(joint.axis.x(), joint.axis.y(), joint.axis.z()),
                   KDL::Joint::RotAxis),
        KDL::Frame::Identity()));
  }
  Eigen::Isometry3d X_after = Eigen::Isometry3d::Identity();
  for (int j = robot.links[robot.tip_link].parent_joint; j >= 0 && robot.joints[j].dof < 0;
       j = robot.links[robot.joints[j].parent_link].parent_joint) {
    X_after = robot.joints[j].X_PJ * X_after;
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), ToKdl(X_after * X_ET)));
  const unsigned n = chain.getNrOfJoints();
  KDL::JntArray q_min(n), q_max(n);
  for (unsigned j = 0; j < n; ++j) {
    q_min(j) = kin.lower()[j];
    q_max(j) = kin.upper()[j];
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainIkSolverVel_pinv vel(chain);
  KDL::ChainIkSolverPos_NR_JL ik(chain, q_min, q_max, fk, vel, 100, 1e-6);
  Row row;
  for (const Eigen::Isometry3d& target : targets) {
    KDL::JntArray q_init(n), q_out(n);
    const auto t0 = Clock::now();
    const int status = ik.CartToJnt(q_init, ToKdl(target), q_out);
    const auto t1 = Clock::now();
    row.us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (status >= 0) {
      Eigen::VectorXd q(n);
      for (unsigned j = 0; j < n; ++j) q[j] = q_out(j);
      row.solved += WithinTolerance(kin, q, target);
    }
  }
  return row;
}

struct Arm {
  std::string name, path, tip;
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();
};

}  // namespace

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : ".";
  std::vector<int> counts;
  for (int i = 2; i < argc; ++i) counts.push_back(std::atoi(argv[i]));
  if (counts.empty()) counts = {10000, 100000};

  std::vector<Arm> arms;
  Arm iiwa{"iiwa14 (shipped)", root + "/models/robots/iiwa14.urdf", "iiwa_link_ee"};
  iiwa.X_ET.translation() = Eigen::Vector3d(0, 0, 0.12);
  arms.push_back(iiwa);
  Arm panda{"Panda (drake, shared) + hand TCP",
            root + "/../shared/robots/drake/manipulation/models/franka_description/urdf/panda_arm.urdf",
            "panda_link8"};
  panda.X_ET.linear() = Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  panda.X_ET.translation() = Eigen::Vector3d(0, 0, 0.1034);
  if (std::ifstream(panda.path)) {
    arms.push_back(panda);
  } else {
    std::fprintf(stderr, "no shared robots at %s: the Panda is left out\n", panda.path.c_str());
  }
  Arm ur5s{"UR5-like, spherical wrist", root + "/tests/verification/robots/ur5_spherical_wrist.urdf",
           "tool0"};
  ur5s.X_ET.translation() = Eigen::Vector3d(0, 0, 0.1);
  arms.push_back(ur5s);
  Arm ur5{"UR5 (DH as published)", root + "/tests/verification/robots/ur5.urdf", "tool0"};
  ur5.X_ET.translation() = Eigen::Vector3d(0, 0, 0.1);
  arms.push_back(ur5);

  std::printf("## IK on seeded random reachable poses (tolerance 0.1 mm, 0.01°, within the limits; from q = 0)\n\n");
  std::printf("| robot | solver | poses | solved | mean µs | median µs | p99 µs | max µs |\n"
              "|---|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Arm& arm : arms) {
    lr::SourceManager sources;
    lr::DiagnosticSink sink;
    UrdfOptions options;
    options.tip_link = arm.tip;
    const auto robot = LoadUrdf(arm.path, options, sources, sink, lr::Span{});
    if (!robot) {
      std::fprintf(stderr, "cannot read %s\n", arm.path.c_str());
      return 2;
    }
    const Kinematics kin(*robot, Eigen::Isometry3d::Identity(), arm.X_ET);
    for (std::size_t c = 0; c < counts.size(); ++c) {
      const std::vector<Eigen::Isometry3d> targets = Targets(kin, counts[c]);
      if (kin.closed_form() != nullptr) {
        Print(arm.name, "lightrocks, closed form (spherical wrist)", Ours(kin, targets, true));
        Print(arm.name, "lightrocks, numerical search alone", Ours(kin, targets, false));
      } else {
        Print(arm.name, "lightrocks (DLS, restarts; limits held as the fallback)", Ours(kin, targets, true));
      }
      if (c == 0) {
        Print(arm.name, "KDL ChainIkSolverPos_NR_JL (100 iterations, eps 1e-6)",
              Kdl(*robot, kin, arm.X_ET, targets));
      }
    }
  }
  return 0;
}
