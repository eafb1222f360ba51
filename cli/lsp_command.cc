// `lightrocks lsp`: the language server (lsp/server.h) on this process's stdin and stdout.
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "lsp/server.h"
#include "lsp/text.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

// The diagnostics reference the codes link to: installed beside the executables
// (PREFIX/share/doc/lightrocks), else the one of the source tree this was built from.
std::string DocsUrl(const char* argv0) {
  std::error_code ec;
  const fs::path exe = fs::weakly_canonical(fs::path(argv0), ec);
  const fs::path candidates[] = {
      exe.parent_path().parent_path() / "share" / "doc" / "lightrocks" / "diagnostics.md",
      fs::path(LR_DOCS_DIR) / "diagnostics.md"};
  for (const fs::path& candidate : candidates) {
    if (fs::is_regular_file(candidate, ec)) {
      return lsp::UriFromPath(fs::weakly_canonical(candidate, ec).generic_string());
    }
  }
  return {};
}

}  // namespace

int RunLspCommand(int debounce_ms, const char* argv0) {
  // The protocol is bytes: no locale, no synchronisation with C stdio, no tied flushes.
  std::ios::sync_with_stdio(false);
  std::cin.tie(nullptr);
  lsp::ServerOptions options;
  options.debounce = std::chrono::milliseconds(debounce_ms);
  options.docs_url = DocsUrl(argv0);
  options.version = LR_VERSION;
  lsp::Server server(std::cout, options);
  return server.Run(std::cin);
}

}  // namespace lr
