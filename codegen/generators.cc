#include <algorithm>
#include <atomic>
#include <set>
#include <thread>

#include "codegen/generator.h"
#include "codegen/targets.h"

namespace lr {

const std::vector<const Generator*>& Generators() {
  static const std::vector<const Generator*> kAll = [] {
    std::vector<const Generator*> all = {&CppGenerator(), &DotGenerator(), &JavaGenerator(),
                                         &PromelaGenerator(), &ScxmlGenerator()};
    std::sort(all.begin(), all.end(), [](const Generator* a, const Generator* b) { return a->name() < b->name(); });
    return all;
  }();
  return kAll;
}

const Generator* FindGenerator(std::string_view name) {
  for (const Generator* generator : Generators()) {
    if (generator->name() == name) return generator;
  }
  return nullptr;
}

std::vector<const ModelSymbol*> ModelsUsedBy(const Program& program,
                                             const std::vector<const ModelSymbol*>& requested) {
  std::set<const ModelSymbol*> all;
  std::vector<const ModelSymbol*> pending(requested.begin(), requested.end());
  while (!pending.empty()) {
    const ModelSymbol* model = pending.back();
    pending.pop_back();
    if (model == nullptr || !all.insert(model).second) continue;
    for (const ModelSymbol* node : program.info(model).node_models) pending.push_back(node);
  }
  std::vector<const ModelSymbol*> models(all.begin(), all.end());
  std::sort(models.begin(), models.end(),
            [](const ModelSymbol* a, const ModelSymbol* b) { return a->qualified_name < b->qualified_name; });
  return models;
}

void RunGenerators(const Program& program, const std::vector<const ModelSymbol*>& models,
                   const std::vector<const Generator*>& targets,
                   const std::function<void(std::size_t, std::vector<GeneratedFile>)>& consume,
                   unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(targets.size()));
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t t = next++; t < targets.size(); t = next++) {
      consume(t, targets[t]->Generate(program, models));
    }
  };
  std::vector<std::thread> workers;
  for (unsigned w = 1; w < threads; ++w) workers.emplace_back(work);
  work();
  for (std::thread& worker : workers) worker.join();
}

std::string QualifiedPath(const ModelSymbol& model, const std::string& extension) {
  std::string path = model.qualified_name;
  std::replace(path.begin(), path.end(), '.', '/');
  return path + extension;
}

}  // namespace lr
