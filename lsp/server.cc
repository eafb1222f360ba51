#include "lsp/server.h"

#include <sys/resource.h>
#include <unistd.h>

#include <istream>
#include <utility>

#include "lsp/index.h"
#include "lsp/text.h"

namespace lr::lsp {
namespace {

std::string IdKey(const Json& id) { return id.dump(); }

Json ResultMessage(const Json& id, Json result) {
  return Json{{"jsonrpc", "2.0"}, {"id", id}, {"result", std::move(result)}};
}

// The workspace folder of `initialize`: the first workspace folder, else rootUri, else rootPath.
std::string FolderOf(const Json& params) {
  if (const auto folders = params.find("workspaceFolders");
      folders != params.end() && folders->is_array() && !folders->empty() &&
      (*folders)[0].is_object() && (*folders)[0].contains("uri") && (*folders)[0]["uri"].is_string()) {
    return PathFromUri((*folders)[0]["uri"].get<std::string>());
  }
  if (const auto root = params.find("rootUri"); root != params.end() && root->is_string()) {
    return PathFromUri(root->get<std::string>());
  }
  if (const auto root = params.find("rootPath"); root != params.end() && root->is_string()) {
    return SourceOverlays::Key(root->get<std::string>());
  }
  return {};
}

}  // namespace

Server::Server(std::ostream& out, ServerOptions options)
    : writer_(out), options_(std::move(options)) {
  RegisterNavigation(features_);
  RegisterEditing(features_);
  RegisterCompletion(features_);
  RegisterStructure(features_);
  RegisterViews(features_);
}

Server::~Server() {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    stopping_ = true;
  }
  state_changed_.notify_all();
  if (checker_.joinable()) checker_.join();
  {
    std::lock_guard<std::mutex> lock(index_mutex_);
    index_stopping_ = true;
  }
  index_wanted_.notify_all();
  if (indexer_.joinable()) indexer_.join();
  std::lock_guard<std::mutex> lock(jobs_mutex_);
  for (std::thread& job : jobs_) {
    if (job.joinable()) job.join();
  }
}

int Server::Run(std::istream& in) {
  std::thread answering([this] { Serve(); });
  std::string body, error;
  while (!exit_requested_) {
    const ReadStatus status = ReadMessage(in, body, error);
    if (status == ReadStatus::kEnd) break;
    if (status == ReadStatus::kMalformed) {
      Notify("window/logMessage", {{"type", 1}, {"message", "lightrocks lsp: skipped " + error}});
      continue;
    }
    Json message = Json::parse(body, nullptr, false);
    if (message.is_discarded() || !message.is_object()) {
      writer_.Send({{"jsonrpc", "2.0"},
                    {"id", nullptr},
                    {"error", {{"code", error_code::kParseError},
                               {"message", message.is_discarded() ? "not JSON" : "not an object"}}}});
      continue;
    }
    // Cancellation takes effect at once, while the answering thread may be busy.
    if (message.value("method", "") == "$/cancelRequest" && message.contains("params") &&
        message["params"].is_object() && message["params"].contains("id")) {
      std::lock_guard<std::mutex> lock(cancel_mutex_);
      cancelled_.insert(IdKey(message["params"]["id"]));
      continue;
    }
    const bool exit = message.value("method", "") == "exit";
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      queue_.push_back(std::move(message));
    }
    queue_ready_.notify_one();
    if (exit) break;
  }
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    reading_done_ = true;
  }
  queue_ready_.notify_one();
  answering.join();
  return shutdown_ && exit_requested_ ? 0 : 1;
}

void Server::Serve() {
  while (true) {
    Json message;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_ready_.wait(lock, [&] { return !queue_.empty() || reading_done_; });
      if (queue_.empty()) return;
      message = std::move(queue_.front());
      queue_.pop_front();
    }
    Handle(message);
    if (exit_requested_) return;
  }
}

bool Server::TakeCancelled(const Json& id) {
  std::lock_guard<std::mutex> lock(cancel_mutex_);
  return cancelled_.erase(IdKey(id)) > 0;
}

