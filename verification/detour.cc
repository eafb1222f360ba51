// Detours with OMPL's RRTConnect, deterministic per query.
//
// OMPL draws random numbers from ompl::RNG instances. An instance made with the default
// constructor takes its seed from one process-wide generator (ompl::RNG::setSeed seeds it, and
// only before the first instance exists), so the n-th planner of a process would depend on the
// n-1 before it. Here no such instance decides anything: the state sampler and the planner get
// local seeds from the query's content, the trees use the linear nearest-neighbour structure
// (GNAT picks its pivots with an RNG of its own), and the path is shortened by a greedy pass
// instead of OMPL's randomised PathSimplifier. The search ends after a number of iterations,
// never after a time.
//
// Motions are judged as OMPL's DiscreteMotionValidator judges them (the end state and every
// state of the discretisation free), but SegmentSweep skips the states that distances prove
// free, so the same detours come out of far fewer state checks. With certified motions the
// segments are certified instead (MotionCertifier).
#include <algorithm>
#include <bit>
#include <cstring>
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "verification/internal/certified_motion.h"
#include "verification/internal/motion.h"
#include "verification/internal/segment_sweep.h"

namespace lr::verification {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// SplitMix64's finaliser: spreads a hash over all bits before it is cut to a 32-bit seed.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// OMPL's generators are std::mt19937, seeded with 32 bits.
std::uint_fast32_t SeedOf(std::uint64_t seed, std::uint64_t stream) {
  return static_cast<std::uint_fast32_t>(Mix(seed ^ Mix(stream)) >> 32);
}

// The uniform sampler of the joint box, with its own seed instead of one from the process-wide
// generator.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// RRTConnect with its own generator seeded too (it keeps one whether or not this version of
// OMPL draws from it) and linear nearest-neighbour search, which has no randomness and breaks
// ties by insertion order.
class SeededRrtConnect : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
    setNearestNeighbors<ompl::NearestNeighborsLinear>();
  }
};

Eigen::VectorXd ToQ(const ob::State* state, unsigned n) {
  const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  Eigen::VectorXd q(n);
  for (unsigned j = 0; j < n; ++j) q[j] = values[j];
  return q;
}

// A motion is valid when its end state and the inner states of its discretisation are free, as
// OMPL's DiscreteMotionValidator has it (the start is valid: a state of a tree or of a path),
// or, certified, when conservative advancement finds no collision from start to end.
class SweepMotionValidator : public ob::MotionValidator {
 public:
  SweepMotionValidator(ob::SpaceInformation* si, const CollisionWorld& world,
                       const RobotModel& robot, MotionChecking checking)
      : ob::MotionValidator(si), sweep_(world, robot) {
    if (checking == MotionChecking::kCertified) certifier_.emplace(world, robot, false);
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const unsigned n = si_->getStateDimension();
    bool valid = false;
    if (certifier_) {
      valid = !certifier_->Start(ToQ(s1, n)) && !certifier_->Advance(ToQ(s2, n));
    } else {
      const unsigned segments = si_->getStateSpace()->validSegmentCount(s1, s2);
      valid = si_->isValid(s2) &&
              (segments < 2 || sweep_.InnerStatesFree(ToQ(s1, n), ToQ(s2, n), segments));
    }
    ++(valid ? valid_ : invalid_);
    return valid;
  }

  // The variant that reports the last valid state (RRTConnect does not ask for it): the states
  // in order, as DiscreteMotionValidator checks them.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const ob::StateSpacePtr& space = si_->getStateSpace();
    const unsigned segments = std::max(1u, space->validSegmentCount(s1, s2));
    ob::State* test = si_->allocState();
    bool valid = true;
    for (unsigned j = 1; j <= segments && valid; ++j) {
      space->interpolate(s1, s2, static_cast<double>(j) / segments, test);
      if (si_->isValid(j == segments ? s2 : test)) continue;
      valid = false;
      last_valid.second = static_cast<double>(j - 1) / segments;
      if (last_valid.first != nullptr)
        space->interpolate(s1, s2, last_valid.second, last_valid.first);
    }
    si_->freeState(test);
    ++(valid ? valid_ : invalid_);
    return valid;
  }

 private:
  mutable SegmentSweep sweep_;
  mutable std::optional<MotionCertifier> certifier_;
};

// The planners lr_bench_verification compares with RRTConnect, seeded and with linear
// nearest-neighbour search in the same way. BiTRRT draws its random numbers from the sampler.
class SeededLazyRrt : public og::LazyRRT {
 public:
  SeededLazyRrt(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::LazyRRT(si) {
    rng_.setLocalSeed(seed);
    setNearestNeighbors<ompl::NearestNeighborsLinear>();
  }
};

class LinearBiTrrt : public og::BiTRRT {
 public:
  explicit LinearBiTrrt(const ob::SpaceInformationPtr& si) : og::BiTRRT(si) {
    setNearestNeighbors<ompl::NearestNeighborsLinear>();
  }
};

ob::PlannerPtr MakePlanner(DetourPlanner kind, const ob::SpaceInformationPtr& si,
                           std::uint_fast32_t seed) {
  switch (kind) {
    case DetourPlanner::kBiTrrt:
      return std::make_shared<LinearBiTrrt>(si);
    case DetourPlanner::kLazyRrt:
      return std::make_shared<SeededLazyRrt>(si, seed);
    case DetourPlanner::kRrtConnect:
      break;
  }
  return std::make_shared<SeededRrtConnect>(si, seed);
}

// Greedy shortcuts: from each kept waypoint, on to the farthest later one it reaches by a free
// straight segment. Deterministic, and the result has at most the waypoints of the input.
std::vector<const ob::State*> Shorten(const ob::SpaceInformation& si,
                                      const std::vector<ob::State*>& states) {
  std::vector<const ob::State*> kept;
  if (states.empty()) return kept;
  kept.push_back(states.front());
  std::size_t at = 0;
  while (at + 1 < states.size()) {
    std::size_t next = states.size() - 1;
    while (next > at + 1 && !si.checkMotion(states[at], states[next])) --next;
    kept.push_back(states[next]);
    at = next;
  }
  return kept;
}

}  // namespace

