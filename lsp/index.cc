#include "lsp/index.h"

#include <unordered_map>

#include <algorithm>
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
    if (!index_.workcell_path_.empty()) {
      if (const LoadedFile* file = snapshot_.FileAt(index_.workcell_path_)) {
        const auto i = static_cast<std::size_t>(file - run_.models.files.data());
        const ModelSymbol* model = run_.symbols->ModelOfFile(i);
        if (model != nullptr && model->kind == ast::ModelKind::kWorkcell) index_.workcell_ = model;
      }
    }
    for (const ModelSymbol& model : run_.symbols->models()) Declare(model);
    for (std::size_t i = 0; i < run_.models.files.size(); ++i) {
      const LoadedFile& file = run_.models.files[i];
      for (const ast::Import& import : file.ast->imports) IndexImport(import);
      if (const ModelSymbol* model = run_.symbols->ModelOfFile(i)) Uses(*model);
    }
    for (auto& [file, occurrences] : index_.occurrences_) {
      std::stable_sort(occurrences.begin(), occurrences.end(),
                       [](const Occurrence& a, const Occurrence& b) { return a.span.begin < b.span.begin; });
    }
  }

 private:
  // The key owns its name: some names are made while indexing (a workcell's link names).
  using Key = std::tuple<SymbolKind, const void*, std::string>;
  struct KeyHash {
    std::size_t operator()(const Key& key) const {
      const std::size_t a = std::hash<int>()(static_cast<int>(std::get<0>(key)));
      const std::size_t b = std::hash<const void*>()(std::get<1>(key));
      const std::size_t c = std::hash<std::string>()(std::get<2>(key));
      return (a * 31 + b) * 1'000'003 ^ c;
    }
  };

  // Path keys are made once per file: SourceOverlays::Key normalises the path each time.
  Place PlaceOf(Span span) {
    auto it = paths_.find(span.file);
    if (it == paths_.end()) it = paths_.emplace(span.file, snapshot_.PathOf(span.file)).first;
    return Place{it->second, span.file, span.begin, span.end};
  }

  // Declares a symbol once (the first declaration wins); returns its index.
  std::size_t Add(const Key& key, IndexedSymbol symbol, Span declaration) {
    const auto [it, inserted] = keys_.try_emplace(key, index_.symbols_.size());
    if (!inserted) return it->second;
    if (declaration.valid()) symbol.declaration = PlaceOf(declaration);
    index_.symbols_.push_back(std::move(symbol));
    if (declaration.valid()) Use(it->second, declaration, true);
    return it->second;
  }

  const std::size_t* Find(SymbolKind kind, const void* owner, std::string_view name) const {
    const auto it = keys_.find(Key{kind, owner, std::string(name)});
    return it == keys_.end() ? nullptr : &it->second;
  }

  void Use(std::size_t symbol, Span span, bool declaration = false) {
    if (!span.valid()) return;
    index_.occurrences_[span.file].push_back(Occurrence{span, symbol, declaration});
  }
  void UseIf(const std::size_t* symbol, Span span) {
    if (symbol != nullptr) Use(*symbol, span);
  }

  void Declare(const ModelSymbol& model) {
    const ast::ModelFile& file = *model.file;
    if (const ast::Identifier* name = file.model_name()) {
      IndexedSymbol symbol;
      symbol.kind = SymbolKind::kModel;
      symbol.name = model.name;
      symbol.model = &model;
      Add(Key{SymbolKind::kModel, &model, ""}, symbol, name->span);
    }
    const auto declare_params = [&](const ast::ParameterBlock& block) {
      for (const ast::ParameterDecl& parameter : block.parameters) {
        IndexedSymbol symbol;
        symbol.kind = SymbolKind::kParameter;
        symbol.name = parameter.name.name;
        symbol.model = &model;
        symbol.parameter = &parameter;
        Add(Key{SymbolKind::kParameter, &model, parameter.name.name}, symbol, parameter.name.span);
      }
    };
    const auto declare_outcome = [&](const ast::Identifier& name, const ast::ExitRule* exit) {
      IndexedSymbol symbol;
      symbol.kind = SymbolKind::kOutcome;
      symbol.name = name.name;
      symbol.model = &model;
      symbol.exit = exit;
      const std::size_t* known = Find(SymbolKind::kOutcome, &model, name.name);
      // Several exit rules may lead to one outcome: each names it, the first declares it.
      if (known != nullptr) {
        Use(*known, name.span);
      } else {
        Add(Key{SymbolKind::kOutcome, &model, name.name}, symbol, name.span);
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
        Add(Key{SymbolKind::kInterface, interface, ""}, symbol, interface->decl->name.span);
        for (const ast::Method& method : interface->decl->methods) {
          IndexedSymbol m;
          m.kind = SymbolKind::kMethod;
          m.name = method.name.name;
          m.model = &model;
          m.interface = interface;
          m.method = &method;
          Add(Key{SymbolKind::kMethod, &method, ""}, m, method.name.span);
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
        Add(Key{SymbolKind::kNode, &model, node.name.name}, symbol, node.name.span);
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
        Add(Key{kind, &model, name->name}, symbol, name->span);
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
      UseIf(Find(SymbolKind::kInterface, interface, ""), last);
    }
  }

  // An interface named by a type or `extends`, looked up from the file's scope.
  void IndexInterfaceName(FileScope& scope, const ast::QualifiedName& name) {
    if (name.parts.empty()) return;
    if (name.parts.size() == 1 && IsBuiltinTypeName(name.parts[0].name)) return;
    if (const InterfaceSymbol* interface = scope.FindInterface(name)) {
      UseIf(Find(SymbolKind::kInterface, interface, ""), name.parts.back().span);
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
                UseIf(Find(SymbolKind::kMethod, it->second, ""), node.member.span);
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
        UseIf(Find(SymbolKind::kInterface, param->type.interface, ""), parameter.type.name.parts.back().span);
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
        if (const std::size_t* node = Find(SymbolKind::kNode, &model, transition.target.name)) {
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
        const Key key{SymbolKind::kLink, nullptr, urdfs[i].first + '\n' + name.name};
        IndexedSymbol symbol;
        symbol.kind = SymbolKind::kLink;
        symbol.name = name.name;
        symbol.model = &model;
        symbol.declaration = Place{urdfs[i].first, kNoFile, found->second.first, found->second.second};
        Use(Add(key, symbol, Span{}), span);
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
  std::unordered_map<Key, std::size_t, KeyHash> keys_;
  std::unordered_map<FileId, std::string> paths_;
};

SymbolIndex::SymbolIndex(const Snapshot& snapshot, std::string workcell) : workcell_path_(std::move(workcell)) {
  if (snapshot.run == nullptr || snapshot.run->symbols == nullptr || snapshot.run->program == nullptr) return;
  IndexBuilder(*this, snapshot).Build();
}

std::shared_ptr<const SymbolIndex> SymbolIndex::Of(const Snapshot& snapshot, const std::string& workcell) {
  std::lock_guard<std::mutex> lock(snapshot.derived.mutex);
  if (snapshot.derived.index == nullptr || snapshot.derived.index->workcell_path_ != workcell) {
    snapshot.derived.index = std::make_shared<const SymbolIndex>(snapshot, workcell);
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
