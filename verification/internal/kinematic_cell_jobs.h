#pragma once
// What KinematicCell's checks and its workers (`--jobs`, kinematic_cell_jobs.cc) share.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "verification/kinematic_cell.h"

namespace lr::verification {

/// The bits of each joint value: a start that differs in any bit (0.0 and -0.0 too) is another
/// start.
std::vector<std::uint64_t> BitsOf(const Joints& q);

/// std::thread::hardware_concurrency (at least 1), read once per process: glibc reads sysfs on
/// every call.
std::size_t CoreCount();

/// Runs `run(thread, i)` for every `i < count` on `threads` threads (at most `count`), thread 0
/// being the calling one; each thread takes the next `i` when it is done with one. An exception
/// of a task is rethrown here once every thread has stopped.
void RunSpread(std::size_t threads, std::size_t count,
               const std::function<void(std::size_t thread, std::size_t i)>& run);

}  // namespace lr::verification
