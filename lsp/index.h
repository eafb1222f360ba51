#pragma once
/// The symbol index of a snapshot: every occurrence of a name in the loaded model files with the
/// declaration it refers to — models, interfaces and methods, nodes, outcomes, parameters,
/// taught poses and the URDF links a workcell names. Go to definition, references, rename and
/// hover answer from it. Built once per snapshot, on first use (SymbolIndex::Of).

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "frontend/ast.h"
#include "frontend/symbol_table.h"
#include "lsp/json_rpc.h"
#include "lsp/text.h"
#include "lsp/workspace.h"

namespace lr::lsp {

/// JSON-RPC error of LSP 3.17 that json_rpc.h does not list: a request the server understood
/// but refuses (a rename that would clash).
inline constexpr int kRequestFailed = -32803;

enum class SymbolKind : std::uint8_t {
  kModel, kInterface, kMethod, kNode, kOutcome, kParameter, kPose, kLink, kWorkcellItem
};
std::string_view Spelling(SymbolKind kind);  // "model", "interface", …

/// A place in a file: a loaded model file (`file` valid) or a file the snapshot did not load as
/// a model (a URDF: `file` is kNoFile, `path` names it).
struct Place {
  std::string path;  // path key
  FileId file = kNoFile;
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
};

/// One declared thing. The pointers say which one; those that do not apply are null.
struct IndexedSymbol {
  SymbolKind kind = SymbolKind::kModel;
  std::string name;
  Place declaration;                    // of the declaring identifier
  const ModelSymbol* model = nullptr;   // kModel: the model; node, outcome, parameter: the
                                        // model declaring it; pose, link, item: the workcell
  const InterfaceSymbol* interface = nullptr;  // kInterface, kMethod
  const ast::Method* method = nullptr;         // kMethod
  const ast::NetNode* node = nullptr;          // kNode
  const ast::ParameterDecl* parameter = nullptr;  // kParameter
  const ast::ExitRule* exit = nullptr;         // kOutcome of an action: the first exit rule
  const ast::WorkcellItem* item = nullptr;     // kPose, kWorkcellItem
};

struct Occurrence {
  Span span;               // of the name
  std::size_t symbol = 0;  // into SymbolIndex::symbols()
  bool is_declaration = false;
};

class SymbolIndex {
 public:
  /// `workcell`: the path key of the workcell the workspace configures (Workspace::workcell()),
  /// empty when none is: `@pose` resolves to its poses. With `earlier`, the index of a snapshot
  /// this one's run was re-checked from (CheckRun::RecheckedSince), that index is updated: the
  /// files not re-checked since are taken over, only the others indexed again; the result is
  /// the index a build from scratch makes, up to the numbering of symbols.
  SymbolIndex(const Snapshot& snapshot, std::string workcell, const SymbolIndex* earlier = nullptr);

  /// The index of `snapshot`, built on first use and kept with the snapshot (rebuilt when the
  /// configured workcell differs from the one it was built with); updated from the index of
  /// the newest index of the snapshot's lineage (Snapshot::Derived::Lineage) where it can be.
  static std::shared_ptr<const SymbolIndex> Of(const Snapshot& snapshot, const std::string& workcell);

  /// True when this index was updated from an earlier one rather than built whole.
  bool updated() const { return updated_; }

  const std::vector<IndexedSymbol>& symbols() const { return symbols_; }
  /// The occurrence whose name covers `offset` in file `file` (its end included), or null.
  const Occurrence* At(FileId file, std::uint32_t offset) const;
  /// Every occurrence of `symbol`, the declaration included, in file and offset order.
  std::vector<const Occurrence*> OccurrencesOf(std::size_t symbol) const;
  /// The quantity literal covering `offset` in `file` with its span, or null.
  const ast::Expr* QuantityAt(FileId file, std::uint32_t offset) const;

  /// The text of a file a declaration lies in that is not a loaded model (a URDF), or null.
  const std::string* ExternalText(const std::string& path) const;
  /// The protocol range of a place.
  Json RangeOf(const Snapshot& snapshot, const Place& place, PositionEncoding encoding) const;
  Json LocationOf(const Snapshot& snapshot, const Place& place, PositionEncoding encoding) const;

  /// The workcell the workspace configures, as loaded in the snapshot, or null.
  const ModelSymbol* workcell() const { return workcell_; }

 private:
  friend class IndexBuilder;
  std::vector<IndexedSymbol> symbols_;
  std::map<FileId, std::vector<Occurrence>> occurrences_;  // sorted by span.begin
  std::map<FileId, std::vector<const ast::Expr*>> quantities_;
  std::map<std::string, std::string> external_;  // path → text
  std::string workcell_path_;
  const ModelSymbol* workcell_ = nullptr;
  // For updating: the ids of the symbols of each model (by index in the symbol table), each
  // symbol's interface declaration (its InterfaceSymbol belongs to a table that may be gone),
  // and the run the index was built for.
  std::vector<std::vector<std::size_t>> owned_;
  std::vector<const ast::Interface*> interface_decl_;
  std::uint64_t run_id_ = 0;
  bool updated_ = false;

  explicit SymbolIndex(std::string workcell) : workcell_path_(std::move(workcell)) {}
};

/// True when `name` may name a model, node, outcome, parameter or pose: an identifier that is
/// no keyword (nor, for `in_workcell`, a word reserved in workcells).
bool IsPlainIdentifier(std::string_view name, bool in_workcell);

}  // namespace lr::lsp
