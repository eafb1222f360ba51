#pragma once
// A JSON-RPC client that drives `lightrocks lsp` as an editor does: a child process whose stdin
// and stdout are pipes, messages framed with Content-Length, every wait bounded by a timeout.

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lr::test {

using Json = nlohmann::json;

class StdioClient {
 public:
  explicit StdioClient(const std::vector<std::string>& argv) {
    int to_child[2], from_child[2];
    if (pipe(to_child) != 0 || pipe(from_child) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(to_child[0], 0);
      dup2(from_child[1], 1);
      close(to_child[1]);
      close(from_child[0]);
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    close(to_child[0]);
    close(from_child[1]);
    in_ = to_child[1];
    out_ = from_child[0];
    signal(SIGPIPE, SIG_IGN);
  }
  ~StdioClient() {
    if (in_ >= 0) close(in_);
    if (out_ >= 0) close(out_);
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

  void SendRaw(const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = write(in_, bytes.data() + sent, bytes.size() - sent);
      if (n <= 0) return;
      sent += static_cast<std::size_t>(n);
    }
  }
  void Send(const Json& message) {
    const std::string body = message.dump();
    SendRaw("Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body);
  }
  int Request(const std::string& method, Json params) {
    const int id = next_id_++;
    Send({{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", std::move(params)}});
    return id;
  }
  void Notify(const std::string& method, Json params) {
    Send({{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}});
  }

  /// The next message the server sends, or nullopt after `timeout`.
  std::optional<Json> Next(std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      if (auto message = Parse()) return message;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd fd{out_, POLLIN, 0};
      if (poll(&fd, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      char buffer[1 << 16];
      const ssize_t n = read(out_, buffer, sizeof buffer);
      if (n <= 0) return std::nullopt;
      buffer_.append(buffer, static_cast<std::size_t>(n));
    }
  }
  /// Messages until one satisfies `wanted` (the others are kept in `seen`).
  std::optional<Json> WaitFor(const std::function<bool(const Json&)>& wanted,
                              std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      std::optional<Json> message = Next(left);
      if (!message) return std::nullopt;
      seen.push_back(*message);
      if (wanted(*message)) return message;
    }
  }
  std::optional<Json> Response(int id, std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    return WaitFor([id](const Json& m) { return m.contains("id") && m["id"] == id && !m.contains("method"); },
                   timeout);
  }
  /// The exit status of the server, waiting at most `timeout`; nullopt if it is still running.
  std::optional<int> ExitStatus(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      usleep(10'000);
    }
    return std::nullopt;
  }
  void CloseInput() {
    close(in_);
    in_ = -1;
  }

  std::vector<Json> seen;

 private:
  std::optional<Json> Parse() {
    const auto header_end = buffer_.find("\r\n\r\n");
    if (header_end == std::string::npos) return std::nullopt;
    const auto colon = buffer_.find(':');
    const std::size_t length = std::stoul(buffer_.substr(colon + 1, header_end - colon - 1));
    if (buffer_.size() < header_end + 4 + length) return std::nullopt;
    Json message = Json::parse(buffer_.substr(header_end + 4, length));
    buffer_.erase(0, header_end + 4 + length);
    return message;
  }

  pid_t pid_ = -1;
  int in_ = -1, out_ = -1;
  bool exited_ = false;
  int next_id_ = 1;
  std::string buffer_;
};

}  // namespace lr::test
