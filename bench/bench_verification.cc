// Verification benchmarks, side by side in one run (numbers only, never assertions):
//   1. IK on 10,000 seeded random reachable iiwa14 poses: ours and KDL's ChainIkSolverPos_NR_JL
//      on the same poses, judged by the same tolerance (0.1 mm, 0.01°).
//   2. Full state collision checks (FK + robot and tool against 20 obstacles) per second.
//   3. Motion checks of two PTPs, sampled at 2 mm and certified by conservative advancement, and
//      OMPL detours around a post (median and p95 over 100 seeds): RRTConnect judging every state
//      of a motion (OMPL's DiscreteMotionValidator, the baseline), RRTConnect skipping the states
//      distances prove free (what `verify` runs), BiTRRT and LazyRRT the same way, and RRTConnect
//      with certified motions. `lr_bench_verification ROOT motions` runs part 3 alone.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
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

double Percentile95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::min(v.size() - 1, v.size() * 95 / 100)];
}

bool SameWaypoints(const std::optional<PlannedDetour>& a, const std::optional<PlannedDetour>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  if (a->waypoints.size() != b->waypoints.size()) return false;
  for (std::size_t k = 0; k < a->waypoints.size(); ++k) {
    if (!(a->waypoints[k].array() == b->waypoints[k].array()).all()) return false;
  }
  return true;
}

}  // namespace

