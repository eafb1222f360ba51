// `diff --workcell`: what changed in the workcell. A taught pose's definition changes the nets
// that name it; anything else the cell is built from changes every net's verification: the
// workcell's other items, and the files the robot descriptions may read — the URDFs and SRDFs
// the workcell names and every file where a mesh may come from (the description's own tree, the
// mesh folders, the package folders; docs/verification.md), compared by content. Folders outside
// both versions (a package installed on the machine) are the same for both and not read.
#include "pipeline/internal/diff_cell.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>

#include "frontend/loader.h"
#include "frontend/overlays.h"

namespace lr::internal {
namespace {

namespace fs = std::filesystem;

void PosesIn(const ast::Expr* expr, std::set<std::string>& out) {
  if (expr == nullptr) return;
  std::visit(
      [&](const auto& node) {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<T, ast::PoseRef>) {
          out.insert(node.name.name);
        } else if constexpr (std::is_same_v<T, ast::MemberExpr>) {
          PosesIn(node.base.get(), out);
          for (const ast::ExprPtr& argument : node.arguments) PosesIn(argument.get(), out);
        } else if constexpr (std::is_same_v<T, ast::UnaryExpr>) {
          PosesIn(node.operand.get(), out);
        } else if constexpr (std::is_same_v<T, ast::BinaryExpr>) {
          PosesIn(node.lhs.get(), out);
          PosesIn(node.rhs.get(), out);
        }
      },
      expr->node);
}

std::string Collapsed(std::string_view text) {
  std::string out;
  bool space = false;
  for (const char c : text) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += c;
  }
  return out;
}

// Bounds the files one version's cell may be compared by, so that a mesh folder such as `/`
// cannot stall a diff; past it the cell counts as changed (every net verified again).
constexpr std::size_t kMostWatchedFiles = 200'000;

// The workcell as far as a change of it matters: each taught pose's text, the text of everything
// else, and the files the cell may read, each under a key that is the same in both versions for
// the same file: its path below the version's top, or `!` and its absolute path outside it.
struct CellText {
  bool present = false;
  std::map<std::string, std::string> poses;
  std::string rest;
  std::map<std::string, std::string> files;  // key to the absolute path to read
  std::set<std::string> folders;             // keys of the folders watched
  bool too_many = false;
};

std::string Key(const DiffSide& side, const fs::path& path) {
  const std::string normal = SourceOverlays::Key(path.string());  // absolute, lexically normal
  const fs::path inside = fs::path(normal).lexically_relative(side.tree->top());
  if (!inside.empty() && *inside.begin() != "..") return inside.generic_string();
  return "!" + normal;
}

// Every file below `folder` but models and hidden entries (`.git`).
void Watch(const DiffSide& side, const fs::path& written, CellText& cell) {
  // Lexically normal before the disk is asked: a revision's folders that hold only models
  // (`models/cells/../robots`) are in memory, not on disk.
  const fs::path folder = SourceOverlays::Key(written.string());
  const std::string key = Key(side, folder);
  if (!cell.folders.insert(key).second || key.starts_with("!")) return;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return;
  const auto options = fs::directory_options::skip_permission_denied;
  for (fs::recursive_directory_iterator it(folder, options, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.starts_with(".")) {
      if (it->is_directory(ec)) it.disable_recursion_pending();
      continue;
    }
    // Models are compared as models, and a configuration is no file a cell reads.
    if (!it->is_regular_file(ec) || IsModelFileName(name) || name == "lightrocks.toml") continue;
    if (cell.files.size() >= kMostWatchedFiles) {
      cell.too_many = true;
      return;
    }
    cell.files.emplace(Key(side, it->path()), it->path().string());
  }
}