void Server::SendError(const Json& id, int code, const std::string& message) {
  writer_.Send({{"jsonrpc", "2.0"}, {"id", id}, {"error", {{"code", code}, {"message", message}}}});
}

void Server::Notify(const std::string& method, Json params) {
  writer_.Send({{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}});
}

std::shared_ptr<const Snapshot> Server::LatestSnapshot() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return latest_;
}

void Server::Handle(const Json& message) {
  const auto method_it = message.find("method");
  const bool has_id = message.contains("id") &&
                      (message["id"].is_number_integer() || message["id"].is_string());
  if (method_it == message.end() || !method_it->is_string()) {
    // A response to one of our requests, or nonsense with an id.
    if (has_id && !message.contains("result") && !message.contains("error")) {
      SendError(message["id"], error_code::kInvalidRequest, "a request without a method");
    }
    return;
  }
  const std::string method = *method_it;
  const Json params = message.contains("params") ? message["params"] : Json::object();
  if (!has_id) {
    if (message.contains("id")) return;  // an id that is neither number nor string
    try {
      HandleNotification(method, params);
    } catch (const std::exception& e) {
      Notify("window/logMessage",
             {{"type", 1}, {"message", "lightrocks lsp: " + method + ": " + e.what()}});
    }
    return;
  }
  const Json& id = message["id"];
  if (TakeCancelled(id)) {
    SendError(id, error_code::kRequestCancelled, "cancelled");
    return;
  }
  try {
    if (method == "initialize") {
      writer_.Send(ResultMessage(id, Initialize(params)));
      return;
    }
    if (!initialized_) {
      SendError(id, error_code::kServerNotInitialized, "`initialize` first");
      return;
    }
    if (shutdown_) {
      SendError(id, error_code::kInvalidRequest, "the server is shutting down");
      return;
    }
    if (method == "shutdown") {
      shutdown_ = true;
      writer_.Send(ResultMessage(id, nullptr));
      return;
    }
    const auto handler = features_.requests.find(method);
    if (handler == features_.requests.end()) {
      SendError(id, error_code::kMethodNotFound, "no method `" + method + "`");
      return;
    }
    if (!params.is_object() && !params.is_array()) {
      SendError(id, error_code::kInvalidParams, "params must be an object");
      return;
    }
    const std::shared_ptr<const Snapshot> snapshot = LatestSnapshot();
    // Read without a copy: only this thread changes the documents and the workspace (the
    // checker copies them under the lock), so nothing changes them while the handler runs.
    RequestContext context{snapshot.get(), documents_, workspace_, encoding_, this, id, false};
    Json result = handler->second(context, params);
    if (context.answered_later) return;
    writer_.Send(ResultMessage(id, std::move(result)));
  } catch (const RequestError& e) {
    SendError(id, e.code, e.what());
  } catch (const Json::exception& e) {
    SendError(id, error_code::kInvalidParams, e.what());
  } catch (const std::exception& e) {
    SendError(id, error_code::kInternalError, e.what());
  }
}

