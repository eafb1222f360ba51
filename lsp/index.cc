#include "lsp/index.h"

#include <algorithm>
#include <functional>
#include <unordered_map>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "analysis/program.h"
#include "analysis/scope.h"
#include "frontend/token.h"

namespace lr::lsp {
namespace fs = std::filesystem;

std::string_view Spelling(SymbolKind kind) {
  switch (kind) {
    case SymbolKind::kModel: return "model";
    case SymbolKind::kInterface: return "interface";
    case SymbolKind::kMethod: return "method";
    case SymbolKind::kNode: return "node";
    case SymbolKind::kOutcome: return "outcome";
    case SymbolKind::kParameter: return "parameter";
    case SymbolKind::kPose: return "taught pose";
    case SymbolKind::kLink: return "link";
    case SymbolKind::kWorkcellItem: return "workcell item";
  }
  return "symbol";
}

bool IsPlainIdentifier(std::string_view name, bool in_workcell) {
  if (name.empty()) return false;
  const auto start = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (!start(name.front())) return false;
  for (char c : name) {
    if (!start(c) && !(c >= '0' && c <= '9')) return false;
  }
  if (KeywordKind(name) != TokenKind::kIdentifier) return false;
  return !in_workcell || !IsWorkcellKeyword(name);
}

// Fills a SymbolIndex: the declarations of every model first, then the uses, file by file.
class IndexBuilder {
 public:
  IndexBuilder(SymbolIndex& index, const Snapshot& snapshot)
      : index_(index), snapshot_(snapshot), run_(*snapshot.run) {}

  void Build() {
    FindWorkcell();
    owned_.assign(run_.symbols->models().size(), {});
    model_symbol_.assign(run_.symbols->models().size(), kNone);
    for (const ModelSymbol& model : run_.symbols->models()) Declare(model);
    for (std::size_t i = 0; i < run_.models.files.size(); ++i) IndexFile(i);
    SortOccurrences([](FileId) { return true; });
    Finish();
  }

