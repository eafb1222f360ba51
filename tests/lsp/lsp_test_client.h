#pragma once
// A client for the language server in tests: lr::lsp::Server runs Server::Run on a thread of its
// own over a pair of pipes; requests are sent and their answers awaited one by one, with a
// timeout, and notifications are kept to be awaited too.

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <sstream>
#include <ext/stdio_filebuf.h>
#include <functional>
#include <istream>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>

#include "lsp/json_rpc.h"
#include "lsp/server.h"
#include "lsp/text.h"

namespace lr::lsp::testing {

/// The bytes of a file (a shipped model the tests open).
inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class LspTestClient {
 public:
  /// `debounce`: how long the server's checker waits after a change (short, so tests run fast).
  explicit LspTestClient(std::chrono::milliseconds debounce = std::chrono::milliseconds(5)) {
    int to_server[2];
    int from_server[2];
    if (::pipe(to_server) != 0 || ::pipe(from_server) != 0) throw std::runtime_error("pipe() failed");
    server_in_buf_ = std::make_unique<__gnu_cxx::stdio_filebuf<char>>(to_server[0], std::ios::in);
    client_out_buf_ = std::make_unique<__gnu_cxx::stdio_filebuf<char>>(to_server[1], std::ios::out);
    server_out_buf_ = std::make_unique<__gnu_cxx::stdio_filebuf<char>>(from_server[1], std::ios::out);
    client_in_buf_ = std::make_unique<__gnu_cxx::stdio_filebuf<char>>(from_server[0], std::ios::in);
    server_in_ = std::make_unique<std::istream>(server_in_buf_.get());
    server_out_ = std::make_unique<std::ostream>(server_out_buf_.get());
    client_out_ = std::make_unique<std::ostream>(client_out_buf_.get());
    client_in_ = std::make_unique<std::istream>(client_in_buf_.get());
    ServerOptions options;
    options.debounce = debounce;
    options.version = "test";
    server_ = std::make_unique<Server>(*server_out_, options);
    server_thread_ = std::thread([this] {
      exit_code_ = server_->Run(*server_in_);
    });
    reader_ = std::thread([this] { ReadLoop(); });
  }

  ~LspTestClient() {
    if (!stopped_) {
      try {
        Request("shutdown", nullptr);
      } catch (const std::exception&) {
      }
      Notify("exit", Json::object());
    }
    client_out_->flush();
    client_out_buf_->close();  // the server reads the end of its input
    if (server_thread_.joinable()) server_thread_.join();
    server_.reset();  // joins the checker and the background jobs: nothing writes any more
    server_out_->flush();
    server_out_buf_->close();  // the reader sees the end of the server's output
    if (reader_.joinable()) reader_.join();
  }

  LspTestClient(const LspTestClient&) = delete;
  LspTestClient& operator=(const LspTestClient&) = delete;

  /// `initialize` with the folder `folder` and `initialization_options`, then `initialized`.
  /// `watch_files`: the client registers the server's file watchers, as VS Code does.
  Json Initialize(const std::string& folder, Json initialization_options = Json::object(), bool watch_files = false) {
    Json workspace{{"workspaceEdit", {{"documentChanges", true}, {"resourceOperations", Json::array({"rename"})}}}};
    if (watch_files) workspace["didChangeWatchedFiles"] = {{"dynamicRegistration", true}};
    Json params{{"processId", nullptr},
                {"rootUri", UriFromPath(folder)},
                {"capabilities", {{"workspace", std::move(workspace)}}},
                {"initializationOptions", std::move(initialization_options)}};
    Json result = Request("initialize", params);
    Notify("initialized", Json::object());
    return result;
  }

  void Notify(const std::string& method, Json params) {
    Send({{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}});
  }

  /// Sends a request and waits for its response (the whole message: `result` or `error`).
  Json RequestMessage(const std::string& method, Json params,
                      std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
    const int id = next_id_++;
    Send({{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", std::move(params)}});
    std::optional<Json> answer = Await([id](const Json& m) { return m.contains("id") && m["id"] == id &&
                                                                     !m.contains("method"); },
                                       timeout);
    if (!answer) throw std::runtime_error("no answer to `" + method + "` in time");
    return *answer;
  }

  /// The result of a request; throws when it answered with an error.
  Json Request(const std::string& method, Json params,
               std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
    Json answer = RequestMessage(method, std::move(params), timeout);
    if (answer.contains("error")) throw std::runtime_error("`" + method + "` failed: " + answer["error"].dump());
    if (method == "shutdown") stopped_ = true;
    return answer.value("result", Json());
  }

  /// Waits for a notification `method` whose params satisfy `match`, and takes it.
  std::optional<Json> AwaitNotification(const std::string& method, const std::function<bool(const Json&)>& match,
                                        std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
    return Await([&](const Json& m) { return m.value("method", "") == method && match(m.value("params", Json())); },
                 timeout);
  }

  /// Waits for the first check of the workspace: its first `publishDiagnostics` (the shipped
  /// models hold faulty examples, so there is one).
  void AwaitFirstCheck() {
    if (!AwaitNotification("textDocument/publishDiagnostics", [](const Json&) { return true; })) {
      throw std::runtime_error("the workspace was never checked");
    }
  }

  /// Waits until the latest check saw the current text of `path`: a file without findings gets
  /// no diagnostics, so this asks `textDocument/prepareRename`, which answers ContentModified
  /// (-32801) until then.
  void AwaitCurrent(const std::string& path) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
      const Json answer = RequestMessage(
          "textDocument/prepareRename",
          {{"textDocument", {{"uri", UriFromPath(path)}}}, {"position", {{"line", 0}, {"character", 0}}}});
      if (!answer.contains("error") || answer["error"].value("code", 0) != error_code::kContentModified) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    throw std::runtime_error("the check never caught up with " + path);
  }

  /// Opens `path` as a document with `text` and waits until a check saw it.
  void OpenAndWait(const std::string& path, const std::string& text, int version = 1) {
    Notify("textDocument/didOpen", {{"textDocument",
                                     {{"uri", UriFromPath(path)}, {"languageId", "lightrocks"},
                                      {"version", version}, {"text", text}}}});
    AwaitCurrent(path);
  }

  int exit_code() const { return exit_code_; }

 private:
  void Send(const Json& message) {
    const std::string body = message.dump();
    std::lock_guard<std::mutex> lock(send_mutex_);
    *client_out_ << "Content-Length: " << body.size() << "\r\n\r\n" << body;
    client_out_->flush();
  }

  void ReadLoop() {
    std::string body, error;
    while (true) {
      const ReadStatus status = ReadMessage(*client_in_, body, error);
      if (status == ReadStatus::kEnd) break;
      if (status == ReadStatus::kMalformed) continue;
      Json message = Json::parse(body, nullptr, false);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        received_.push_back(std::move(message));
      }
      arrived_.notify_all();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ended_ = true;
    arrived_.notify_all();
  }

  std::optional<Json> Await(const std::function<bool(const Json&)>& match, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock<std::mutex> lock(mutex_);
    std::size_t seen = 0;
    while (true) {
      for (; seen < received_.size(); ++seen) {
        if (match(received_[seen])) {
          Json found = std::move(received_[seen]);
          received_.erase(received_.begin() + static_cast<std::ptrdiff_t>(seen));
          return found;
        }
      }
      if (ended_) return std::nullopt;
      if (arrived_.wait_until(lock, deadline) == std::cv_status::timeout && seen == received_.size()) {
        return std::nullopt;
      }
    }
  }

  std::unique_ptr<__gnu_cxx::stdio_filebuf<char>> server_in_buf_, client_out_buf_, server_out_buf_, client_in_buf_;
  std::unique_ptr<std::istream> server_in_;
  std::unique_ptr<std::ostream> server_out_;
  std::unique_ptr<std::ostream> client_out_;
  std::unique_ptr<std::istream> client_in_;
  std::unique_ptr<Server> server_;
  std::thread server_thread_;
  std::thread reader_;
  std::mutex send_mutex_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<Json> received_;
  bool ended_ = false;
  bool stopped_ = false;
  int next_id_ = 1;
  int exit_code_ = -1;
};

}  // namespace lr::lsp::testing