Json Server::Initialize(const Json& params) {
  if (!params.is_object()) throw RequestError(error_code::kInvalidParams, "params must be an object");
  // UTF-8 positions when the client can take them: no conversion, no surrogate pairs.
  encoding_ = PositionEncoding::kUtf16;
  std::string encoding_name = "utf-16";
  if (const auto general = params.find("capabilities"); general != params.end() && general->is_object()) {
    const Json& caps = *general;
    if (caps.contains("general") && caps["general"].is_object() &&
        caps["general"].contains("positionEncodings") && caps["general"]["positionEncodings"].is_array()) {
      for (const Json& e : caps["general"]["positionEncodings"]) {
        if (e == "utf-8") {
          encoding_ = PositionEncoding::kUtf8;
          encoding_name = "utf-8";
        }
      }
    }
  }
  // Files changed on disk by others (a `git pull`) reach the server only if the client watches
  // them for it; otherwise a save checks the whole workspace again.
  const Json* watch = nullptr;
  if (const auto caps = params.find("capabilities"); caps != params.end() && caps->is_object() &&
      caps->contains("workspace") && (*caps)["workspace"].is_object()) {
    const Json& workspace = (*caps)["workspace"];
    if (workspace.contains("didChangeWatchedFiles") && workspace["didChangeWatchedFiles"].is_object()) {
      watch = &workspace["didChangeWatchedFiles"];
    }
  }
  watching_files_ = watch != nullptr && watch->value("dynamicRegistration", false) == true;
  WorkspaceSettings settings;
  settings.folder = FolderOf(params);
  if (const auto init = params.find("initializationOptions"); init != params.end() && init->is_object()) {
    if (init->contains("workcell") && (*init)["workcell"].is_string()) {
      settings.workcell = (*init)["workcell"].get<std::string>();
    }
  }
  std::string error;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    workspace_.Configure(settings, error);
  }
  if (!error.empty()) {
    Notify("window/showMessage", {{"type", 1}, {"message", "lightrocks: " + error}});
  }
  initialized_ = true;
  Json capabilities = features_.capabilities;
  capabilities["positionEncoding"] = encoding_name;
  capabilities["textDocumentSync"] = {{"openClose", true}, {"change", 2}, {"save", {{"includeText", false}}}};
  capabilities["workspace"] = {{"workspaceFolders", {{"supported", true}, {"changeNotifications", false}}}};
  checker_ = std::thread([this] { CheckLoop(); });
  indexer_ = std::thread([this] { IndexLoop(); });
  ScheduleCheck(Change::kWhole);
  return {{"capabilities", capabilities},
          {"serverInfo", {{"name", "lightrocks"}, {"version", options_.version}}}};
}

void Server::HandleNotification(const std::string& method, const Json& params) {
  if (method == "exit") {
    exit_requested_ = true;
    return;
  }
  if (!initialized_ || !params.is_object()) return;
  const auto document_path = [&]() -> std::string {
    if (!params.contains("textDocument") || !params["textDocument"].is_object()) return {};
    const Json& doc = params["textDocument"];
    if (!doc.contains("uri") || !doc["uri"].is_string()) return {};
    return PathFromUri(doc["uri"].get<std::string>());
  };
  if (method == "initialized") {
    if (watching_files_) {
      Json watchers = Json::array();
      for (const char* glob : {"**/*.{cd,action,skill,task,process,workcell}", "**/*.{urdf,srdf}",
                               "**/lightrocks.toml"}) {
        watchers.push_back({{"globPattern", glob}});
      }
      writer_.Send({{"jsonrpc", "2.0"},
                    {"id", "lightrocks/watch-files"},
                    {"method", "client/registerCapability"},
                    {"params",
                     {{"registrations",
                       {{{"id", "lightrocks/watched-files"},
                         {"method", "workspace/didChangeWatchedFiles"},
                         {"registerOptions", {{"watchers", watchers}}}}}}}}});
    }
  } else if (method == "textDocument/didOpen") {
    const std::string path = document_path();
    if (path.empty()) return;
    const Json& doc = params["textDocument"];
    Document document;
    document.path = path;
    document.uri = doc.value("uri", "");
    document.language_id = doc.contains("languageId") && doc["languageId"].is_string()
                               ? doc["languageId"].get<std::string>() : "";
    document.version = doc.contains("version") && doc["version"].is_number_integer()
                           ? doc["version"].get<std::int64_t>() : 0;
    document.text = doc.contains("text") && doc["text"].is_string() ? doc["text"].get<std::string>() : "";
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      documents_[path] = std::move(document);
    }
    // Opening and closing change one file's text, which a re-check handles; the disk may have
    // changed meanwhile too, which only a whole check sees unless the client reports it.
    ScheduleCheck(watching_files_ ? Change::kEdit : Change::kWhole);
  } else if (method == "textDocument/didChange") {
    const std::string path = document_path();
    if (path.empty() || !params.contains("contentChanges")) return;
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      const auto it = documents_.find(path);
      if (it == documents_.end()) return;
      ApplyChanges(it->second, params["contentChanges"]);
      std::lock_guard<std::mutex> verified_lock(publish_mutex_);
      verified_.erase(path);  // its kinematic findings point into the old text
      const Json& doc = params["textDocument"];
      if (doc.contains("version") && doc["version"].is_number_integer()) {
        it->second.version = doc["version"].get<std::int64_t>();
      }
    }
    ScheduleCheck(Change::kEdit);
  } else if (method == "textDocument/didClose") {
    const std::string path = document_path();
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      documents_.erase(path);
    }
    ScheduleCheck(watching_files_ ? Change::kEdit : Change::kWhole);
  } else if (method == "textDocument/didSave") {
    // A save changes no text the server has; without watched files it is the moment to see
    // what changed on disk meanwhile.
    if (!watching_files_) ScheduleCheck(Change::kWhole);
  } else if (method == "workspace/didChangeWatchedFiles") {
    ScheduleCheck(Change::kWhole);
  } else if (method == "workspace/didChangeConfiguration") {
    // `{"settings": {"lightrocks": {"workcell": …}}}`: a new workcell is checked from now on.
    if (params.contains("settings") && params["settings"].is_object() &&
        params["settings"].contains("lightrocks") && params["settings"]["lightrocks"].is_object()) {
      const Json& settings = params["settings"]["lightrocks"];
      if (settings.contains("workcell") && settings["workcell"].is_string()) {
        std::string error;
        std::lock_guard<std::mutex> lock(state_mutex_);
        WorkspaceSettings changed = workspace_.settings();
        changed.workcell = settings["workcell"].get<std::string>();
        workspace_.Configure(changed, error);
      }
    }
    ScheduleCheck(Change::kWhole);
  }
}

