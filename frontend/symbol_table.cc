#include "frontend/symbol_table.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "frontend/units.h"

namespace lr {

namespace {

// `a.b.c` (or "" for the root package): parts that are identifiers.
bool IsQualifiedIdentifier(std::string_view text) {
  if (text.empty()) return true;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = std::min(text.find('.', begin), text.size());
    const std::string_view part = text.substr(begin, dot - begin);
    if (part.empty() || !(std::isalpha(static_cast<unsigned char>(part[0])) || part[0] == '_')) {
      return false;
    }
    for (char c : part) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
    }
    if (dot == text.size()) return true;
    begin = dot + 1;
  }
}

}  // namespace

bool IsBuiltinTypeName(std::string_view name) {
  return name == "Pose" || FindQuantityType(name) != nullptr;
}

namespace {

// The symbol a loaded file declares, or nullopt when it declares none.
std::optional<ModelSymbol> SymbolOf(const LoadedFile& loaded, std::size_t file_index) {
  const ast::ModelFile& file = *loaded.ast;
  if (!file.has_model()) return std::nullopt;
  const ast::Identifier& name = *file.model_name();
  if (name.name.empty()) return std::nullopt;
  ModelSymbol symbol;
  // A package or model name that contradicts the file's place (LR006, LR005) is one finding;
  // the model is known by its place, as the users who refer to it expect, so that the
  // mistake does not become an unknown model in every one of them.
  symbol.package = file.package ? file.package->ToString() : std::string();
  if (symbol.package != loaded.folder_package && IsQualifiedIdentifier(loaded.folder_package)) {
    symbol.package = loaded.folder_package;
  }
  symbol.name = name.name;
  if (const std::string stem = std::filesystem::path(loaded.display_path).stem().string();
      stem != name.name && IsQualifiedIdentifier(stem) && stem.find('.') == std::string::npos) {
    symbol.name = stem;
  }
  symbol.qualified_name = symbol.package.empty() ? symbol.name : symbol.package + "." + symbol.name;
  symbol.kind = *file.kind();
  symbol.file_index = file_index;
  symbol.file = &file;
  return symbol;
}

void ReportBuiltinModelName(const ModelSymbol& symbol, DiagnosticSink& sink) {
  const ast::Identifier& name = *symbol.file->model_name();
  if (IsBuiltinTypeName(name.name)) {
    sink.Report(Code::LR102, name.span, "`" + name.name + "` is a built-in type and cannot be defined again");
  }
}

void ReportBuiltinInterfaceName(const ast::Interface& interface, DiagnosticSink& sink) {
  if (IsBuiltinTypeName(interface.name.name)) {
    sink.Report(Code::LR102, interface.name.span,
                "`" + interface.name.name + "` is a built-in type and cannot be declared as an interface");
  }
}

}  // namespace

SymbolTable SymbolTable::Build(const ModelSet& models, DiagnosticSink& sink) {
  SymbolTable table;
  auto indexes = std::make_shared<Indexes>();
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  indexes->model_of_file.assign(models.files.size(), kNone);
  table.models_.reserve(models.files.size());
  for (std::size_t i = 0; i < models.files.size(); ++i) {
    std::optional<ModelSymbol> symbol = SymbolOf(models.files[i], i);
    if (!symbol) continue;
    ReportBuiltinModelName(*symbol, sink);
    auto [it, inserted] = indexes->models.try_emplace(symbol->qualified_name, table.models_.size());
    if (!inserted) {
      const ModelSymbol& first = table.models_[it->second];
      Diagnostic& d = sink.Report(Code::LR102, symbol->file->model_name()->span,
                                  "model `" + symbol->qualified_name + "` is defined twice");
      d.notes.push_back({"first defined here", first.file->model_name()->span});
      continue;
    }
    indexes->model_of_file[i] = table.models_.size();
    table.models_.push_back(std::move(*symbol));
  }
  for (std::size_t m = 0; m < table.models_.size(); ++m) {
    const ModelSymbol& symbol = table.models_[m];
    indexes->packages[symbol.package].push_back(m);
    // Parent packages exist too, so `import a.*` on a folder of folders is not "missing".
    std::string parent = symbol.package;
    while (!parent.empty()) {
      const auto dot = parent.rfind('.');
      parent = dot == std::string::npos ? std::string() : parent.substr(0, dot);
      indexes->packages.try_emplace(parent);
    }
    const auto* diagram = std::get_if<ast::ClassDiagram>(&symbol.file->model);
    if (diagram == nullptr) continue;
    for (const ast::Interface& interface : diagram->interfaces) {
      if (interface.name.name.empty()) continue;
      ReportBuiltinInterfaceName(interface, sink);
      InterfaceSymbol is;
      is.qualified_name = symbol.qualified_name + "." + interface.name.name;
      is.decl = &interface;
      is.diagram = &table.models_[m];
      is.robot_api = diagram->IsRobotApi();
      auto [it, inserted] = indexes->interfaces.try_emplace(is.qualified_name, table.interfaces_.size());
      if (!inserted) {
        Diagnostic& d = sink.Report(Code::LR102, interface.name.span,
                                    "interface `" + interface.name.name +
                                        "` is declared twice in class diagram `" + symbol.name + "`");
        d.notes.push_back({"first declared here", table.interfaces_[it->second].decl->name.span});
        continue;
      }
      table.interfaces_.push_back(std::move(is));
    }
  }
  for (auto& [package, members] : indexes->packages) {
    std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
      return table.models_[a].name < table.models_[b].name;
    });
  }
  table.indexes_ = std::move(indexes);
  return table;
}