  /// `earlier`'s index taken over for the files that did not change since it was built (not in
  /// `rechecked`), the rest indexed again. False when that cannot be done (the declarations
  /// differ, or a re-checked file holds a workcell, whose URDF links are shared by every
  /// workcell naming them): then Build.
  bool Update(const SymbolIndex& earlier, const std::vector<bool>& rechecked) {
    const std::vector<ModelSymbol>& models = run_.symbols->models();
    if (earlier.owned_.size() != models.size() || rechecked.size() != run_.models.files.size()) return false;
    for (const ModelSymbol& model : models) {
      if (rechecked[model.file_index] && model.kind == ast::ModelKind::kWorkcell) return false;
    }
    FindWorkcell();
    owned_.assign(models.size(), {});
    model_symbol_.assign(models.size(), kNone);
    // The interfaces of this run's table by declaration: an unchanged diagram's are the same
    // declarations under new symbols.
    std::unordered_map<const ast::Interface*, const InterfaceSymbol*> interface_of;
    for (const InterfaceSymbol& interface : run_.symbols->interfaces()) interface_of[interface.decl] = &interface;
    std::vector<std::size_t> moved(earlier.symbols_.size(), kNone);  // earlier id → id here
    for (std::size_t m = 0; m < models.size(); ++m) {
      if (rechecked[models[m].file_index]) {
        Declare(models[m]);
        continue;
      }
      for (std::size_t id : earlier.owned_[m]) {
        // The earlier symbol's model and interface belong to an earlier symbol table, which may
        // be gone: replaced by this table's, found by index and by declaration.
        IndexedSymbol symbol = earlier.symbols_[id];
        symbol.model = &models[m];
        if (const ast::Interface* decl = earlier.interface_decl_[id]) {
          const auto it = interface_of.find(decl);
          if (it == interface_of.end()) return false;
          symbol.interface = it->second;
        }
        moved[id] = Push(m, std::move(symbol));
        if (index_.symbols_[moved[id]].kind == SymbolKind::kLink) {
          const IndexedSymbol& link = index_.symbols_[moved[id]];
          links_.emplace(link.declaration.path + '\n' + link.name, moved[id]);
        }
      }
    }
    // Earlier symbols of re-checked models, for the occurrences in other files that name them
    // (an import, say): when the model declares the same kinds and names in the same order (it
    // was resolved again, not edited), the one at the same place; otherwise the one of the same
    // kind and name, if any. Interfaces and methods of an edited diagram are named only by
    // files that use it, and so were re-checked.
    for (std::size_t m = 0; m < models.size(); ++m) {
      if (!rechecked[models[m].file_index]) continue;
      const std::vector<std::size_t>& before = earlier.owned_[m];
      const std::vector<std::size_t>& now = owned_[m];
      const bool same = before.size() == now.size() &&
                        std::equal(before.begin(), before.end(), now.begin(), [&](std::size_t a, std::size_t b) {
                          return earlier.symbols_[a].kind == index_.symbols_[b].kind &&
                                 earlier.symbols_[a].name == index_.symbols_[b].name;
                        });
      for (std::size_t k = 0; k < before.size(); ++k) {
        const IndexedSymbol& was = earlier.symbols_[before[k]];
        if (same) {
          moved[before[k]] = now[k];
        } else if (was.kind == SymbolKind::kModel) {
          moved[before[k]] = model_symbol_[m];
        } else if (was.kind != SymbolKind::kInterface && was.kind != SymbolKind::kMethod) {
          if (const std::optional<std::size_t> found = Find(was.kind, &models[m], was.name)) moved[before[k]] = *found;
        }
      }
    }
    // Occurrences and quantities of the files not re-checked, pointing at the symbols here.
    std::vector<bool> rechecked_id(run_.models.sources.size(), false);
    for (std::size_t i = 0; i < run_.models.files.size(); ++i) {
      if (rechecked[i] && run_.models.files[i].id != kNoFile) rechecked_id[run_.models.files[i].id] = true;
    }
    const auto taken_over = [&](FileId file) { return file < rechecked_id.size() && !rechecked_id[file]; };
    for (const auto& [file, occurrences] : earlier.occurrences_) {
      if (!taken_over(file)) continue;
      std::vector<Occurrence>& here = index_.occurrences_[file];
      here.reserve(occurrences.size());
      for (const Occurrence& occurrence : occurrences) {
        if (moved[occurrence.symbol] == kNone) continue;
        here.push_back(Occurrence{occurrence.span, moved[occurrence.symbol], occurrence.is_declaration});
      }
    }
    for (const auto& [file, quantities] : earlier.quantities_) {
      if (taken_over(file)) index_.quantities_.emplace(file, quantities);
    }
    index_.external_ = earlier.external_;
    for (std::size_t i = 0; i < run_.models.files.size(); ++i) {
      if (rechecked[i]) IndexFile(i);
    }
    SortOccurrences([&](FileId file) { return !taken_over(file); });
    Finish();
    return true;
  }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  void FindWorkcell() {
    if (index_.workcell_path_.empty()) return;
    if (const LoadedFile* file = snapshot_.FileAt(index_.workcell_path_)) {
      const auto i = static_cast<std::size_t>(file - run_.models.files.data());
      const ModelSymbol* model = run_.symbols->ModelOfFile(i);
      if (model != nullptr && model->kind == ast::ModelKind::kWorkcell) index_.workcell_ = model;
    }
  }

  void IndexFile(std::size_t i) {
    const LoadedFile& file = run_.models.files[i];
    for (const ast::Import& import : file.ast->imports) IndexImport(import);
    if (const ModelSymbol* model = run_.symbols->ModelOfFile(i)) Uses(*model);
  }

  void SortOccurrences(const std::function<bool(FileId)>& which) {
    for (auto& [file, occurrences] : index_.occurrences_) {
      if (!which(file)) continue;
      std::stable_sort(occurrences.begin(), occurrences.end(),
                       [](const Occurrence& a, const Occurrence& b) { return a.span.begin < b.span.begin; });
    }
  }

  void Finish() { index_.owned_ = std::move(owned_); }

  std::size_t ModelIndex(const ModelSymbol* model) const {
    return static_cast<std::size_t>(model - run_.symbols->models().data());
  }

  // Path keys are made once per file: SourceOverlays::Key normalises the path each time.
  Place PlaceOf(Span span) {
    auto it = paths_.find(span.file);
    if (it == paths_.end()) it = paths_.emplace(span.file, snapshot_.PathOf(span.file)).first;
    return Place{it->second, span.file, span.begin, span.end};
  }