void Server::ApplyChanges(Document& document, const Json& changes) {
  if (!changes.is_array()) return;
  for (const Json& change : changes) {
    if (!change.is_object() || !change.contains("text") || !change["text"].is_string()) continue;
    const std::string& text = change["text"].get_ref<const std::string&>();
    if (!change.contains("range") || !change["range"].is_object()) {
      document.text = text;
      continue;
    }
    const LineIndex lines(document.text);
    const Json& range = change["range"];
    std::uint32_t begin = lines.Offset(range.value("start", Json::object()), encoding_);
    std::uint32_t end = lines.Offset(range.value("end", Json::object()), encoding_);
    if (end < begin) std::swap(begin, end);
    document.text.replace(begin, end - begin, text);
  }
}

void Server::ScheduleCheck(Change change) {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    ++generation_;
    check_wanted_ = true;
    if (change == Change::kWhole) whole_check_wanted_ = true;
    check_at_ = std::chrono::steady_clock::now() + options_.debounce;
  }
  last_change_ = std::chrono::steady_clock::now().time_since_epoch().count();
  state_changed_.notify_all();
}

void Server::CheckLoop() {
  while (true) {
    std::map<std::string, Document> documents;
    Workspace workspace;
    std::uint64_t generation = 0;
    std::shared_ptr<const Snapshot> previous;
    {
      std::unique_lock<std::mutex> lock(state_mutex_);
      while (!stopping_) {
        if (!check_wanted_) {
          state_changed_.wait(lock);
          continue;
        }
        if (std::chrono::steady_clock::now() >= check_at_) break;
        state_changed_.wait_until(lock, check_at_);
      }
      if (stopping_) return;
      check_wanted_ = false;
      if (!whole_check_wanted_) previous = latest_;
      whole_check_wanted_ = false;
      documents = documents_;
      workspace = workspace_;
      generation = generation_;
    }
    std::shared_ptr<const Snapshot> snapshot;
    const auto started = std::chrono::steady_clock::now();
    try {
      snapshot = workspace.Check(documents, generation, previous.get());
    } catch (const std::exception& e) {
      Notify("window/logMessage", {{"type", 1}, {"message", std::string("lightrocks lsp: check failed: ") + e.what()}});
      std::lock_guard<std::mutex> lock(state_mutex_);
      whole_check_wanted_ = true;
      continue;
    }
    bool current = false;
    std::shared_ptr<const Snapshot> replaced;
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      replaced = std::move(latest_);
      latest_ = snapshot;
      checked_generation_ = generation;
      current = generation == generation_;
    }
    // Findings of a text that has changed since would point at the wrong places; the check of
    // the newer text follows.
    if (current) Publish(*snapshot);
    // For clients and benchmarks that want to know when a check is done, findings or none.
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    Notify("lightrocks/checkFinished", {{"generation", generation},
                                        {"current", current},
                                        {"files", snapshot->run->models.files.size()},
                                        {"findings", snapshot->run->diagnostics.size()},
                                        {"incremental", snapshot->run->incremental},
                                        {"modelsChecked", snapshot->run->incremental
                                                              ? snapshot->run->models_rechecked
                                                              : snapshot->run->program->infos().size()},
                                        {"milliseconds", ms}});
    // Freeing a snapshot of a large workspace (its trees are shared, but its program, findings
    // and symbol index are not) takes milliseconds: done once the findings are out, and here
    // rather than on the indexer, which may be busy for a second with a whole index while the
    // replaced snapshots of every edit meanwhile would pile up.
    replaced = nullptr;
    previous = nullptr;
    // The symbol index of the new snapshot, built beside the next check rather than by the
    // first hover or definition after the edit, which would wait for it.
    if (current) {
      {
        std::lock_guard<std::mutex> lock(index_mutex_);
        index_next_ = snapshot;
        index_workcell_ = workspace.workcell();
      }
      index_wanted_.notify_one();
    }
  }
}

