#include <algorithm>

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

std::string QualifiedPath(const ModelSymbol& model, const std::string& extension) {
  std::string path = model.qualified_name;
  std::replace(path.begin(), path.end(), '.', '/');
  return path + extension;
}

}  // namespace lr