  // Appends a symbol owned by model `m` (the one declaring it; a URDF link: the workcell that
  // named it first); returns its id.
  std::size_t Push(std::size_t m, IndexedSymbol symbol) {
    const std::size_t id = index_.symbols_.size();
    index_.interface_decl_.push_back(symbol.interface != nullptr ? symbol.interface->decl : nullptr);
    index_.symbols_.push_back(std::move(symbol));
    owned_[m].push_back(id);
    const IndexedSymbol& added = index_.symbols_[id];
    switch (added.kind) {
      case SymbolKind::kModel: model_symbol_[m] = id; break;
      case SymbolKind::kInterface: by_decl_.emplace(index_.interface_decl_[id], id); break;
      case SymbolKind::kMethod: by_decl_.emplace(added.method, id); break;
      case SymbolKind::kLink: break;  // found by links_, not by Find
      default: lookup_.erase(m);  // the model's table is made again on its next Find
    }
    return id;
  }

  // Declares a symbol of `owner` and the occurrence of its declaration; returns its id. A name
  // the model declares twice (an error the check reports) is the first one's.
  std::size_t Add(const ModelSymbol& owner, IndexedSymbol symbol, Span declaration) {
    if (symbol.kind != SymbolKind::kModel && symbol.kind != SymbolKind::kInterface && symbol.kind != SymbolKind::kMethod) {
      const auto [it, inserted] = declared_.try_emplace({symbol.kind, symbol.name}, index_.symbols_.size());
      if (!inserted) return it->second;
    }
    if (declaration.valid()) symbol.declaration = PlaceOf(declaration);
    const std::size_t id = Push(ModelIndex(&owner), std::move(symbol));
    if (declaration.valid()) Use(id, declaration, true);
    return id;
  }

  // The symbol of `kind` and `name` that `owner` declares (the first, when it declares two);
  // a model's own symbol with `name` empty. Tables sorted by kind and name, made per model on
  // first use: an update looks up only the models the re-checked files name.
  std::optional<std::size_t> Find(SymbolKind kind, const ModelSymbol* owner, std::string_view name) {
    if (owner == nullptr) return std::nullopt;
    const std::size_t m = ModelIndex(owner);
    if (m >= owned_.size()) return std::nullopt;
    if (kind == SymbolKind::kModel) {
      return model_symbol_[m] == kNone ? std::nullopt : std::optional<std::size_t>(model_symbol_[m]);
    }
    auto table = lookup_.find(m);
    if (table == lookup_.end()) {
      std::vector<std::size_t> ids = owned_[m];
      std::stable_sort(ids.begin(), ids.end(), [&](std::size_t a, std::size_t b) {
        const IndexedSymbol& x = index_.symbols_[a];
        const IndexedSymbol& y = index_.symbols_[b];
        return std::tie(x.kind, x.name) < std::tie(y.kind, y.name);
      });
      table = lookup_.emplace(m, std::move(ids)).first;
    }
    const std::vector<std::size_t>& ids = table->second;
    const auto it = std::lower_bound(ids.begin(), ids.end(), std::pair{kind, name}, [&](std::size_t id, const auto& key) {
      const IndexedSymbol& x = index_.symbols_[id];
      return x.kind != key.first ? x.kind < key.first : std::string_view(x.name) < key.second;
    });
    if (it == ids.end() || index_.symbols_[*it].kind != kind || index_.symbols_[*it].name != name) return std::nullopt;
    return *it;
  }

  // Interfaces and methods by their declarations.
  std::optional<std::size_t> FindDeclared(const void* decl) const {
    const auto it = by_decl_.find(decl);
    return it == by_decl_.end() ? std::nullopt : std::optional<std::size_t>(it->second);
  }

  void Use(std::size_t symbol, Span span, bool declaration = false) {
    if (!span.valid()) return;
    index_.occurrences_[span.file].push_back(Occurrence{span, symbol, declaration});
  }
  void UseIf(std::optional<std::size_t> symbol, Span span) {
    if (symbol) Use(*symbol, span);
  }