void Server::IndexLoop() {
  // Background work: on a busy machine the checks (what the user waits for after typing) come
  // first. Lowering a thread's own priority needs no privilege.
  setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
  while (true) {
    std::shared_ptr<const Snapshot> snapshot;
    std::string workcell;
    {
      std::unique_lock<std::mutex> lock(index_mutex_);
      index_wanted_.wait(lock, [&] {
        return index_stopping_ || index_next_ != nullptr;
      });
      // Until the edits pause; a newer snapshot that comes meanwhile takes this one's place.
      while (!index_stopping_) {
        if (index_next_ != nullptr) {
          std::shared_ptr<const Snapshot> older = std::exchange(snapshot, std::move(index_next_));
          index_next_ = nullptr;
          workcell = index_workcell_;
          // Freed (milliseconds for a large workspace) without the lock the checker takes.
          lock.unlock();
          older = nullptr;
          lock.lock();
          continue;
        }
        const std::chrono::steady_clock::time_point due{
            std::chrono::steady_clock::duration(last_change_.load())};
        if (std::chrono::steady_clock::now() >= due + kIndexQuiet) break;
        index_wanted_.wait_until(lock, due + kIndexQuiet);
      }
      if (index_stopping_) return;
    }
    if (snapshot != nullptr) SymbolIndex::Of(*snapshot, workcell);
  }
}

void Server::PublishVerification(std::map<std::string, Json> by_file) {
  {
    std::lock_guard<std::mutex> lock(publish_mutex_);
    verified_.clear();
    for (auto& [path, params] : by_file) {
      Json kinematic = Json::array();
      for (Json& d : params["diagnostics"]) {
        if (d.value("code", "").rfind("LR6", 0) != 0) continue;
        if (!options_.docs_url.empty()) {
          d["codeDescription"] = {{"href", options_.docs_url + "#" + d["code"].get<std::string>()}};
        }
        kinematic.push_back(std::move(d));
      }
      if (!kinematic.empty()) verified_[path] = std::move(kinematic);
    }
  }
  if (const std::shared_ptr<const Snapshot> snapshot = LatestSnapshot()) Publish(*snapshot);
}