// Parts 1 and 2: IK beside KDL, and full state checks.
void BenchIkAndChecks(const std::optional<RobotModel>& robot, const std::optional<RobotModel>& tool,
                      const Kinematics& kin, const Eigen::Isometry3d& X_WB,
                      const Eigen::Isometry3d& X_ET) {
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
  // The same states without the prefilter (every pair through FCL, as before it) and with it,
  // alternating rounds so that both see the same load: the ratio is the measure.
  const int rounds = 5;
  double seconds[2] = {0, 0};
  int colliding[2] = {0, 0};
  for (int r = 0; r < rounds; ++r) {
    for (int prefilter = 0; prefilter < 2; ++prefilter) {
      world.set_prefilter(prefilter == 1);
      const auto t0 = Clock::now();
      for (const Eigen::VectorXd& q : states) colliding[prefilter] += world.Free(q) ? 0 : 1;
      seconds[prefilter] += Micros(t0, Clock::now()) * 1e-6;
    }
  }
  world.set_prefilter(true);
  const double checks = static_cast<double>(rounds * states.size());
  std::printf("## Full state collision checks (FK + robot and tool vs %zu obstacles, self-collision), one core\n\n",
              world.obstacle_count());
  std::printf("| checks | path | colliding | checks/s | ratio |\n|---:|---|---:|---:|---:|\n");
  std::printf("| %.0f | every pair through FCL (baseline) | %d | %.0f | 1.00 |\n", checks,
              colliding[0] / rounds, checks / seconds[0]);
  std::printf("| %.0f | bounds first (prefilter) | %d | %.0f | %.2f |\n\n", checks,
              colliding[1] / rounds, checks / seconds[1], seconds[0] / seconds[1]);
}

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : ".";
  const bool motions_only = argc > 2 && std::string(argv[2]) == "motions";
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

  if (!motions_only) BenchIkAndChecks(robot, tool, kin, X_WB, X_ET);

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
  Eigen::Isometry3d aside = left;
  aside.translation() = Eigen::Vector3d(0.35, 0.45, 0.45);
  const Eigen::VectorXd qc = std::get<Reachable>(kin.Solve(aside, qa, free)).q;

  // Each motion checked 100 times both ways; the ratio is certified over sampled, same run.
  std::printf("## Motions across the cell (post between two poses), median of 100 checks\n\n");
  std::printf("| motion | checking | result | states checked | median ms | certified / sampled |\n"
              "|---|---|---|---:|---:|---:|\n");
  const struct {
    const char* name;
    const Eigen::VectorXd& q0;
    const Eigen::VectorXd& q1;
  } ptps[] = {{"PTP through the post", qa, qb}, {"PTP beside the post", qa, qc}};
  for (const auto& ptp : ptps) {
    double sampled_ms = 0;
    for (const lr::MotionChecking checking :
         {lr::MotionChecking::kSampled, lr::MotionChecking::kCertified}) {
      MotionOptions options;
      options.checking = checking;
      std::vector<double> us;
      MotionCheck check;
      for (int i = 0; i < 100; ++i) {
        const auto t0 = Clock::now();
        check = CheckPtp(motion_world, kin, ptp.q0, ptp.q1, options);
        us.push_back(Micros(t0, Clock::now()));
      }
      const double ms = Median(us) / 1000;
      const bool certified = checking == lr::MotionChecking::kCertified;
      if (!certified) sampled_ms = ms;
      char ratio[32] = "-";
      if (certified) std::snprintf(ratio, sizeof ratio, "%.2f", ms / sampled_ms);
      char result[48] = "free";
      if (check.verdict == MotionCheck::Verdict::kCollides) {
        std::snprintf(result, sizeof result, "collides at %.1f %%", 100 * check.fraction);
      }
      std::printf("| %s | %s | %s | %zu | %.3f | %s |\n", ptp.name,
                  certified ? "certified (conservative advancement)" : "sampled, 2 mm", result,
                  check.samples, ms, ratio);
    }
  }

  // Detours through the post, the same query seeded 100 ways (a detour is seeded from its
  // content, so the context stands in for 100 different layouts).
  struct Variant {
    const char* name;
    DetourPlanner planner;
    lr::MotionChecking checking;
    bool every_state;
  };
  const Variant variants[] = {
      {"RRTConnect, every state of a motion checked (baseline)", DetourPlanner::kRrtConnect,
       lr::MotionChecking::kSampled, true},
      {"RRTConnect, states distances prove free skipped (`verify`)", DetourPlanner::kRrtConnect,
       lr::MotionChecking::kSampled, false},
      {"BiTRRT, states proven free skipped", DetourPlanner::kBiTrrt, lr::MotionChecking::kSampled,
       false},
      {"LazyRRT, states proven free skipped", DetourPlanner::kLazyRrt,
       lr::MotionChecking::kSampled, false},
      {"RRTConnect, certified motions", DetourPlanner::kRrtConnect, lr::MotionChecking::kCertified,
       false},
  };
  std::printf("\n## Detours around the post, %zu iterations at most, 100 seeds\n\n",
              lr::kDefaultPlanIterations);
  std::printf("| planner, motion validity | found | waypoints as the baseline's | iterations "
              "(median, max) | median ms | p95 ms | median / baseline |\n"
              "|---|---:|---:|---:|---:|---:|---:|\n");
  std::vector<std::optional<PlannedDetour>> baseline(100);
  double baseline_ms = 0;
  for (const Variant& variant : variants) {
    std::vector<double> us, iterations;
    int found = 0, same = 0;
    for (int i = 0; i < 100; ++i) {
      PlanOptions plan;
      plan.context = static_cast<std::uint64_t>(i);
      plan.planner = variant.planner;
      plan.checking = variant.checking;
      plan.every_state = variant.every_state;
      const auto t0 = Clock::now();
      std::optional<PlannedDetour> detour = PlanDetour(motion_world, kin, qa, qb, plan);
      us.push_back(Micros(t0, Clock::now()));
      if (detour) {
        ++found;
        iterations.push_back(static_cast<double>(detour->iterations));
      }
      if (variant.every_state) {
        baseline[i] = std::move(detour);
      } else {
        same += SameWaypoints(baseline[i], detour) ? 1 : 0;
      }
    }
    const double ms = Median(us) / 1000;
    if (variant.every_state) baseline_ms = ms;
    std::printf("| %s | %d/100 | %s | %.0f, %.0f | %.2f | %.2f | %.2f |\n", variant.name, found,
                variant.every_state ? "-" : (std::to_string(same) + "/100").c_str(),
                Median(iterations),
                iterations.empty() ? 0.0 : *std::max_element(iterations.begin(), iterations.end()),
                ms, Percentile95(us) / 1000, ms / baseline_ms);
  }
  return 0;
}
