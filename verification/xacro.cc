// Running `xacro` on a macro file: fork and exec without a shell (a file name is never
// interpreted), stdout through a pipe, a deadline after which the whole process group dies.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "verification/internal/urdf_loader.h"

namespace lr::verification::detail {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Owns a file descriptor.
struct Fd {
  int fd = -1;
  explicit Fd(int value) : fd(value) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { Close(); }
  void Close() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

int RemainingMs(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return left.count() < 0 ? 0 : static_cast<int>(std::min<long long>(left.count(), 1000));
}

}  // namespace

std::string FindOnPath(std::string_view program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::string_view rest(path);
  while (true) {
    const std::size_t colon = rest.find(':');
    std::string dir(rest.substr(0, colon));
    if (dir.empty()) dir = ".";  // POSIX: an empty PATH entry is the working directory
    std::string candidate = dir + "/" + std::string(program);
    struct stat info {};
    if (::stat(candidate.c_str(), &info) == 0 && S_ISREG(info.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
    if (colon == std::string_view::npos) return {};
    rest.remove_prefix(colon + 1);
  }
}

XacroRun RunXacro(const std::string& executable, const std::string& file, double timeout_seconds,
                  std::size_t max_bytes) {
  // Everything the child needs is prepared before fork: after it, only async-signal-safe calls.
  const std::string absolute = fs::absolute(file).lexically_normal().string();
  std::string folder = fs::path(absolute).parent_path().string();
  if (folder.empty()) folder = "/";
  std::string program = executable;
  std::string argument = absolute;
  char* argv[] = {program.data(), argument.data(), nullptr};
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) return {std::nullopt, "no pipe could be created"};
  Fd read_end(pipe_fds[0]), write_end(pipe_fds[1]);
  Fd null_fd(::open("/dev/null", O_RDWR | O_CLOEXEC));
  if (null_fd.fd < 0) return {std::nullopt, "/dev/null cannot be opened"};

  const pid_t pid = ::fork();
  if (pid < 0) return {std::nullopt, "no process could be started"};
  if (pid == 0) {
    ::setpgid(0, 0);
    ::dup2(null_fd.fd, STDIN_FILENO);
    ::dup2(write_end.fd, STDOUT_FILENO);
    ::dup2(null_fd.fd, STDERR_FILENO);
    if (::chdir(folder.c_str()) != 0) ::_exit(127);
    ::execv(program.c_str(), argv);
    ::_exit(127);
  }
  // Also here, so that the group exists before any kill below, whichever process runs first.
  ::setpgid(pid, pid);
  write_end.Close();

  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(std::max(0.0, timeout_seconds)));
  std::string output;
  bool timed_out = false, too_big = false;
  char buffer[65536];
  while (true) {
    if (Clock::now() >= deadline) {
      timed_out = true;
      break;
    }
    pollfd poll_fd{read_end.fd, POLLIN, 0};
    const int ready = ::poll(&poll_fd, 1, RemainingMs(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(read_end.fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // end of output (or an error, treated alike)
    if (output.size() + static_cast<std::size_t>(n) > max_bytes) {
      too_big = true;
      break;
    }
    output.append(buffer, static_cast<std::size_t>(n));
  }
  read_end.Close();

  // The output is complete; the process may still linger (it closed stdout, or a child of it
  // holds nothing): wait for it until the same deadline.
  int status = 0;
  bool exited = false;
  while (!timed_out && !too_big) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) {
      exited = true;
      break;
    }
    if (done < 0 && errno != EINTR) break;
    if (Clock::now() >= deadline) {
      timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // The whole group: a shell script's children die with it.
  ::kill(-pid, SIGKILL);
  if (!exited) {
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }

  auto seconds = [&] {
    std::string text = std::to_string(timeout_seconds);
    text.erase(text.find_last_not_of('0') + 1);
    if (!text.empty() && text.back() == '.') text.pop_back();
    return text;
  };
  if (timed_out) return {std::nullopt, "xacro did not finish within " + seconds() + " s"};
  if (too_big) {
    return {std::nullopt,
            "xacro printed more than " + std::to_string(max_bytes >> 20) + " MiB of output"};
  }
  if (WIFSIGNALED(status)) {
    return {std::nullopt, "xacro was ended by signal " + std::to_string(WTERMSIG(status))};
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127 && output.empty()) {
    return {std::nullopt, "`" + executable + "` could not be started"};
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return {std::nullopt, "xacro failed with exit status " + std::to_string(WEXITSTATUS(status))};
  }
  if (output.empty()) return {std::nullopt, "xacro printed nothing"};
  return {std::move(output), {}};
}

}  // namespace lr::verification::detail