CellText CellTextOf(const DiffSide& side, const VerifyOptions& verify) {
  CellText cell;
  if (side.workcell.empty()) return cell;
  const ModelSymbol* model = FindWorkcell(*side.run, side.workcell);
  if (model == nullptr) return cell;
  const auto* workcell = std::get_if<ast::Workcell>(&model->file->model);
  if (workcell == nullptr) return cell;
  cell.present = true;
  const SourceFile& source = side.run->models.sources.file(model->file->file);
  for (const ast::WorkcellItem& item : workcell->items) {
    const std::string text =
        Collapsed(source.text().substr(item.span.begin, item.span.end - item.span.begin));
    if (const auto* pose = std::get_if<ast::PoseItem>(&item.item)) {
      cell.poses[pose->name.name] = text;
    } else {
      cell.rest += text + "\n";
    }
  }
  // The files as the resolved workcell opens them, and where their meshes may come from.
  auto it = side.program().workcells.find(model);
  if (it == side.program().workcells.end()) return cell;
  const WorkcellValue& value = it->second;
  auto file = [&](const WorkcellFile& f) {
    cell.files.emplace(Key(side, f.path), SourceOverlays::Key(f.path));
  };
  auto description = [&](const WorkcellFile& urdf) {
    file(urdf);
    fs::path folder = fs::path(urdf.path).parent_path();
    if (folder.filename() == "urdf") folder = folder.parent_path();
    Watch(side, folder, cell);
  };
  if (value.robot) {
    description(value.robot->urdf);
    if (value.robot->srdf) file(*value.robot->srdf);
  }
  if (value.tool) description(value.tool->urdf);
  for (const WorkcellBody& body : value.bodies) {
    if (body.shape.kind == WorkcellShape::Kind::kMesh) file(body.shape.mesh);
  }
  for (const std::string& folder : verify.model_roots) Watch(side, folder, cell);
  for (const auto& [name, folder] : verify.packages) Watch(side, folder, cell);
  return cell;
}

std::optional<std::string> ReadDisk(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

std::set<std::string> PosesOf(const ModelSymbol& model) {
  std::set<std::string> poses;
  auto parameters = [&](const ast::ParameterBlock& block) {
    for (const ast::ParameterDecl& p : block.parameters) PosesIn(p.default_value.get(), poses);
  };
  if (const auto* action = std::get_if<ast::Action>(&model.file->model)) {
    parameters(action->parameters);
    for (const ast::Statement& s : action->execution) PosesIn(s.expr.get(), poses);
    for (const ast::EntryRule& rule : action->entries) PosesIn(rule.condition.get(), poses);
    for (const ast::ExitRule& rule : action->exits) PosesIn(rule.condition.get(), poses);
  } else if (const auto* net = std::get_if<ast::Net>(&model.file->model)) {
    parameters(net->parameters);
    for (const ast::Transition& t : net->transitions) {
      for (const ast::Assignment& a : t.assignments) PosesIn(a.value.get(), poses);
    }
  }
  return poses;
}

CellChange CompareCells(const DiffSession& session, const VerifyOptions& base_verify,
                        const VerifyOptions& head_verify) {
  const CellText before = CellTextOf(session.base, base_verify);
  const CellText after = CellTextOf(session.head, head_verify);
  CellChange change;
  for (const auto& [pose, text] : before.poses) {
    auto it = after.poses.find(pose);
    if (it == after.poses.end() || it->second != text) change.poses.insert(pose);
  }
  for (const auto& [pose, text] : after.poses) {
    if (!before.poses.contains(pose)) change.poses.insert(pose);
  }
  auto changed = [&](std::string why) {
    change.cell = true;
    change.why = std::move(why);
    return change;
  };
  if (before.present != after.present) return changed("the workcell is in one version only");
  if (before.rest != after.rest) return changed("the workcell's robot, tool, bodies or bindings");
  if (before.too_many || after.too_many) return changed("too many files to compare");
  if (before.folders != after.folders) return changed("the folders meshes may come from");
  for (auto b = before.files.begin(), a = after.files.begin();
       b != before.files.end() || a != after.files.end(); ++b, ++a) {
    if (b == before.files.end() || a == after.files.end() || b->first != a->first) {
      const std::string key = b == before.files.end() ? a->first : b->first;
      return changed("`" + key + "` is in one version only");
    }
    // Outside both versions a file is the same file for both.
    if (b->first.starts_with("!")) continue;
    if (ReadDisk(b->second) != ReadDisk(a->second)) return changed("`" + b->first + "`");
  }
  return change;
}

}  // namespace lr::internal