  void Declare(const ModelSymbol& model) {
    declared_.clear();
    const ast::ModelFile& file = *model.file;
    if (const ast::Identifier* name = file.model_name()) {
      IndexedSymbol symbol;
      symbol.kind = SymbolKind::kModel;
      symbol.name = model.name;
      symbol.model = &model;
      Add(model, symbol, name->span);
    }
    const auto declare_params = [&](const ast::ParameterBlock& block) {
      for (const ast::ParameterDecl& parameter : block.parameters) {
        IndexedSymbol symbol;
        symbol.kind = SymbolKind::kParameter;
        symbol.name = parameter.name.name;
        symbol.model = &model;
        symbol.parameter = &parameter;
        Add(model, symbol, parameter.name.span);
      }
    };
    const auto declare_outcome = [&](const ast::Identifier& name, const ast::ExitRule* exit) {
      IndexedSymbol symbol;
      symbol.kind = SymbolKind::kOutcome;
      symbol.name = name.name;
      symbol.model = &model;
      symbol.exit = exit;
      // Several exit rules may lead to one outcome: each names it, the first declares it.
      if (const auto known = declared_.find({SymbolKind::kOutcome, name.name}); known != declared_.end()) {
        Use(known->second, name.span);
      } else {
        Add(model, symbol, name.span);
      }
    };
    if (const auto* diagram = std::get_if<ast::ClassDiagram>(&file.model)) {
      (void)diagram;
      for (const InterfaceSymbol* interface : run_.symbols->InterfacesOf(model)) {
        IndexedSymbol symbol;
        symbol.kind = SymbolKind::kInterface;
        symbol.name = interface->decl->name.name;
        symbol.model = &model;
        symbol.interface = interface;
        Add(model, symbol, interface->decl->name.span);
        for (const ast::Method& method : interface->decl->methods) {
          IndexedSymbol m;
          m.kind = SymbolKind::kMethod;
          m.name = method.name.name;
          m.model = &model;
          m.interface = interface;
          m.method = &method;
          Add(model, m, method.name.span);
        }
      }
    } else if (const auto* action = std::get_if<ast::Action>(&file.model)) {
      declare_params(action->parameters);
      for (const ast::ExitRule& exit : action->exits) declare_outcome(exit.outcome, &exit);
    } else if (const auto* net = std::get_if<ast::Net>(&file.model)) {
      declare_params(net->parameters);
      for (const ast::Identifier& outcome : net->outcomes) declare_outcome(outcome, nullptr);
      for (const ast::NetNode& node : net->nodes) {
        IndexedSymbol symbol;
        symbol.kind = SymbolKind::kNode;
        symbol.name = node.name.name;
        symbol.model = &model;
        symbol.node = &node;
        Add(model, symbol, node.name.span);
      }
    } else if (const auto* cell = std::get_if<ast::Workcell>(&file.model)) {
      for (const ast::WorkcellItem& item : cell->items) {
        const ast::Identifier* name = nullptr;
        SymbolKind kind = SymbolKind::kWorkcellItem;
        if (const auto* pose = std::get_if<ast::PoseItem>(&item.item)) {
          name = &pose->name;
          kind = SymbolKind::kPose;
        } else if (const auto* robot = std::get_if<ast::RobotItem>(&item.item)) {
          name = &robot->name;
        } else if (const auto* tool = std::get_if<ast::ToolItem>(&item.item)) {
          name = &tool->name;
        } else if (const auto* shape = std::get_if<ast::ShapeItem>(&item.item)) {
          name = &shape->name;
        }
        if (name == nullptr) continue;
        IndexedSymbol symbol;
        symbol.kind = kind;
        symbol.name = name->name;
        symbol.model = &model;
        symbol.item = &item;
        Add(model, symbol, name->span);
      }
    }
  }

  void IndexImport(const ast::Import& import) {
    if (import.wildcard || import.name.parts.empty()) return;
    const std::string name = import.name.ToString();
    const Span last = import.name.parts.back().span;
    if (const ModelSymbol* model = run_.symbols->FindModel(name)) {
      UseIf(Find(SymbolKind::kModel, model, ""), last);
    } else if (const InterfaceSymbol* interface = run_.symbols->FindInterface(name)) {
      UseIf(FindDeclared(interface->decl), last);
    }
  }

  // An interface named by a type or `extends`, looked up from the file's scope.
  void IndexInterfaceName(FileScope& scope, const ast::QualifiedName& name) {
    if (name.parts.empty()) return;
    if (name.parts.size() == 1 && IsBuiltinTypeName(name.parts[0].name)) return;
    if (const InterfaceSymbol* interface = scope.FindInterface(name)) {
      UseIf(FindDeclared(interface->decl), name.parts.back().span);
    }
  }

