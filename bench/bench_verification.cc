// Verification benchmarks, side by side in one run (numbers only, never assertions):
//   1. IK on 10,000 seeded random reachable iiwa14 poses: ours and KDL's ChainIkSolverPos_NR_JL
//      on the same poses, judged by the same tolerance (0.1 mm, 0.01°).
//   2. Full state collision checks (FK + robot and tool against 20 obstacles) per second.
//   3. Motion check of a PTP across the cell, and an OMPL detour: median over 100 queries (the
//      detour seeded 100 ways).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include "frontend/source.h"
#include "verification/internal/collision_world.h"
#include "verification/internal/kinematics.h"
#include "verification/internal/motion.h"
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

Eigen::Isometry3d FromKdl(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
    X.translation()[r] = F.p[r];
  }
  return X;
}

bool WithinTolerance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() <= 1e-4 &&
         Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() <= 0.01 * M_PI / 180;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

double Micros(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : ".";
  lr::SourceManager sources;
  lr::DiagnosticSink sink;
  UrdfOptions options;
  options.tip_link = "iiwa_link_ee";
  auto robot = LoadUrdf(root + "/models/robots/iiwa14.urdf", options, sources, sink, lr::Span{});
  UrdfOptions tool_options;
  tool_options.chain = false;
  auto tool = LoadUrdf(root + "/models/robots/parallel_gripper.urdf", tool_options, sources, sink,
                       lr::Span{});
  if (!robot || !tool) {
    std::fprintf(stderr, "cannot read the shipped robots under %s\n", root.c_str());
    return 2;
  }
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();
  X_ET.translation() = Eigen::Vector3d(0, 0, 0.12);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  const Kinematics kin(*robot, X_WB, X_ET);

  // --- 1. IK ---------------------------------------------------------------------------------
  KDL::Chain chain;
  for (int j : robot->dof_joints) {
    const Joint& joint = robot->joints[j];
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), ToKdl(joint.X_PJ)));
    chain.addSegment(KDL::Segment(
        KDL::Joint(KDL::Vector::Zero(), KDL::Vector(joint.axis.x(), joint.axis.y(), joint.axis.z()),
                   KDL::Joint::RotAxis),
        KDL::Frame::Identity()));
  }
  // Fixed frames after the last moving joint (flange) and the TCP.
  Eigen::Isometry3d X_after = Eigen::Isometry3d::Identity();
  for (int j = robot->links[robot->tip_link].parent_joint; j >= 0 && robot->joints[j].dof < 0;
       j = robot->links[robot->joints[j].parent_link].parent_joint) {
    X_after = robot->joints[j].X_PJ * X_after;
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), ToKdl(X_after * X_ET)));
  const unsigned n = chain.getNrOfJoints();
  KDL::JntArray q_min(n), q_max(n);
  for (unsigned j = 0; j < n; ++j) {
    q_min(j) = kin.lower()[j];
    q_max(j) = kin.upper()[j];
  }
  KDL::ChainFkSolverPos_recursive kdl_fk(chain);
  KDL::ChainIkSolverVel_pinv kdl_vel(chain);
  KDL::ChainIkSolverPos_NR_JL kdl_ik(chain, q_min, q_max, kdl_fk, kdl_vel, 100, 1e-6);

  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> unit(0, 1);
  constexpr int kPoses = 10000;
  std::vector<Eigen::Isometry3d> targets;
  for (int i = 0; i < kPoses; ++i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = kin.lower()[j] + unit(rng) * (kin.upper()[j] - kin.lower()[j]);
    targets.push_back(kin.X_WT(q));
  }
  // Sanity: KDL's chain and ours agree on FK.
  {
    KDL::JntArray q(n);
    KDL::Frame F;
    kdl_fk.JntToCart(q, F);
    const double gap = (FromKdl(F).translation() - kin.X_WT(Eigen::VectorXd::Zero(7)).translation()).norm();
    if (gap > 1e-9) std::fprintf(stderr, "warning: KDL chain differs from ours by %g m\n", gap);
  }
  std::vector<double> ours_us, kdl_us;
  int ours_ok = 0, kdl_ok = 0;
  const Eigen::VectorXd seed = Eigen::VectorXd::Zero(7);
  for (const Eigen::Isometry3d& target : targets) {
    auto t0 = Clock::now();
    const IkVerdict verdict = kin.Solve(target, seed);
    auto t1 = Clock::now();
    ours_us.push_back(Micros(t0, t1));
    if (const auto* r = std::get_if<Reachable>(&verdict)) {
      if (WithinTolerance(kin.X_WT(r->q), target)) ++ours_ok;
    }
    KDL::JntArray q_init(n), q_out(n);
    t0 = Clock::now();
    const int status = kdl_ik.CartToJnt(q_init, ToKdl(target), q_out);
    t1 = Clock::now();
    kdl_us.push_back(Micros(t0, t1));
    if (status >= 0) {
      Eigen::VectorXd q(7);
      for (unsigned j = 0; j < n; ++j) q[j] = q_out(j);
      const bool inside = (q.array() >= kin.lower().array() - 1e-9).all() &&
                          (q.array() <= kin.upper().array() + 1e-9).all();
      if (inside && WithinTolerance(kin.X_WT(q), target)) ++kdl_ok;
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  std::printf("## IK on %d seeded random reachable iiwa14 poses (tolerance 0.1 mm, 0.01°, seed q = 0)\n\n", kPoses);
  std::printf("| solver | success | mean µs | median µs |\n|---|---:|---:|---:|\n");
  std::printf("| lightrocks (DLS, Halton restarts) | %.2f %% | %.1f | %.1f |\n", 100.0 * ours_ok / kPoses,
              mean(ours_us), Median(ours_us));
  std::printf("| KDL ChainIkSolverPos_NR_JL (100 iterations) | %.2f %% | %.1f | %.1f |\n\n",
              100.0 * kdl_ok / kPoses, mean(kdl_us), Median(kdl_us));

  // --- 2. Collision checks -------------------------------------------------------------------
  std::vector<WorldBody> bodies;
  std::mt19937_64 place(99);
  for (int i = 0; i < 20; ++i) {
    WorldBody body;
    body.name = "obstacle" + std::to_string(i);
    body.shape.kind = CollisionShape::Kind::kBox;
    body.shape.size = Eigen::Vector3d(0.05 + 0.1 * unit(place), 0.05 + 0.1 * unit(place), 0.05 + 0.1 * unit(place));
    const double angle = 2 * M_PI * i / 20;
    body.shape.X_LG.translation() = Eigen::Vector3d(0.9 * std::cos(angle), 0.9 * std::sin(angle), 0.2 + unit(place));
    bodies.push_back(body);
  }
  CollisionWorld world(*robot, X_WB, &*tool, robot->tip_link, bodies);
  std::vector<Eigen::VectorXd> states;
  for (int i = 0; i < 10000; ++i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = kin.lower()[j] + unit(rng) * (kin.upper()[j] - kin.lower()[j]);
    states.push_back(q);
  }
  int colliding = 0;
  auto t0 = Clock::now();
  const int rounds = 5;
  for (int r = 0; r < rounds; ++r) {
    for (const Eigen::VectorXd& q : states) colliding += world.Free(q) ? 0 : 1;
  }
  auto t1 = Clock::now();
  const double checks = static_cast<double>(rounds * states.size());
  std::printf("## Full state collision checks (FK + robot and tool vs %zu obstacles, self-collision), one core\n\n",
              world.obstacle_count());
  std::printf("| checks | colliding | checks/s |\n|---:|---:|---:|\n| %.0f | %d | %.0f |\n\n", checks,
              colliding / rounds, checks / (Micros(t0, t1) * 1e-6));

  // --- 3. Motions ----------------------------------------------------------------------------
  WorldBody post;
  post.name = "post";
  post.shape.kind = CollisionShape::Kind::kCylinder;
  post.shape.radius = 0.05;
  post.shape.length = 0.5;
  post.shape.X_LG = Eigen::Isometry3d(Eigen::Translation3d(0.62, 0, 0.25));
  std::vector<WorldBody> cell = {post};
  CollisionWorld motion_world(*robot, X_WB, &*tool, robot->tip_link, cell);
  Eigen::Isometry3d left = Eigen::Isometry3d::Identity(), right = Eigen::Isometry3d::Identity();
  left.linear() = RotationFromRpy(M_PI, 0, M_PI);
  right.linear() = left.linear();
  left.translation() = Eigen::Vector3d(0.5, 0.4, 0.3);
  right.translation() = Eigen::Vector3d(0.5, -0.4, 0.3);
  const auto free = [&](const Eigen::VectorXd& q) { return motion_world.Free(q); };
  const Eigen::VectorXd home = (Eigen::VectorXd(7) << 0, 0.5, 0, -1.0, 0, 1.5, 0).finished();
  const Eigen::VectorXd qa = std::get<Reachable>(kin.Solve(left, home, free)).q;
  const Eigen::VectorXd qb = std::get<Reachable>(kin.Solve(right, qa, free)).q;
  std::vector<double> ptp_us, plan_us, plan_iterations;
  std::size_t samples = 0;
  int found = 0;
  MotionCheck last;
  for (int i = 0; i < 100; ++i) {
    t0 = Clock::now();
    last = CheckPtp(motion_world, kin, qa, qb);
    t1 = Clock::now();
    ptp_us.push_back(Micros(t0, t1));
    samples = last.samples;
    // The same query seeded 100 ways (a detour is seeded from its content, so the context
    // stands in for 100 different layouts).
    PlanOptions plan;
    plan.context = static_cast<std::uint64_t>(i);
    t0 = Clock::now();
    if (const auto detour = PlanDetour(motion_world, kin, qa, qb, plan)) {
      ++found;
      plan_iterations.push_back(static_cast<double>(detour->iterations));
    }
    t1 = Clock::now();
    plan_us.push_back(Micros(t0, t1));
  }
  std::printf("## Motions across the cell (post between two poses), median of 100 queries\n\n");
  std::printf("| query | result | states checked | RRTConnect iterations (median, max) | median ms |\n"
              "|---|---|---:|---:|---:|\n");
  std::printf("| PTP direct check (2 mm resolution) | %s at %.0f %% | %zu | - | %.2f |\n",
              last.verdict == MotionCheck::Verdict::kCollides ? "collides" : "free",
              100 * last.fraction, samples, Median(ptp_us) / 1000);
  std::printf("| OMPL RRTConnect detour (at most %zu iterations) + shortcuts | %d/100 seeds found "
              "| - | %.0f, %.0f | %.2f |\n",
              lr::kDefaultPlanIterations, found, Median(plan_iterations),
              plan_iterations.empty() ? 0.0
                                      : *std::max_element(plan_iterations.begin(), plan_iterations.end()),
              Median(plan_us) / 1000);
  return 0;
}
