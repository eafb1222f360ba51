#pragma once
/// Code generators from the statechart IR (analysis/statechart.h). A target is one class with a
/// name; `lightrocks generate --target NAME -o DIR MODEL…` runs it over the requested models and
/// writes the files it returns. Output is a pure function of the models: deterministic bytes.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/program.h"

namespace lr {

struct GeneratedFile {
  std::string path;  // relative to the output folder, `/`-separated
  std::string text;
};

class Generator {
 public:
  virtual ~Generator() = default;
  virtual std::string_view name() const = 0;
  virtual std::string_view description() const = 0;
  /// Files for `models` (the requested skills, tasks and processes; other kinds are skipped).
  virtual std::vector<GeneratedFile> Generate(const Program& program,
                                              const std::vector<const ModelSymbol*>& models) const = 0;
};

/// Every target, in name order. A new target is one class and one line in generators.cc.
const std::vector<const Generator*>& Generators();
const Generator* FindGenerator(std::string_view name);

/// Runs every generator of `targets` over `models`, several at once (a target is a pure function
/// of the checked program, which they only read), and hands each result to `consume(index,
/// files)` on the thread that made it. Up to `threads` threads; 0: one per core.
/// The requested models and every model their nets use, below them, by qualified name.
std::vector<const ModelSymbol*> ModelsUsedBy(const Program& program,
                                             const std::vector<const ModelSymbol*>& requested);

void RunGenerators(const Program& program, const std::vector<const ModelSymbol*>& models,
                   const std::vector<const Generator*>& targets,
                   const std::function<void(std::size_t, std::vector<GeneratedFile>)>& consume,
                   unsigned threads = 0);

}  // namespace lr