  struct Env {
    const ModelSymbol* model = nullptr;  // whose parameters plain names refer to
    const std::map<const ast::MemberExpr*, const ast::Method*>* calls = nullptr;
  };

  void Walk(const ast::Expr* expr, const Env& env) {
    if (expr == nullptr) return;
    std::visit(
        [&](const auto& node) {
          using T = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<T, ast::QuantityLiteral>) {
            if (expr->span.valid()) index_.quantities_[expr->span.file].push_back(expr);
          } else if constexpr (std::is_same_v<T, ast::PoseRef>) {
            if (index_.workcell_ != nullptr) {
              UseIf(Find(SymbolKind::kPose, index_.workcell_, node.name.name), node.name.span);
            }
          } else if constexpr (std::is_same_v<T, ast::NameRef>) {
            if (env.model != nullptr) UseIf(Find(SymbolKind::kParameter, env.model, node.name.name), node.name.span);
          } else if constexpr (std::is_same_v<T, ast::MemberExpr>) {
            Walk(node.base.get(), env);
            if (node.is_call && env.calls != nullptr) {
              if (const auto it = env.calls->find(&node); it != env.calls->end()) {
                UseIf(FindDeclared(it->second), node.member.span);
              }
            }
            for (const ast::ExprPtr& argument : node.arguments) Walk(argument.get(), env);
          } else if constexpr (std::is_same_v<T, ast::UnaryExpr>) {
            Walk(node.operand.get(), env);
          } else if constexpr (std::is_same_v<T, ast::BinaryExpr>) {
            Walk(node.lhs.get(), env);
            Walk(node.rhs.get(), env);
          }
        },
        expr->node);
  }

  void WalkVec(const ast::Vec3& v, const Env& env) {
    Walk(v.x.get(), env);
    Walk(v.y.get(), env);
    Walk(v.z.get(), env);
  }
  void WalkVec(const std::optional<ast::Vec3>& v, const Env& env) {
    if (v) WalkVec(*v, env);
  }

  void IndexParams(const ModelSymbol& model, const ast::ParameterBlock& block, const Env& env) {
    const ModelInfo& info = run_.program->info(&model);
    for (const ast::ParameterDecl& parameter : block.parameters) {
      const ParamInfo* param = info.FindParam(parameter.name.name);
      if (param != nullptr && param->decl == &parameter && param->type.kind == Type::Kind::kInterface &&
          param->type.interface != nullptr && !parameter.type.name.parts.empty()) {
        UseIf(FindDeclared(param->type.interface->decl), parameter.type.name.parts.back().span);
      }
      Walk(parameter.default_value.get(), env);
    }
  }