void ContentHash::AddBytes(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    state_ ^= bytes[i];
    state_ *= 1099511628211ull;
  }
}

ContentHash& ContentHash::Add(double value) {
  // +0.0 turns -0.0 into 0.0: equal values, equal bytes.
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(value + 0.0);
  AddBytes(&bits, sizeof bits);
  return *this;
}

ContentHash& ContentHash::Add(std::uint64_t value) {
  AddBytes(&value, sizeof value);
  return *this;
}

ContentHash& ContentHash::Add(std::string_view text) {
  Add(static_cast<std::uint64_t>(text.size()));
  AddBytes(text.data(), text.size());
  return *this;
}

ContentHash& ContentHash::Add(const Eigen::VectorXd& values) {
  Add(static_cast<std::uint64_t>(values.size()));
  for (Eigen::Index j = 0; j < values.size(); ++j) Add(values[j]);
  return *this;
}

std::uint64_t DetourSeed(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                         std::uint64_t context) {
  return ContentHash().Add("joint-space detour, RRTConnect").Add(q0).Add(q1).Add(context).value();
}

std::optional<PlannedDetour> PlanDetour(const CollisionWorld& world, const Kinematics& kinematics,
                                        const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                                        const PlanOptions& options) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // library code does not write to the console
  const auto n = static_cast<unsigned>(kinematics.dof());
  // Ends that lie a rounding error outside the limits are moved onto them.
  Eigen::VectorXd start_q(n), goal_q(n);
  for (unsigned j = 0; j < n; ++j) {
    start_q[j] = std::clamp(q0[j], kinematics.lower()[j], kinematics.upper()[j]);
    goal_q[j] = std::clamp(q1[j], kinematics.lower()[j], kinematics.upper()[j]);
  }
  // No search from or to a colliding end (OMPL would wait for a valid goal sample).
  if (!world.Free(start_q) || !world.Free(goal_q)) return std::nullopt;
  const std::uint64_t seed = DetourSeed(start_q, goal_q, options.context);

  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  for (unsigned j = 0; j < n; ++j) {
    bounds.setLow(j, kinematics.lower()[j]);
    bounds.setHigh(j, kinematics.upper()[j]);
  }
  space->setBounds(bounds);
  // Every sampler the search allocates gets the next seed of this query's stream.
  auto samplers = std::make_shared<std::uint64_t>(0);
  space->setStateSamplerAllocator([seed, samplers](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, SeedOf(seed, 2 + (*samplers)++));
  });
  auto to_q = [n](const ob::State* state) { return ToQ(state, n); };
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&](const ob::State* state) { return world.Free(to_q(state)); });
  if (options.every_state) {
    si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si.get()));
  } else {
    si->setMotionValidator(std::make_shared<SweepMotionValidator>(
        si.get(), world, kinematics.robot(), options.checking));
  }
  // The same no-gap resolution as the direct check: the longest joint-space segment between
  // checks is the resolution over the largest sweep radius, as a fraction of the space extent.
  const std::vector<double> radii = world.SweepRadii();
  const double max_radius = radii.empty() ? 1.0 : *std::max_element(radii.begin(), radii.end());
  si->setStateValidityCheckingResolution(
      std::max(1e-4, 0.002 / std::max(max_radius, 1e-3) / space->getMaximumExtent()));
  si->setup();

  ob::ScopedState<> start(space), goal(space);
  for (unsigned j = 0; j < n; ++j) {
    start[j] = start_q[j];
    goal[j] = goal_q[j];
  }
  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  problem->setStartAndGoalStates(start, goal);
  const ob::PlannerPtr planner = MakePlanner(options.planner, si, SeedOf(seed, 1));
  planner->setProblemDefinition(problem);
  // RRTConnect evaluates the condition once per iteration, before it samples (and so do the
  // others).
  ob::IterationTerminationCondition iterations(
      static_cast<unsigned>(std::min<std::size_t>(options.max_iterations, 1u << 30)));
  const ob::PlannerTerminationCondition condition = iterations;
  const ob::PlannerStatus status = planner->solve(condition);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;
  auto* path = problem->getSolutionPath()->as<og::PathGeometric>();
  PlannedDetour detour;
  detour.iterations = iterations.getTimesCalled();
  for (const ob::State* state : Shorten(*si, path->getStates())) {
    detour.waypoints.push_back(to_q(state));
  }
  return detour;
}

}  // namespace lr::verification
