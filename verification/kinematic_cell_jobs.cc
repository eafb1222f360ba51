// KinematicCell's independent checks spread over threads (`--jobs`): each thread works on a cell
// of its own (a clone of the collision world, the kinematics shared read-only), and every
// answer lands where the sequential run would have computed it, so that the findings are the
// same bytes for any number of jobs.
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "verification/internal/kinematic_cell_jobs.h"
#include "verification/internal/self_collision_sampler.h"
#include "verification/internal/workcell_world.h"

namespace lr {
namespace verification {

void RunSpread(std::size_t threads, std::size_t count,
               const std::function<void(std::size_t thread, std::size_t i)>& run) {
  threads = std::min(threads, count);
  if (threads <= 1) {
    for (std::size_t i = 0; i < count; ++i) run(0, i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr error;
  auto loop = [&](std::size_t thread) {
    try {
      for (std::size_t i = next++; i < count; i = next++) run(thread, i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      next = count;
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(loop, t);
  loop(0);
  for (std::thread& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace verification

namespace {

std::vector<std::uint64_t> DetourKey(const Joints& q0, const Joints& q1) {
  std::vector<std::uint64_t> key = verification::BitsOf(q0);
  for (const std::uint64_t bits : verification::BitsOf(q1)) key.push_back(bits);
  return key;
}

}  // namespace

KinematicCell& KinematicCell::Worker(std::size_t w) {
  if (w == 0) return *this;
  if (workers_.size() < w) workers_.resize(w);
  std::unique_ptr<KinematicCell>& worker = workers_[w - 1];
  if (worker) return *worker;
  worker.reset(new KinematicCell());
  worker->options_ = options_;
  worker->jobs_ = 1;
  worker->object_names_ = object_names_;
  auto cell = std::make_unique<verification::Cell>();
  const verification::Cell& from = *cell_;
  // The robot and tool models stay this cell's (the clone of the world reads them); the worker
  // needs the poses, the objects and the shared kinematics.
  cell->workcell = from.workcell;
  cell->robot_name = from.robot_name;
  cell->tool_name = from.tool_name;
  cell->mount_link = from.mount_link;
  cell->X_MTool = from.X_MTool;
  cell->suction = from.suction;
  cell->kinematics = from.kinematics;
  cell->world = from.world->Clone();
  cell->poses = from.poses;
  cell->pose_ids = from.pose_ids;
  cell->left_out = from.left_out;
  cell->shapes = from.shapes;
  cell->objects = from.objects;
  cell->binds = from.binds;
  cell->bind_spans = from.bind_spans;
  cell->home = from.home;
  cell->has_home = from.has_home;
  cell->cartesian_home = from.cartesian_home;
  cell->home_solved = from.home_solved;
  worker->cell_ = std::move(cell);
  worker->applied_ = worker->InitialLayout();  // the world as it was built
  return *worker;
}

void KinematicCell::Spread(std::size_t count,
                           const std::function<void(KinematicCell& cell, std::size_t i)>& task) {
  const std::size_t threads = std::min(jobs_, count);
  // Workers are made here, on one thread: cloning reads this cell.
  for (std::size_t w = 1; w < threads; ++w) Worker(w);
  verification::RunSpread(threads, count, [&](std::size_t thread, std::size_t i) {
    task(thread == 0 ? *this : *workers_[thread - 1], i);
  });
}

void KinematicCell::ForEach(std::size_t count, const ObjectLayout& layout,
                            const std::function<void(verification::Cell& cell, std::size_t i)>& task) {
  Spread(count, [&](KinematicCell& cell, std::size_t i) {
    cell.Apply(layout);
    task(*cell.cell_, i);
  });
}

void KinematicCell::PrefetchSolutions(const std::vector<SolveQuery>& queries) {
  if (jobs_ <= 1) return;  // Solve solves them in turn, as it always did
  // The queries Solve has not answered, each once, in the order given.
  std::vector<const SolveQuery*> open;
  for (const SolveQuery& query : queries) {
    const auto key = SolutionKey(query.pose, query.from);
    bool known = false;
    if (auto it = solutions_.find(key); it != solutions_.end()) {
      for (const KeptSolution& kept : it->second) known = known || kept.layout == query.layout;
    }
    for (const SolveQuery* other : open) {
      known = known || (SolutionKey(other->pose, other->from) == key && other->layout == query.layout);
    }
    if (!known) open.push_back(&query);
  }
  if (open.size() < 2) return;
  std::vector<PoseSolution> solved(open.size());
  Spread(open.size(), [&](KinematicCell& cell, std::size_t i) {
    solved[i] = cell.SolveUncached(open[i]->pose, open[i]->from, open[i]->layout);
  });
  for (std::size_t i = 0; i < open.size(); ++i) {
    solutions_[SolutionKey(open[i]->pose, open[i]->from)].push_back(
        {open[i]->layout, std::move(solved[i]), true});
  }
}

std::optional<std::vector<Joints>> KinematicCell::Detour(const Joints& q0, const Joints& q1,
                                                         const ObjectLayout& layout) {
  std::vector<std::uint64_t> key = DetourKey(q0, q1);
  if (auto it = detours_.find(key); it != detours_.end()) {
    for (const auto& [searched_in, via] : it->second) {
      if (searched_in == layout) return via;
    }
  }
  if (deferring_) {
    deferred_detours_.push_back({q0, q1, layout});
    return std::nullopt;
  }
  return DetourUncached(q0, q1, layout);
}

void KinematicCell::RunDeferredChecks() {
  const std::vector<MotionQuery> ptps = std::move(deferred_ptps_);
  const std::vector<MotionQuery> detours = std::move(deferred_detours_);
  deferred_ptps_.clear();
  deferred_detours_.clear();
  // Each query once (a run asks the same one on several paths), and none answered before.
  std::map<std::vector<std::uint64_t>, std::vector<const ObjectLayout*>> seen;
  auto fresh = [&](const std::vector<std::uint64_t>& key, const ObjectLayout& layout) {
    auto& layouts = seen[key];
    for (const ObjectLayout* known : layouts) {
      if (*known == layout) return false;
    }
    layouts.push_back(&layout);
    return true;
  };
  struct Task {
    const MotionQuery* query;
    bool ptp;  // else a detour alone
    MotionResult motion;
    bool searched = false;
    std::optional<std::vector<Joints>> detour;
  };
  std::vector<Task> tasks;
  for (const MotionQuery& query : ptps) {
    std::vector<std::uint64_t> key = DetourKey(query.q0, query.q1);
    std::vector<std::uint64_t> motion_key = key;
    motion_key.insert(motion_key.begin(), 1);  // Ptp's key
    if (CheckedMotion(motion_key, query.layout) != nullptr) continue;
    if (fresh(key, query.layout)) tasks.push_back({&query, true, {}, false, {}});
  }
  for (const MotionQuery& query : detours) {
    std::vector<std::uint64_t> key = DetourKey(query.q0, query.q1);
    if (fresh(key, query.layout)) tasks.push_back({&query, false, {}, false, {}});
  }
  Spread(tasks.size(), [&](KinematicCell& cell, std::size_t i) {
    Task& task = tasks[i];
    const MotionQuery& query = *task.query;
    if (task.ptp) {
      task.motion = cell.PtpUnchecked(query.q0, query.q1, query.layout);
      // A colliding motion is searched a detour next (LR603, LR604), on the same thread.
      if (task.motion.verdict != MotionResult::Verdict::kCollides) return;
    }
    task.detour = cell.DetourUncached(query.q0, query.q1, query.layout);
    task.searched = true;
  });
  for (Task& task : tasks) {
    const MotionQuery& query = *task.query;
    std::vector<std::uint64_t> key = DetourKey(query.q0, query.q1);
    if (task.ptp) {
      std::vector<std::uint64_t> motion_key = key;
      motion_key.insert(motion_key.begin(), 1);
      KeepMotion(std::move(motion_key), query.layout, std::move(task.motion));
    }
    if (task.searched) detours_[std::move(key)].emplace_back(query.layout, std::move(task.detour));
  }
}

}  // namespace lr