  void Uses(const ModelSymbol& model) {
    const ast::ModelFile& file = *model.file;
    DiagnosticSink sink;  // what the check reported already
    FileScope scope(*run_.symbols, file, &model, sink);
    if (const auto* diagram = std::get_if<ast::ClassDiagram>(&file.model)) {
      for (const ast::Interface& interface : diagram->interfaces) {
        for (const ast::QualifiedName& base : interface.extends) IndexInterfaceName(scope, base);
        for (const ast::Method& method : interface.methods) {
          if (method.return_type.primitive == ast::PrimitiveType::kNone) {
            IndexInterfaceName(scope, method.return_type.name);
          }
          for (const ast::MethodParam& param : method.params) {
            if (param.type.primitive == ast::PrimitiveType::kNone) IndexInterfaceName(scope, param.type.name);
          }
        }
      }
    } else if (const auto* action = std::get_if<ast::Action>(&file.model)) {
      const ModelInfo& info = run_.program->info(&model);
      std::map<const ast::MemberExpr*, const ast::Method*> calls;
      for (const auto* sites : {&info.execution_calls, &info.rule_calls}) {
        for (const CallSite& site : *sites) {
          if (site.call != nullptr && site.method != nullptr) calls[site.call] = site.method;
        }
      }
      const Env env{&model, &calls};
      IndexParams(model, action->parameters, env);
      for (const ast::Statement& statement : action->execution) Walk(statement.expr.get(), env);
      for (const ast::EntryRule& entry : action->entries) Walk(entry.condition.get(), env);
      for (const ast::ExitRule& exit : action->exits) Walk(exit.condition.get(), env);
      Walk(action->duration.get(), env);
    } else if (const auto* net = std::get_if<ast::Net>(&file.model)) {
      const ModelInfo& info = run_.program->info(&model);
      const Env env{&model, nullptr};
      IndexParams(model, net->parameters, env);
      std::map<std::string, const ModelSymbol*> node_models;
      for (std::size_t i = 0; i < net->nodes.size(); ++i) {
        const ast::NetNode& node = net->nodes[i];
        const ModelSymbol* node_model = i < info.node_models.size() ? info.node_models[i] : nullptr;
        node_models.try_emplace(node.name.name, node_model);
        if (node_model != nullptr && !node.model.parts.empty()) {
          UseIf(Find(SymbolKind::kModel, node_model, ""), node.model.parts.back().span);
        }
      }
      const auto model_of = [&](const std::string& node) -> const ModelSymbol* {
        const auto it = node_models.find(node);
        return it == node_models.end() ? nullptr : it->second;
      };
      for (const ast::Transition& transition : net->transitions) {
        for (const ast::TransitionSource& source : transition.sources) {
          UseIf(Find(SymbolKind::kNode, &model, source.node.name), source.node.span);
          if (source.outcome) {
            if (const ModelSymbol* node_model = model_of(source.node.name)) {
              UseIf(Find(SymbolKind::kOutcome, node_model, source.outcome->name), source.outcome->span);
            }
          }
        }
        const ModelSymbol* target_model = nullptr;
        if (const std::optional<std::size_t> node = Find(SymbolKind::kNode, &model, transition.target.name)) {
          Use(*node, transition.target.span);
          target_model = model_of(transition.target.name);
        } else {
          UseIf(Find(SymbolKind::kOutcome, &model, transition.target.name), transition.target.span);
        }
        for (const ast::Assignment& assignment : transition.assignments) {
          if (target_model != nullptr) {
            UseIf(Find(SymbolKind::kParameter, target_model, assignment.parameter.name),
                  assignment.parameter.span);
          }
          Walk(assignment.value.get(), env);
        }
      }
    } else if (const auto* cell = std::get_if<ast::Workcell>(&file.model)) {
      IndexWorkcell(model, *cell, scope);
    }
  }

  // The links a URDF declares: name → the span of the name inside `<link name="…">`.
  using Links = std::map<std::string, std::pair<std::uint32_t, std::uint32_t>>;