std::optional<SymbolTable> SymbolTable::Update(const SymbolTable& previous, const ModelSet& models,
                                               const std::vector<std::size_t>& changed,
                                               DiagnosticSink& sink) {
  if (models.files.size() != previous.indexes_->model_of_file.size()) return std::nullopt;
  SymbolTable table;
  table.models_ = previous.models_;
  table.interfaces_ = previous.interfaces_;
  table.indexes_ = previous.indexes_;
  for (InterfaceSymbol& is : table.interfaces_) {
    is.diagram = table.models_.data() + (is.diagram - previous.models_.data());
  }
  std::vector<Diagnostic> found;
  for (std::size_t i : changed) {
    if (i >= models.files.size()) return std::nullopt;
    const std::optional<ModelSymbol> symbol = SymbolOf(models.files[i], i);
    const ModelSymbol* before = previous.ModelOfFile(i);
    if (symbol.has_value() != (before != nullptr)) return std::nullopt;
    if (!symbol) continue;
    if (symbol->qualified_name != before->qualified_name || symbol->kind != before->kind) return std::nullopt;
    const std::size_t m = static_cast<std::size_t>(before - previous.models_.data());
    table.models_[m].file = symbol->file;
    ReportBuiltinModelName(table.models_[m], sink);
    // The diagram's interfaces, in the order Build met them: the same names and kinds, new trees.
    const auto* diagram = std::get_if<ast::ClassDiagram>(&symbol->file->model);
    std::size_t next = 0;
    for (std::size_t k = 0; k < table.interfaces_.size(); ++k) {
      InterfaceSymbol& is = table.interfaces_[k];
      if (is.diagram != &table.models_[m]) continue;
      if (diagram == nullptr) return std::nullopt;
      while (next < diagram->interfaces.size() && diagram->interfaces[next].name.name.empty()) ++next;
      if (next == diagram->interfaces.size()) return std::nullopt;
      const ast::Interface& interface = diagram->interfaces[next++];
      if (is.qualified_name != symbol->qualified_name + "." + interface.name.name ||
          is.robot_api != diagram->IsRobotApi()) {
        return std::nullopt;
      }
      is.decl = &interface;
      ReportBuiltinInterfaceName(interface, sink);
    }
    if (diagram != nullptr) {
      while (next < diagram->interfaces.size() && diagram->interfaces[next].name.name.empty()) ++next;
      if (next != diagram->interfaces.size()) return std::nullopt;  // one more, or one twice
    }
  }
  return table;
}

bool SymbolTable::SameDeclarations(const SymbolTable& other) const {
  if (models_.size() != other.models_.size() || interfaces_.size() != other.interfaces_.size() ||
      indexes_->model_of_file != other.indexes_->model_of_file) {
    return false;
  }
  for (std::size_t i = 0; i < models_.size(); ++i) {
    const ModelSymbol& a = models_[i];
    const ModelSymbol& b = other.models_[i];
    if (a.qualified_name != b.qualified_name || a.kind != b.kind || a.file_index != b.file_index) {
      return false;
    }
  }
  for (std::size_t i = 0; i < interfaces_.size(); ++i) {
    const InterfaceSymbol& a = interfaces_[i];
    const InterfaceSymbol& b = other.interfaces_[i];
    if (a.qualified_name != b.qualified_name || a.robot_api != b.robot_api ||
        a.diagram - models_.data() != b.diagram - other.models_.data()) {
      return false;
    }
  }
  return true;
}

const ModelSymbol* SymbolTable::FindModel(std::string_view qualified_name) const {
  auto it = indexes_->models.find(qualified_name);
  return it == indexes_->models.end() ? nullptr : &models_[it->second];
}

std::vector<const ModelSymbol*> SymbolTable::ModelsInPackage(std::string_view package) const {
  std::vector<const ModelSymbol*> result;
  auto it = indexes_->packages.find(package);
  if (it == indexes_->packages.end()) return result;
  for (std::size_t index : it->second) result.push_back(&models_[index]);
  return result;
}

bool SymbolTable::PackageExists(std::string_view package) const {
  return indexes_->packages.find(package) != indexes_->packages.end();
}

const InterfaceSymbol* SymbolTable::FindInterface(std::string_view qualified_name) const {
  auto it = indexes_->interfaces.find(qualified_name);
  return it == indexes_->interfaces.end() ? nullptr : &interfaces_[it->second];
}

std::vector<const InterfaceSymbol*> SymbolTable::InterfacesOf(const ModelSymbol& diagram) const {
  std::vector<const InterfaceSymbol*> result;
  for (const InterfaceSymbol& is : interfaces_) {
    if (is.diagram == &diagram) result.push_back(&is);
  }
  return result;
}

const ModelSymbol* SymbolTable::ModelOfFile(std::size_t file_index) const {
  if (file_index >= indexes_->model_of_file.size()) return nullptr;
  const std::size_t m = indexes_->model_of_file[file_index];
  return m == static_cast<std::size_t>(-1) ? nullptr : &models_[m];
}

std::vector<std::string_view> SymbolTable::AllModelNames() const {
  std::vector<std::string_view> names;
  for (const auto& [name, index] : indexes_->models) names.push_back(name);
  return names;
}

}  // namespace lr