void Server::Publish(const Snapshot& snapshot) {
  if (snapshot.run == nullptr) return;
  std::lock_guard<std::mutex> lock(publish_mutex_);
  // After a re-check of what was sent last, only the re-checked files' findings can differ (the
  // others' are taken over as they were): only those are turned into protocol messages.
  const std::optional<std::vector<bool>> rechecked = snapshot.run->RecheckedSince(published_run_);
  // The files whose lists are made: the re-checked ones, the open documents (each gets its list)
  // and those with kinematic findings (merged into their lists below).
  std::vector<bool> rechecked_id;
  const auto id_of = [&](const std::string& path) -> FileId {
    const auto file = snapshot.file_of_path->find(path);
    return file == snapshot.file_of_path->end() ? kNoFile : snapshot.run->models.files[file->second].id;
  };
  if (rechecked) {
    rechecked_id.assign(snapshot.run->models.sources.size(), false);
    for (std::size_t i = 0; i < rechecked->size(); ++i) {
      const FileId id = snapshot.run->models.files[i].id;
      if ((*rechecked)[i] && id != kNoFile) rechecked_id[id] = true;
    }
    for (const auto& [path, version] : snapshot.versions) {
      if (const FileId id = id_of(path); id != kNoFile) rechecked_id[id] = true;
    }
    for (const auto& [path, kinematic] : verified_) {
      if (const FileId id = id_of(path); id != kNoFile) rechecked_id[id] = true;
    }
  }
  const auto may_differ = [&](const std::string& path) {
    if (!rechecked) return true;
    const FileId id = id_of(path);
    return id == kNoFile || rechecked_id[id];
  };
  std::map<std::string, Json> by_file;
  if (rechecked) {
    std::vector<Diagnostic> differing;
    for (const Diagnostic& d : snapshot.run->diagnostics) {
      if (!d.span.valid() || (d.span.file < rechecked_id.size() && rechecked_id[d.span.file])) differing.push_back(d);
    }
    by_file = DiagnosticsByFile(differing, snapshot.run->models.sources, encoding_, options_.docs_url);
  } else {
    by_file = DiagnosticsByFile(snapshot, encoding_, options_.docs_url);
  }
  published_run_ = snapshot.run->id;
  // Every open document gets its list, empty or not: the editor knows its text was checked.
  for (const auto& [path, version] : snapshot.versions) {
    if (by_file.count(path) == 0) {
      by_file[path] = {{"uri", UriFromPath(path)}, {"diagnostics", Json::array()}};
    }
  }
  for (const auto& [path, kinematic] : verified_) {
    Json& params = by_file[path];
    if (params.is_null()) params = {{"uri", UriFromPath(path)}, {"diagnostics", Json::array()}};
    for (const Json& d : kinematic) params["diagnostics"].push_back(d);
  }
  // A file that had diagnostics and has none now gets its empty list.
  for (const auto& [path, sent] : published_) {
    if (by_file.count(path) == 0 && may_differ(path)) {
      by_file[path] = {{"uri", UriFromPath(path)}, {"diagnostics", Json::array()}};
    }
  }
  for (auto& [path, params] : by_file) {
    const auto version = snapshot.versions.find(path);
    const bool open = version != snapshot.versions.end();
    if (open) params["version"] = version->second;
    // Files not open in the editor are sent again only when their list changed.
    const auto sent = published_.find(path);
    if (!open && sent != published_.end() && sent->second == params) continue;
    if (params["diagnostics"].empty()) {
      if (sent != published_.end()) published_.erase(sent);
    } else {
      published_[path] = params;
    }
    Notify("textDocument/publishDiagnostics", std::move(params));
  }
}

void Server::RunInBackground(const Json& id, std::function<Json()> job) {
  std::lock_guard<std::mutex> lock(jobs_mutex_);
  jobs_.emplace_back([this, id, job = std::move(job)] {
    try {
      Json result = job();
      if (TakeCancelled(id)) {
        SendError(id, error_code::kRequestCancelled, "cancelled");
      } else {
        writer_.Send(ResultMessage(id, std::move(result)));
      }
    } catch (const RequestError& e) {
      SendError(id, e.code, e.what());
    } catch (const std::exception& e) {
      SendError(id, error_code::kInternalError, e.what());
    }
  });
}

}  // namespace lr::lsp