  const std::string* ReadExternal(const std::string& path) {
    if (const auto it = index_.external_.find(path); it != index_.external_.end()) return &it->second;
    if (const std::string* overlay = snapshot_.overlays.Find(path)) {
      return &index_.external_.emplace(path, *overlay).first->second;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return nullptr;
    std::ostringstream text;
    text << in.rdbuf();
    return &index_.external_.emplace(path, text.str()).first->second;
  }

  static Links LinksOf(const std::string& text) {
    Links links;
    std::size_t at = 0;
    while ((at = text.find("<link", at)) != std::string::npos) {
      at += 5;
      if (at < text.size() && text[at] != ' ' && text[at] != '\t' && text[at] != '\n' && text[at] != '\r') {
        continue;  // `<linkage`
      }
      const std::size_t close = text.find('>', at);
      if (close == std::string::npos) break;
      for (std::size_t k = at; k + 6 <= close; ++k) {
        if (text.compare(k, 5, "name=") != 0 || (text[k - 1] != ' ' && text[k - 1] != '\t' &&
                                                  text[k - 1] != '\n' && text[k - 1] != '\r')) {
          continue;
        }
        const char quote = text[k + 5];
        if (quote != '"' && quote != '\'') break;
        const std::size_t begin = k + 6;
        const std::size_t end = text.find(quote, begin);
        if (end == std::string::npos || end > close) break;
        links.try_emplace(text.substr(begin, end - begin),
                          std::pair{static_cast<std::uint32_t>(begin), static_cast<std::uint32_t>(end)});
        break;
      }
      at = close;
    }
    return links;
  }

  void IndexWorkcell(const ModelSymbol& model, const ast::Workcell& cell, FileScope& scope) {
    const Env env{nullptr, nullptr};
    const fs::path folder = fs::path(snapshot_.PathOf(model.file->file)).parent_path();
    // The URDFs of the robots and tools, in item order.
    std::vector<std::pair<std::string, Links>> urdfs;
    std::map<const ast::WorkcellItem*, std::size_t> urdf_of_item;
    for (const ast::WorkcellItem& item : cell.items) {
      const ast::StringLiteral* urdf = nullptr;
      if (const auto* robot = std::get_if<ast::RobotItem>(&item.item)) urdf = &robot->urdf;
      if (const auto* tool = std::get_if<ast::ToolItem>(&item.item)) urdf = &tool->urdf;
      if (urdf == nullptr || urdf->value.empty()) continue;
      const fs::path relative(urdf->value);
      const std::string path = SourceOverlays::Key((relative.is_absolute() ? relative : folder / relative).string());
      const std::string* text = ReadExternal(path);
      if (text == nullptr) continue;
      urdf_of_item[&item] = urdfs.size();
      urdfs.emplace_back(path, LinksOf(*text));
    }
    const auto link = [&](const ast::Identifier& name, bool is_string, const ast::WorkcellItem* own) {
      Span span = name.span;
      if (is_string && span.end >= span.begin + 2) {
        ++span.begin;
        --span.end;
      }
      std::vector<std::size_t> order;
      if (const auto it = urdf_of_item.find(own); own != nullptr && it != urdf_of_item.end()) order.push_back(it->second);
      for (std::size_t i = 0; i < urdfs.size(); ++i) order.push_back(i);
      for (std::size_t i : order) {
        const auto found = urdfs[i].second.find(name.name);
        if (found == urdfs[i].second.end()) continue;
        // One symbol per link of a URDF, whichever workcells name it.
        auto [known, fresh] = links_.try_emplace(urdfs[i].first + '\n' + name.name, 0);
        if (fresh) {
          IndexedSymbol symbol;
          symbol.kind = SymbolKind::kLink;
          symbol.name = name.name;
          symbol.model = &model;
          symbol.declaration = Place{urdfs[i].first, kNoFile, found->second.first, found->second.second};
          known->second = Push(ModelIndex(&model), std::move(symbol));
        }
        Use(known->second, span);
        return;
      }
    };
    const auto item_named = [&](const ast::Identifier& name) {
      UseIf(Find(SymbolKind::kWorkcellItem, &model, name.name), name.span);
    };
    for (const ast::WorkcellItem& item : cell.items) {
      std::visit(
          [&](const auto& node) {
            using T = std::decay_t<decltype(node)>;
            if constexpr (std::is_same_v<T, ast::RobotItem>) {
              if (node.tip) link(node.tip->name, node.tip->is_string, &item);
              WalkVec(node.base, env);
              WalkVec(node.rpy, env);
            } else if constexpr (std::is_same_v<T, ast::ToolItem>) {
              link(node.mount, node.mount_is_string, nullptr);
              WalkVec(node.mount_at, env);
              WalkVec(node.mount_rpy, env);
              WalkVec(node.tcp, env);
              WalkVec(node.rpy, env);
              for (const ast::ExprPtr& value : node.open) Walk(value.get(), env);
            } else if constexpr (std::is_same_v<T, ast::ShapeItem>) {
              WalkVec(node.size, env);
              Walk(node.radius.get(), env);
              Walk(node.length.get(), env);
              Walk(node.scale.get(), env);
              WalkVec(node.place.at, env);
              WalkVec(node.place.rpy, env);
            } else if constexpr (std::is_same_v<T, ast::ContactItem>) {
              item_named(node.first);
              item_named(node.second);
            } else if constexpr (std::is_same_v<T, ast::AllowItem>) {
              link(node.first.name, node.first.is_string, nullptr);
              link(node.second.name, node.second.is_string, nullptr);
            } else if constexpr (std::is_same_v<T, ast::PoseItem>) {
              for (const ast::ExprPtr& value : node.joints) Walk(value.get(), env);
              WalkVec(node.at, env);
              WalkVec(node.rpy, env);
              for (const ast::ExprPtr& value : node.near) Walk(value.get(), env);
            } else if constexpr (std::is_same_v<T, ast::BindItem>) {
              IndexInterfaceName(scope, node.interface_name);
              item_named(node.device);
            }
          },
          item.item);
    }
  }

  SymbolIndex& index_;
  const Snapshot& snapshot_;
  const CheckRun& run_;
  std::vector<std::vector<std::size_t>> owned_;  // by model index: the ids of its symbols
  std::vector<std::size_t> model_symbol_;         // by model index: its own symbol, or kNone
  std::unordered_map<std::size_t, std::vector<std::size_t>> lookup_;  // by model: owned_, sorted
  std::unordered_map<const void*, std::size_t> by_decl_;  // interfaces and methods
  std::map<std::string, std::size_t> links_;              // "URDF path\nlink" → id
  std::map<std::pair<SymbolKind, std::string>, std::size_t> declared_;  // by the model declared
  std::unordered_map<FileId, std::string> paths_;
};

SymbolIndex::SymbolIndex(const Snapshot& snapshot, std::string workcell, const SymbolIndex* earlier)
    : workcell_path_(std::move(workcell)) {
  if (snapshot.run == nullptr || snapshot.run->symbols == nullptr || snapshot.run->program == nullptr) return;
  run_id_ = snapshot.run->id;
  if (earlier != nullptr && earlier->workcell_path_ == workcell_path_) {
    if (const std::optional<std::vector<bool>> rechecked = snapshot.run->RecheckedSince(earlier->run_id_)) {
      SymbolIndex updated(workcell_path_);
      if (IndexBuilder(updated, snapshot).Update(*earlier, *rechecked)) {
        updated.run_id_ = run_id_;
        updated.updated_ = true;
        *this = std::move(updated);
        return;
      }
    }
  }
  IndexBuilder(*this, snapshot).Build();
}

std::shared_ptr<const SymbolIndex> SymbolIndex::Of(const Snapshot& snapshot, const std::string& workcell) {
  std::lock_guard<std::mutex> lock(snapshot.derived.mutex);
  if (snapshot.derived.index == nullptr || snapshot.derived.index->workcell_path_ != workcell) {
    Snapshot::Derived::Lineage& lineage = *snapshot.derived.lineage;
    std::shared_ptr<const SymbolIndex> earlier;
    {
      std::lock_guard<std::mutex> newest(lineage.mutex);
      earlier = lineage.newest;
    }
    snapshot.derived.index = std::make_shared<const SymbolIndex>(snapshot, workcell, earlier.get());
    earlier = nullptr;
    std::lock_guard<std::mutex> newest(lineage.mutex);
    // Run ids grow: the index of the newer run is the better start for the next update.
    if (lineage.newest == nullptr || lineage.newest->run_id_ < snapshot.derived.index->run_id_) {
      lineage.newest = snapshot.derived.index;
    }
  }
  return snapshot.derived.index;
}

const Occurrence* SymbolIndex::At(FileId file, std::uint32_t offset) const {
  const auto it = occurrences_.find(file);
  if (it == occurrences_.end()) return nullptr;
  const Occurrence* touching = nullptr;
  for (const Occurrence& occurrence : it->second) {
    if (occurrence.span.begin > offset) break;
    if (offset < occurrence.span.end) return &occurrence;
    if (offset == occurrence.span.end) touching = &occurrence;  // the cursor just after a name
  }
  return touching;
}

std::vector<const Occurrence*> SymbolIndex::OccurrencesOf(std::size_t symbol) const {
  std::vector<const Occurrence*> out;
  for (const auto& [file, occurrences] : occurrences_) {
    for (const Occurrence& occurrence : occurrences) {
      if (occurrence.symbol == symbol) out.push_back(&occurrence);
    }
  }
  return out;
}

const ast::Expr* SymbolIndex::QuantityAt(FileId file, std::uint32_t offset) const {
  const auto it = quantities_.find(file);
  if (it == quantities_.end()) return nullptr;
  for (const ast::Expr* expr : it->second) {
    if (expr->span.begin <= offset && offset <= expr->span.end) return expr;
  }
  return nullptr;
}

const std::string* SymbolIndex::ExternalText(const std::string& path) const {
  const auto it = external_.find(path);
  return it == external_.end() ? nullptr : &it->second;
}

Json SymbolIndex::RangeOf(const Snapshot& snapshot, const Place& place, PositionEncoding encoding) const {
  if (place.file != kNoFile) return snapshot.Lines(place.file).Range(place.begin, place.end, encoding);
  const std::string* text = ExternalText(place.path);
  if (text == nullptr) return nullptr;
  return LineIndex(*text).Range(place.begin, place.end, encoding);
}

Json SymbolIndex::LocationOf(const Snapshot& snapshot, const Place& place, PositionEncoding encoding) const {
  if (place.path.empty()) return nullptr;
  return {{"uri", UriFromPath(place.path)}, {"range", RangeOf(snapshot, place, encoding)}};
}

}  // namespace lr::lsp
