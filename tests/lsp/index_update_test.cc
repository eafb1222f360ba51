// The symbol index of a re-checked snapshot is updated from the index of the snapshot it was
// re-checked from: the same symbols and occurrences as an index built from scratch, on a chain
// of seeded edits of the shipped models, with the earlier snapshots gone before the update.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "lsp/index.h"
#include "lsp/workspace.h"
#include "tests/analysis/mutants.h"

namespace lr::lsp {
namespace {

const std::string kRoot = LR_SOURCE_DIR;

// Every symbol with what it points at and all of its occurrences, one line each, sorted: two
// indexes of one snapshot render alike when they differ at most in how symbols are numbered.
std::vector<std::string> Render(const SymbolIndex& index) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < index.symbols().size(); ++i) {
    const IndexedSymbol& s = index.symbols()[i];
    char pointers[160];
    std::snprintf(pointers, sizeof pointers, " %p %p %p %p %p %p", static_cast<const void*>(s.interface),
                  static_cast<const void*>(s.method), static_cast<const void*>(s.node),
                  static_cast<const void*>(s.parameter), static_cast<const void*>(s.exit),
                  static_cast<const void*>(s.item));
    std::string line = std::string(Spelling(s.kind)) + " " + s.name + " of " +
                       (s.model != nullptr ? s.model->qualified_name : "-") + " at " + s.declaration.path + ":" +
                       std::to_string(s.declaration.begin) + "-" + std::to_string(s.declaration.end) + pointers;
    for (const Occurrence* o : index.OccurrencesOf(i)) {
      line += " | " + std::to_string(o->span.file) + ":" + std::to_string(o->span.begin) + "-" +
              std::to_string(o->span.end) + (o->is_declaration ? "d" : "");
    }
    lines.push_back(std::move(line));
  }
  std::sort(lines.begin(), lines.end());
  return lines;
}

// Applies seeded mutations of the shipped models one after the other, as edits of open
// documents, and indexes every `every`-th snapshot (the editor's indexer skips snapshots that a
// newer one replaced before it got to them); each index must be the one built from scratch.
void CheckChainOfEdits(std::size_t every, std::size_t at_least_updated) {
  Workspace workspace;
  std::string error;
  workspace.Configure({kRoot, "models/cells/ScrewCell.workcell"}, error);
  ASSERT_EQ(error, "");
  std::map<std::string, Document> documents;
  std::uint64_t generation = 1;
  std::shared_ptr<const Snapshot> snapshot = workspace.Check(documents, generation);
  SymbolIndex::Of(*snapshot, workspace.workcell());
  std::size_t updated = 0, indexed = 0, edits = 0;
  for (const mutants::Mutant& mutant : mutants::MakeMutants(kRoot + "/models", 4, 31)) {
    SCOPED_TRACE(mutant.file + " line " + std::to_string(mutant.line) + ": " + mutants::KindName(mutant.kind));
    const std::string path = SourceOverlays::Key(kRoot + "/models/" + mutant.file);
    if (documents.count(path) != 0) continue;  // one mutation per file, kept
    documents[path] = Document{path, UriFromPath(path), "lightrocks", 1, mutant.text};
    std::shared_ptr<const Snapshot> next = workspace.Check(documents, ++generation, snapshot.get());
    snapshot = std::move(next);  // the earlier snapshot, its run and its symbol table are gone
    if (++edits % every != 0) continue;
    const std::shared_ptr<const SymbolIndex> index = SymbolIndex::Of(*snapshot, workspace.workcell());
    const SymbolIndex whole(*snapshot, workspace.workcell());
    ASSERT_FALSE(whole.updated());
    ASSERT_EQ(Render(*index), Render(whole));
    ++indexed;
    updated += index->updated() ? 1 : 0;
  }
  std::printf("%zu of %zu indexes updated rather than built whole\n", updated, indexed);
  EXPECT_GE(indexed, 6u);
  // A mutation that changes what a file declares is a whole check, which starts a new lineage.
  EXPECT_GE(updated, at_least_updated);
}

TEST(SymbolIndexUpdate, AnUpdatedIndexIsTheIndexBuiltFromScratch) { CheckChainOfEdits(1, 10); }

TEST(SymbolIndexUpdate, SnapshotsNeverIndexedInBetweenAreSkipped) { CheckChainOfEdits(3, 2); }

}  // namespace
}  // namespace lr::lsp
