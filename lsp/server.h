#pragma once
/// The language server (Language Server Protocol 3.17 over a byte stream, JSON-RPC 2.0).
///
/// Three kinds of threads keep it responsive: the caller's thread reads messages (and marks
/// cancelled requests at once), one thread answers them in order from the latest snapshot, and
/// one thread checks the workspace whenever the documents changed, coalescing edits that arrive
/// while it checks; slow requests (verification) run on threads of their own. No request waits
/// for a check.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "lsp/features.h"
#include "lsp/json_rpc.h"
#include "lsp/workspace.h"

namespace lr::lsp {

struct ServerOptions {
  /// How long the checker waits after an edit for the next one before it checks.
  std::chrono::milliseconds debounce{20};
  /// Where the explanation of a code is, `#LR404` appended; empty: no link.
  std::string docs_url;
  std::string version;  // serverInfo.version
};

class Server {
 public:
  Server(std::ostream& out, ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Reads and serves messages until `exit` or the end of `in`. Returns the process exit code:
  /// 0 after `shutdown` then `exit`, 1 otherwise (as the protocol asks).
  int Run(std::istream& in);

  /// Answers request `id` from a thread of its own with what `job` returns (or the error it
  /// throws), unless the request is cancelled first.
  void RunInBackground(const Json& id, std::function<Json()> job);
  /// Sends a notification to the client.
  void Notify(const std::string& method, Json params);
  /// The snapshot of the last finished check (null before the first).
  std::shared_ptr<const Snapshot> LatestSnapshot() const;
  /// Keeps the kinematic findings (LR6xx) of a verification, per file path key as
  /// DiagnosticsByFile gives them, and publishes them with the check's until that file changes
  /// or the next verification.
  void PublishVerification(std::map<std::string, Json> by_file);

 private:
  void Serve();  // the answering thread
  void Handle(const Json& message);
  Json Initialize(const Json& params);
  void HandleNotification(const std::string& method, const Json& params);
  void ApplyChanges(Document& document, const Json& changes);
  /// What a change asks of the checker: an edit of open documents only (re-checks what depends
  /// on them), or anything else — documents opened or closed, files changed on disk, a new
  /// configuration — which checks the whole workspace again.
  enum class Change { kEdit, kWhole };
  void ScheduleCheck(Change change);
  void CheckLoop();  // the checking thread
  void Publish(const Snapshot& snapshot);
  bool TakeCancelled(const Json& id);
  void SendError(const Json& id, int code, const std::string& message);

  Writer writer_;
  ServerOptions options_;
  FeatureTable features_;
  PositionEncoding encoding_ = PositionEncoding::kUtf16;

  // Messages read, not yet answered; `reading_done_` once `in` ended or `exit` came.
  std::mutex queue_mutex_;
  std::condition_variable queue_ready_;
  std::deque<Json> queue_;
  bool reading_done_ = false;
  std::mutex cancel_mutex_;
  std::set<std::string> cancelled_;  // ids (dumped) of cancelled requests not yet answered

  // What the checker reads: the documents and the workspace. Only the answering thread changes
  // them, under `state_mutex_`; the checker copies them under it.
  mutable std::mutex state_mutex_;
  std::condition_variable state_changed_;
  std::map<std::string, Document> documents_;
  Workspace workspace_;
  std::uint64_t generation_ = 0;  // bumped by every change
  std::uint64_t checked_generation_ = 0;
  bool check_wanted_ = false;
  bool whole_check_wanted_ = true;  // the next check may not start from the last snapshot
  bool watching_files_ = false;     // the client tells of files changed on disk
  std::chrono::steady_clock::time_point check_at_;
  bool stopping_ = false;
  std::shared_ptr<const Snapshot> latest_;
  std::mutex publish_mutex_;          // Publish runs on the checker's and on job threads
  // What the client was last sent for each file with diagnostics on it: a check re-sends only
  // the lists that changed (a library of thousands of files with notes would otherwise cost
  // every keystroke thousands of notifications).
  std::map<std::string, Json> published_;
  std::uint64_t published_run_ = 0;  // CheckRun::id of the snapshot whose findings were sent last
  std::map<std::string, Json> verified_;  // path key → LR6xx diagnostics of the last verify

  bool initialized_ = false;
  bool shutdown_ = false;
  std::atomic<bool> exit_requested_{false};
  std::thread checker_;
  // The indexer builds the symbol index of the latest checked snapshot beside the checks, so
  // that neither a check nor the first hover after it waits for the last one's index; a
  // snapshot that a newer one replaced before its turn is skipped. It starts once the edits
  // pause (kIndexQuiet after the last change): each index of a burst of keystrokes would be
  // obsolete at once and, on a machine with few cores, would take one from the next check.
  void IndexLoop();
  static constexpr std::chrono::milliseconds kIndexQuiet{150};
  std::atomic<std::chrono::steady_clock::rep> last_change_{0};  // steady clock, the last change
  std::mutex index_mutex_;
  std::condition_variable index_wanted_;
  std::shared_ptr<const Snapshot> index_next_;
  std::string index_workcell_;
  bool index_stopping_ = false;
  std::thread indexer_;
  std::mutex jobs_mutex_;
  std::vector<std::thread> jobs_;
};

}  // namespace lr::lsp
