#include "analysis/program.h"

#include <algorithm>
#include <deque>

namespace lr {

const ParamInfo* ModelInfo::FindParam(std::string_view name) const {
  for (const ParamInfo& param : params) {
    if (param.decl->name.name == name) return &param;
  }
  return nullptr;
}

bool ModelInfo::HasOutcome(std::string_view name) const {
  return std::find(outcomes.begin(), outcomes.end(), name) != outcomes.end();
}

Program::Program(const ModelSet& models, const SymbolTable& symbols)
    : models_(models), symbols_(symbols), infos_(symbols.models().size()) {
  for (std::size_t i = 0; i < infos_.size(); ++i) infos_[i].symbol = &symbols.models()[i];
}

const MethodSignature* Program::FindSignature(const ast::Method* method) const {
  auto it = signatures_.find(method);
  return it == signatures_.end() ? nullptr : &it->second;
}

Program::MethodLookup Program::FindMethod(const InterfaceSymbol* interface,
                                          std::string_view name) const {
  std::set<const InterfaceSymbol*> seen;
  std::deque<const InterfaceSymbol*> queue{interface};
  while (!queue.empty()) {
    const InterfaceSymbol* current = queue.front();
    queue.pop_front();
    if (!seen.insert(current).second) continue;
    for (const ast::Method& method : current->decl->methods) {
      if (method.name.name == name) return {current, &method};
    }
    if (auto it = bases_.find(current); it != bases_.end()) {
      queue.insert(queue.end(), it->second.begin(), it->second.end());
    }
  }
  return {};
}

std::vector<std::string> Program::MethodNames(const InterfaceSymbol* interface) const {
  std::vector<std::string> names;
  std::set<const InterfaceSymbol*> seen;
  std::deque<const InterfaceSymbol*> queue{interface};
  while (!queue.empty()) {
    const InterfaceSymbol* current = queue.front();
    queue.pop_front();
    if (!seen.insert(current).second) continue;
    for (const ast::Method& method : current->decl->methods) names.push_back(method.name.name);
    if (auto it = bases_.find(current); it != bases_.end()) {
      queue.insert(queue.end(), it->second.begin(), it->second.end());
    }
  }
  return names;
}

bool Program::Extends(const InterfaceSymbol* derived, const InterfaceSymbol* base) const {
  std::set<const InterfaceSymbol*> seen;
  std::deque<const InterfaceSymbol*> queue{derived};
  while (!queue.empty()) {
    const InterfaceSymbol* current = queue.front();
    queue.pop_front();
    if (current == base) return true;
    if (!seen.insert(current).second) continue;
    if (auto it = bases_.find(current); it != bases_.end()) {
      queue.insert(queue.end(), it->second.begin(), it->second.end());
    }
  }
  return false;
}

}  // namespace lr
