// Go to definition, find references, rename and hover, answered from the symbol index of the
// latest snapshot (lsp/index.h).
//
// Renaming a model renames its file too (a model's name is its file's name, LR005): the edit is
// a WorkspaceEdit with `documentChanges`, the text edits first and then a `RenameFile`
// operation. The server does not look at the client's `workspace.workspaceEdit` capabilities
// and assumes `resourceOperations` holds "rename" (VS Code, Neovim and Emacs' lsp-mode do).
#include <cstdio>
#include <filesystem>
#include <set>

#include "analysis/program.h"
#include "analysis/types.h"
#include "lsp/features.h"
#include "lsp/index.h"
#include "lsp/pose_verdict.h"

namespace lr::lsp {
namespace {
namespace fs = std::filesystem;

// What the cursor of a request is on.
struct Cursor {
  std::shared_ptr<const SymbolIndex> index;
  const LoadedFile* file = nullptr;
  std::uint32_t offset = 0;
  const Occurrence* occurrence = nullptr;
  const IndexedSymbol* symbol = nullptr;
};

// The cursor of params.textDocument/position; no index when the snapshot did not check the
// document's current text (its spans are not the document's).
Cursor CursorOf(const RequestContext& context, const Json& params, bool require_current) {
  Cursor cursor;
  const std::string path = context.PathOf(params.value("textDocument", Json::object()));
  if (context.snapshot == nullptr || context.snapshot->run == nullptr) {
    if (require_current) throw RequestError(error_code::kContentModified, "the workspace is being checked");
    return cursor;
  }
  if (!context.SnapshotIsCurrent(path)) {
    if (require_current) {
      throw RequestError(error_code::kContentModified, "the document changed since its last check");
    }
    return cursor;
  }
  cursor.file = context.snapshot->FileAt(path);
  if (cursor.file == nullptr) return cursor;
  cursor.index = SymbolIndex::Of(*context.snapshot, context.workspace.workcell());
  cursor.offset = context.OffsetOf(params);
  cursor.occurrence = cursor.index->At(cursor.file->id, cursor.offset);
  if (cursor.occurrence != nullptr) cursor.symbol = &cursor.index->symbols()[cursor.occurrence->symbol];
  return cursor;
}

Json Definition(RequestContext& context, const Json& params) {
  const Cursor cursor = CursorOf(context, params, false);
  if (cursor.symbol == nullptr) return nullptr;
  return cursor.index->LocationOf(*context.snapshot, cursor.symbol->declaration, context.encoding);
}

Json References(RequestContext& context, const Json& params) {
  const Cursor cursor = CursorOf(context, params, false);
  Json locations = Json::array();
  if (cursor.symbol == nullptr) return locations;
  bool include_declaration = false;
  if (const auto it = params.find("context"); it != params.end() && it->is_object()) {
    const Json& flag = it->value("includeDeclaration", Json(false));
    include_declaration = flag.is_boolean() && flag.get<bool>();
  }
  if (include_declaration) {
    Json declaration = cursor.index->LocationOf(*context.snapshot, cursor.symbol->declaration, context.encoding);
    if (!declaration.is_null()) locations.push_back(std::move(declaration));
  }
  for (const Occurrence* occurrence : cursor.index->OccurrencesOf(cursor.occurrence->symbol)) {
    if (!occurrence->is_declaration) locations.push_back(context.LocationOf(occurrence->span));
  }
  return locations;
}

// ---------------------------------------------------------------------------------------------
// Rename

bool Renamable(SymbolKind kind) {
  return kind == SymbolKind::kModel || kind == SymbolKind::kNode || kind == SymbolKind::kOutcome ||
         kind == SymbolKind::kParameter || kind == SymbolKind::kPose;
}

void RequireRenamable(const Cursor& cursor) {
  if (cursor.symbol == nullptr) throw RequestError(kRequestFailed, "there is no name here to rename");
  if (!Renamable(cursor.symbol->kind)) {
    throw RequestError(kRequestFailed, "a " + std::string(Spelling(cursor.symbol->kind)) +
                                           " cannot be renamed here: rename models, nodes, "
                                           "outcomes, parameters and taught poses");
  }
  if (cursor.symbol->declaration.file == kNoFile) {
    throw RequestError(kRequestFailed, "`" + cursor.symbol->name + "` is declared outside the models");
  }
}

Json PrepareRename(RequestContext& context, const Json& params) {
  const Cursor cursor = CursorOf(context, params, true);
  RequireRenamable(cursor);
  return {{"range", context.RangeOf(cursor.occurrence->span)}, {"placeholder", cursor.symbol->name}};
}

// The names a node, outcome or parameter shares its scope with: the nodes, outcomes and
// parameters of its model (a transition's target may be a node or an outcome, and a parameter
// named like a node would read as one).
std::set<std::string> NamesInScope(const IndexedSymbol& symbol) {
  std::set<std::string> names;
  const ast::ModelFile& file = *symbol.model->file;
  if (const auto* action = std::get_if<ast::Action>(&file.model)) {
    for (const ast::ParameterDecl& p : action->parameters.parameters) names.insert(p.name.name);
    for (const ast::ExitRule& exit : action->exits) names.insert(exit.outcome.name);
  } else if (const auto* net = std::get_if<ast::Net>(&file.model)) {
    for (const ast::ParameterDecl& p : net->parameters.parameters) names.insert(p.name.name);
    for (const ast::Identifier& outcome : net->outcomes) names.insert(outcome.name);
    for (const ast::NetNode& node : net->nodes) names.insert(node.name.name);
  } else if (const auto* cell = std::get_if<ast::Workcell>(&file.model)) {
    for (const ast::WorkcellItem& item : cell->items) {
      if (const auto* pose = std::get_if<ast::PoseItem>(&item.item)) names.insert(pose->name.name);
    }
  }
  return names;
}

Json Rename(RequestContext& context, const Json& params) {
  const Cursor cursor = CursorOf(context, params, true);
  RequireRenamable(cursor);
  const IndexedSymbol& symbol = *cursor.symbol;
  if (!params.contains("newName") || !params["newName"].is_string()) {
    throw RequestError(error_code::kInvalidParams, "newName is missing");
  }
  const std::string new_name = params["newName"].get<std::string>();
  const bool in_workcell = symbol.kind == SymbolKind::kPose;
  if (!IsPlainIdentifier(new_name, false)) {
    throw RequestError(kRequestFailed, "`" + new_name + "` is no identifier, or it is a keyword");
  }
  if (in_workcell && !IsPlainIdentifier(new_name, true)) {
    throw RequestError(kRequestFailed, "`" + new_name + "` is a word reserved in workcells");
  }
  const CheckRun& run = *context.snapshot->run;
  std::string new_path;
  if (new_name != symbol.name) {
    if (symbol.kind == SymbolKind::kModel) {
      if (IsBuiltinTypeName(new_name)) {
        throw RequestError(kRequestFailed, "`" + new_name + "` is a built-in type");
      }
      const std::string& package = symbol.model->package;
      const std::string qualified = package.empty() ? new_name : package + "." + new_name;
      if (run.symbols->FindModel(qualified) != nullptr) {
        throw RequestError(kRequestFailed, "package `" + (package.empty() ? std::string("(root)") : package) +
                                               "` already has a model `" + new_name + "`");
      }
      const fs::path old_path(symbol.declaration.path);
      new_path = SourceOverlays::Key((old_path.parent_path() / (new_name + old_path.extension().string())).string());
      std::error_code ec;
      if (context.documents.count(new_path) != 0 || fs::exists(new_path, ec)) {
        throw RequestError(kRequestFailed, "the file `" + fs::path(new_path).filename().string() + "` exists already");
      }
    } else {
      const std::set<std::string> names = NamesInScope(symbol);
      if (names.count(new_name) != 0) {
        throw RequestError(kRequestFailed, "`" + new_name + "` is already a name in " +
                                               std::string(ast::Spelling(symbol.model->kind)) + " `" +
                                               symbol.model->qualified_name + "`");
      }
    }
  }
  // The edits by file, each file checked to be the one the snapshot saw.
  std::map<std::string, Json> edits;
  for (const Occurrence* occurrence : cursor.index->OccurrencesOf(cursor.occurrence->symbol)) {
    const std::string path = context.snapshot->PathOf(occurrence->span.file);
    if (!context.SnapshotIsCurrent(path)) {
      throw RequestError(error_code::kContentModified, "`" + path + "` changed since its last check");
    }
    edits[path].push_back({{"range", context.RangeOf(occurrence->span)}, {"newText", new_name}});
  }
  Json changes = Json::array();
  for (auto& [path, file_edits] : edits) {
    Json version = nullptr;
    if (const auto it = context.documents.find(path); it != context.documents.end()) version = it->second.version;
    changes.push_back({{"textDocument", {{"uri", UriFromPath(path)}, {"version", version}}}, {"edits", file_edits}});
  }
  if (!new_path.empty() && new_path != symbol.declaration.path) {
    changes.push_back({{"kind", "rename"},
                       {"oldUri", UriFromPath(symbol.declaration.path)},
                       {"newUri", UriFromPath(new_path)},
                       {"options", {{"overwrite", false}, {"ignoreIfExists", false}}}});
  }
  return {{"documentChanges", changes}};
}

// ---------------------------------------------------------------------------------------------
// Hover

std::string Number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string SourceText(const CheckRun& run, Span span) {
  if (!span.valid()) return {};
  const std::string_view text = run.models.sources.file(span.file).text();
  if (span.begin > span.end || span.end > text.size()) return {};
  return std::string(text.substr(span.begin, span.end - span.begin));
}

std::string SiOf(const ast::QuantityLiteral& literal) {
  if (literal.unit == nullptr) return {};
  const QuantityType* type = QuantityTypeOf(literal.unit->dimension);
  const std::string unit = type != nullptr ? std::string(type->si_unit) : DimensionString(literal.unit->dimension);
  return Number(literal.value_in_si) + " " + unit;
}

// Where a span is: `Spin.action:15`.
std::string WhereOf(const Snapshot& snapshot, Span span) {
  if (!span.valid()) return {};
  const std::string path = snapshot.PathOf(span.file);
  const LineCol at = snapshot.run->models.sources.file(span.file).Locate(span.begin);
  return fs::path(path).filename().string() + ":" + std::to_string(at.line);
}

std::string LikelihoodOf(const ModelSymbol& model, const std::string& outcome) {
  const auto* action = std::get_if<ast::Action>(&model.file->model);
  if (action == nullptr) return {};
  for (const ast::ExitRule& exit : action->exits) {
    if (exit.outcome.name == outcome && exit.likelihood) {
      return exit.likelihood_spelling.empty() ? Number(*exit.likelihood) : exit.likelihood_spelling;
    }
  }
  return {};
}

std::string ParameterLine(const CheckRun& run, const ParamInfo& param) {
  std::string line = "`" + param.decl->name.name + "`: " + DescribeType(param.type);
  if (param.decl->default_value != nullptr) {
    line += " = `" + SourceText(run, param.decl->default_value->span) + "`";
    if (const auto* q = std::get_if<ast::QuantityLiteral>(&param.decl->default_value->node)) {
      if (const std::string si = SiOf(*q); !si.empty() && si != q->number_spelling + " " + q->unit_spelling) {
        line += " (" + si + ")";
      }
    }
  }
  return line;
}

std::string ModelDescription(const CheckRun& run, const ModelSymbol& model) {
  std::string out = "**" + std::string(ast::Spelling(model.kind)) + "** `" + model.qualified_name + "`";
  if (model.kind == ast::ModelKind::kClassDiagram || model.kind == ast::ModelKind::kWorkcell) return out;
  const ModelInfo& info = run.program->info(&model);
  if (!info.outcomes.empty()) {
    out += "\n\nOutcomes:";
    for (const std::string& outcome : info.outcomes) {
      out += "\n- `" + outcome + "`";
      if (const std::string p = LikelihoodOf(model, outcome); !p.empty()) out += " (p = " + p + ")";
    }
  }
  if (!info.params.empty()) {
    out += "\n\nParameters:";
    for (const ParamInfo& param : info.params) out += "\n- " + ParameterLine(run, param);
  }
  return out;
}

std::string TypeText(const ast::TypeRef& type) { return type.ToString(); }

std::string SignatureText(const ast::Method& method) {
  std::string out;
  if (!method.stereotypes.names.empty()) {
    out += "<<";
    for (std::size_t i = 0; i < method.stereotypes.names.size(); ++i) {
      out += (i ? ", " : "") + method.stereotypes.names[i].name;
    }
    out += ">> ";
  }
  out += TypeText(method.return_type) + " " + method.name.name + "(";
  for (std::size_t i = 0; i < method.params.size(); ++i) {
    out += (i ? ", " : "") + TypeText(method.params[i].type) + " " + method.params[i].name.name;
  }
  return out + ")";
}

std::string SymbolHover(const Snapshot& snapshot, const SymbolIndex& index, const IndexedSymbol& symbol,
                        const RequestContext& context) {
  const CheckRun& run = *snapshot.run;
  switch (symbol.kind) {
    case SymbolKind::kModel:
      return ModelDescription(run, *symbol.model);
    case SymbolKind::kNode: {
      const ModelInfo& info = run.program->info(symbol.model);
      const auto* net = std::get_if<ast::Net>(&symbol.model->file->model);
      std::string out = "**node** `" + symbol.name + "` of " + std::string(ast::Spelling(symbol.model->kind)) +
                        " `" + symbol.model->qualified_name + "`";
      if (net != nullptr) {
        for (std::size_t i = 0; i < net->nodes.size() && i < info.node_models.size(); ++i) {
          if (&net->nodes[i] == symbol.node) {
            if (info.node_models[i] != nullptr) {
              out += "\n\n" + ModelDescription(run, *info.node_models[i]);
            } else {
              out += "\n\n`" + net->nodes[i].model.ToString() + "` is not resolved";
            }
          }
        }
      }
      return out;
    }
    case SymbolKind::kParameter: {
      const ParamInfo* param = run.program->info(symbol.model).FindParam(symbol.name);
      std::string out = "**parameter** of " + std::string(ast::Spelling(symbol.model->kind)) + " `" +
                        symbol.model->qualified_name + "`";
      if (param != nullptr) out += "\n\n" + ParameterLine(run, *param);
      return out;
    }
    case SymbolKind::kOutcome: {
      std::string out = "**outcome** `" + symbol.name + "` of " + std::string(ast::Spelling(symbol.model->kind)) +
                        " `" + symbol.model->qualified_name + "`, declared at " +
                        WhereOf(snapshot, Span{symbol.declaration.file, symbol.declaration.begin, symbol.declaration.end});
      if (const std::string p = LikelihoodOf(*symbol.model, symbol.name); !p.empty()) {
        out += "\n\nLikelihood: p = " + p;
      }
      return out;
    }
    case SymbolKind::kMethod: {
      std::string out = "```\n" + SignatureText(*symbol.method) + "\n```\n\nof interface `" +
                        symbol.interface->qualified_name + "`" +
                        (symbol.interface->robot_api ? " (robot API)" : " (domain)");
      return out;
    }
    case SymbolKind::kInterface: {
      std::string out = "**interface** `" + symbol.interface->qualified_name + "`" +
                        (symbol.interface->robot_api ? " (robot API)" : " (domain)");
      if (!symbol.interface->decl->methods.empty()) {
        out += "\n\n```";
        for (const ast::Method& method : symbol.interface->decl->methods) out += "\n" + SignatureText(method) + ";";
        out += "\n```";
      }
      return out;
    }
    case SymbolKind::kPose:
    case SymbolKind::kWorkcellItem: {
      std::string out = "**" + std::string(Spelling(symbol.kind)) + "** `" + symbol.name + "` of workcell `" +
                        symbol.model->qualified_name + "`";
      if (symbol.item != nullptr) out += "\n\n```\n" + SourceText(run, symbol.item->span) + "\n```";
      if (symbol.kind == SymbolKind::kPose) {
        const std::string verdict =
            PoseVerdict(snapshot, symbol.model->file_index, symbol.name, context.workspace.roots());
        if (!verdict.empty()) out += "\n\n" + verdict;
      }
      return out;
    }
    case SymbolKind::kLink: {
      std::string out = "**link** `" + symbol.name + "` of `" + fs::path(symbol.declaration.path).filename().string() + "`";
      const Json range = index.RangeOf(snapshot, symbol.declaration, context.encoding);
      if (range.is_object()) out += ", line " + std::to_string(range["start"]["line"].get<long>() + 1);
      return out;
    }
  }
  return {};
}

Json Hover(RequestContext& context, const Json& params) {
  const Cursor cursor = CursorOf(context, params, false);
  if (cursor.index == nullptr) return nullptr;
  std::string markdown;
  Span span;
  if (cursor.symbol != nullptr) {
    markdown = SymbolHover(*context.snapshot, *cursor.index, *cursor.symbol, context);
    span = cursor.occurrence->span;
  } else if (const ast::Expr* expr = cursor.index->QuantityAt(cursor.file->id, cursor.offset)) {
    const auto& literal = std::get<ast::QuantityLiteral>(expr->node);
    const std::string si = SiOf(literal);
    if (si.empty()) return nullptr;
    const QuantityType* type = QuantityTypeOf(literal.unit->dimension);
    markdown = "`" + SourceText(*context.snapshot->run, expr->span) + "` = " + si;
    if (type != nullptr) markdown += " (" + std::string(type->name) + ")";
    span = expr->span;
  }
  if (markdown.empty()) return nullptr;
  return {{"contents", {{"kind", "markdown"}, {"value", markdown}}}, {"range", context.RangeOf(span)}};
}

}  // namespace

void RegisterNavigation(FeatureTable& table) {
  table.requests["textDocument/definition"] = Definition;
  table.requests["textDocument/references"] = References;
  table.requests["textDocument/prepareRename"] = PrepareRename;
  table.requests["textDocument/rename"] = Rename;
  table.requests["textDocument/hover"] = Hover;
  table.capabilities["definitionProvider"] = true;
  table.capabilities["referencesProvider"] = true;
  table.capabilities["renameProvider"] = {{"prepareProvider", true}};
  table.capabilities["hoverProvider"] = true;
}

}  // namespace lr::lsp
