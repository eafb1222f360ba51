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
    : models_(models), symbols_(symbols), infos_(symbols.models().size()),
      uses_(symbols.models().size()) {
  for (std::size_t i = 0; i < infos_.size(); ++i) infos_[i].symbol = &symbols.models()[i];
}

void Program::AdoptResolved(const Program& previous, const std::vector<bool>& redo) {
  const ModelSymbol* old_models = previous.symbols_.models().data();
  const InterfaceSymbol* old_interfaces = previous.symbols_.interfaces().data();
  auto model = [&](const ModelSymbol* old) -> const ModelSymbol* {
    return old == nullptr ? nullptr : &symbols_.models()[static_cast<std::size_t>(old - old_models)];
  };
  auto interface = [&](const InterfaceSymbol* old) -> const InterfaceSymbol* {
    return old == nullptr
               ? nullptr
               : &symbols_.interfaces()[static_cast<std::size_t>(old - old_interfaces)];
  };
  auto type = [&](Type t) {
    t.interface = interface(t.interface);
    return t;
  };
  for (std::size_t i = 0; i < infos_.size(); ++i) {
    if (redo[i]) continue;
    ModelInfo info = previous.infos_[i];
    info.symbol = &symbols_.models()[i];
    for (ParamInfo& param : info.params) param.type = type(param.type);
    for (const ModelSymbol*& node : info.node_models) node = model(node);
    for (std::vector<CallSite>* calls : {&info.execution_calls, &info.rule_calls}) {
      for (CallSite& call : *calls) call.interface = interface(call.interface);
    }
    infos_[i] = std::move(info);
    uses_[i] = previous.uses_[i];
  }
  for (const auto& [workcell, value] : previous.workcells) {
    if (!redo[static_cast<std::size_t>(workcell - old_models)]) workcells.insert_or_assign(model(workcell), value);
  }
  // Bases and signatures belong to the diagram that declares the interface or method.
  for (const auto& [derived, bases] : previous.bases_) {
    if (redo[static_cast<std::size_t>(derived->diagram - old_models)]) continue;
    std::vector<const InterfaceSymbol*>& moved = bases_[interface(derived)];
    moved.clear();
    for (const InterfaceSymbol* base : bases) moved.push_back(interface(base));
  }
  for (const InterfaceSymbol& old : previous.symbols_.interfaces()) {
    if (redo[static_cast<std::size_t>(old.diagram - old_models)]) continue;
    for (const ast::Method& method : old.decl->methods) {
      auto it = previous.signatures_.find(&method);
      if (it == previous.signatures_.end()) continue;
      MethodSignature signature;
      for (const Type& param : it->second.params) signature.params.push_back(type(param));
      signature.result = type(it->second.result);
      signatures_[&method] = std::move(signature);
    }
  }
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
