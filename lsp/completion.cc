// Completion. The context comes from the current text up to the cursor, lexed here: which block
// the cursor is in (the model, `parameters`, `execution`, an interface), the tokens of the
// statement it is in, and the word it is in. What the models declare comes from the latest
// snapshot: the symbol table for the models of a layer, the resolved program for outcomes and
// parameters, the configured workcell for taught poses. The current text's own parse supplies
// its package, imports and nodes, so that a node declared a moment ago completes too.
//
// Offered:
//   - keywords valid where the cursor is (top of the file, a net, an action, a workcell item);
//   - a net's node types: the models of the layer below, visible ones and the others with an
//     edit adding their import; a node's name, the net's nodes and outcomes in transitions;
//   - `node:` the outcomes of that node's model;
//   - `target (` and after `,` in a transition: the target's parameters not yet assigned;
//   - after a number and a space: units, those of the expected dimension when it is known;
//   - `@`: the taught poses of the configured workcell (its SRDF group states too);
//   - types at the start of a declaration in `parameters` and interfaces, methods after `p.` in
//     an action when `p` is a robot API parameter, model names after `import`.
#include "lsp/completion.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "analysis/program.h"
#include "frontend/lexer.h"
#include "frontend/parser.h"
#include "pipeline/srdf_poses.h"

namespace lr::lsp {
namespace {

namespace item_kind {
constexpr int kMethod = 2, kField = 5, kVariable = 6, kClass = 7, kInterface = 8, kModule = 9,
              kUnit = 11, kKeyword = 14, kEnumMember = 20, kConstant = 21, kStruct = 22;
}

struct Tok {
  TokenKind kind;
  std::uint32_t begin = 0, end = 0;
  std::string_view text;
  std::string_view unit_text;  // quantity literals
};

struct Frame {
  std::string owner;           // "file", "skill", "parameters", "execution", "interface", …
  std::size_t first = 0;       // index of the first token inside the block
  std::size_t statement = 0;   // index of the first token of the current statement
};

bool IsWordChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

bool IsNetKind(const std::string& owner) { return owner == "skill" || owner == "task" || owner == "process"; }

std::string ModelKeyword(ast::ModelKind kind) {
  switch (kind) {
    case ast::ModelKind::kClassDiagram: return "classdiagram";
    case ast::ModelKind::kAction: return "action";
    case ast::ModelKind::kSkill: return "skill";
    case ast::ModelKind::kTask: return "task";
    case ast::ModelKind::kProcess: return "process";
    case ast::ModelKind::kWorkcell: return "workcell";
  }
  return {};
}

// The kind of the nodes of a net of kind `owner` (LR201–LR203).
ast::ModelKind NodeKindOf(const std::string& owner) {
  if (owner == "process") return ast::ModelKind::kTask;
  if (owner == "task") return ast::ModelKind::kSkill;
  return ast::ModelKind::kAction;
}

class Completer {
 public:
  Completer(RequestContext& context, std::string path, std::string text, std::uint32_t cursor)
      : context_(context), path_(std::move(path)), text_(std::move(text)), cursor_(cursor) {
    if (context.snapshot != nullptr && context.snapshot->run != nullptr) run_ = context.snapshot->run.get();
    id_ = sources_.Add(path_, text_);
    DiagnosticSink sink;
    tree_ = Parse(sources_.file(id_), id_, sink);
    prefix_id_ = sources_.Add(path_, text_.substr(0, cursor_));
  }

  Json Run() {
    DiagnosticSink sink;
    const SourceFile& prefix = sources_.file(prefix_id_);
    Lexer lexer(prefix, prefix_id_, sink);
    for (Token t = lexer.Next(); t.kind != TokenKind::kEndOfFile; t = lexer.Next()) {
      tokens_.push_back({t.kind, t.span.begin, t.span.end, t.text, t.unit_text});
    }
    // Nothing inside a comment or a string.
    if (!lexer.comments().empty() && lexer.comments().back().span.end >= cursor_) {
      const Comment& last = lexer.comments().back();
      const bool closed = last.text.size() >= 4 && last.text.substr(0, 2) == "/*" &&
                          last.text.substr(last.text.size() - 2) == "*/";
      if (last.text.substr(0, 2) == "//" || !closed) return Result();
    }
    if (!tokens_.empty() && tokens_.back().kind == TokenKind::kStringLiteral && tokens_.back().end == cursor_) {
      const std::string_view s = tokens_.back().text;
      if (s.size() < 2 || s.back() != '"') return Result();
    }
    // The word being typed.
    word_begin_ = cursor_;
    while (word_begin_ > 0 && IsWordChar(text_[word_begin_ - 1])) --word_begin_;
    if (!tokens_.empty() && tokens_.back().kind == TokenKind::kQuantityLiteral && tokens_.back().end == cursor_) {
      const Tok number = tokens_.back();
      tokens_.pop_back();
      Frames();
      Units(number.unit_text.empty() ? word_begin_
                                     : static_cast<std::uint32_t>(number.unit_text.data() - prefix.text().data()));
      return Result();
    }
    if (word_begin_ < cursor_ && !tokens_.empty() && tokens_.back().end == cursor_ &&
        tokens_.back().begin == word_begin_) {
      if (tokens_.back().kind == TokenKind::kIntLiteral || tokens_.back().kind == TokenKind::kDoubleLiteral) {
        return Result();  // typing a number
      }
      tokens_.pop_back();
    }
    Frames();
    Dispatch();
    return Result();
  }

 private:
  // ---- context

  void Frames() {
    frames_.push_back({"file", 0, 0});
    for (std::size_t i = 0; i < tokens_.size(); ++i) {
      const TokenKind kind = tokens_[i].kind;
      if (kind == TokenKind::kLeftBrace) {
        std::string owner = "block";
        for (std::size_t k = frames_.back().statement; k < i; ++k) {
          const std::string_view t = tokens_[k].text;
          if (t == "classdiagram" || t == "action" || t == "skill" || t == "task" || t == "process" ||
              t == "workcell" || t == "parameters" || t == "execution" || t == "interface") {
            owner = std::string(t);
            break;
          }
        }
        frames_.push_back({owner, i + 1, i + 1});
      } else if (kind == TokenKind::kRightBrace) {
        if (frames_.size() > 1) frames_.pop_back();
        frames_.back().statement = i + 1;
      } else if (kind == TokenKind::kSemicolon) {
        frames_.back().statement = i + 1;
      }
    }
    statement_.assign(tokens_.begin() + static_cast<std::ptrdiff_t>(frames_.back().statement), tokens_.end());
  }

  const Tok* Prev(std::size_t back = 0) const {
    return statement_.size() > back ? &statement_[statement_.size() - 1 - back] : nullptr;
  }
  bool PrevIs(TokenKind kind, std::size_t back = 0) const {
    const Tok* t = Prev(back);
    return t != nullptr && t->kind == kind;
  }
  // Index in statement_ of the first token of `kind`, or npos.
  std::size_t Find(TokenKind kind) const {
    for (std::size_t i = 0; i < statement_.size(); ++i) {
      if (statement_[i].kind == kind) return i;
    }
    return std::string::npos;
  }
  // Index in statement_ of the `(` still open at the end, or npos.
  std::size_t OpenParen() const {
    std::vector<std::size_t> open;
    for (std::size_t i = 0; i < statement_.size(); ++i) {
      if (statement_[i].kind == TokenKind::kLeftParen) open.push_back(i);
      if (statement_[i].kind == TokenKind::kRightParen && !open.empty()) open.pop_back();
    }
    return open.empty() ? std::string::npos : open.back();
  }

  void Dispatch() {
    const std::string& owner = frames_.back().owner;
    // A number, a space, the cursor: units.
    if (word_begin_ == cursor_ && !statement_.empty()) {
      const Tok& last = statement_.back();
      if ((last.kind == TokenKind::kIntLiteral || last.kind == TokenKind::kDoubleLiteral) && last.end < cursor_) {
        const std::string_view gap = std::string_view(text_).substr(last.end, cursor_ - last.end);
        if (gap.find_first_not_of(" \t") == std::string_view::npos) {
          statement_.pop_back();
          Units(cursor_);
          return;
        }
      }
    }
    if (PrevIs(TokenKind::kAt)) {
      Poses();
      return;
    }
    if (frames_.size() == 1) {
      TopLevel();
    } else if (IsNetKind(owner)) {
      InNet(owner);
    } else if (owner == "action") {
      InAction();
    } else if (owner == "workcell") {
      InWorkcell();
    } else if (owner == "classdiagram") {
      if (statement_.empty() || PrevIs(TokenKind::kStereoClose)) Keyword("interface");
    } else if (owner == "parameters" || owner == "interface") {
      if (statement_.empty() || (owner == "interface" && PrevIs(TokenKind::kStereoClose))) {
        Types(owner == "interface" || frames_[1].owner == "action" || frames_[1].owner == "classdiagram");
      }
      if (owner == "interface" && PrevIs(TokenKind::kComma) && OpenParen() != std::string::npos) Types(true);
      if (owner == "interface" && PrevIs(TokenKind::kLeftParen)) Types(true);
    } else if (owner == "execution") {
      Expression();
    }
  }

  void TopLevel() {
    bool model_seen = false;
    for (const Tok& t : tokens_) {
      const std::string_view s = t.text;
      model_seen = model_seen || s == "classdiagram" || s == "action" || s == "skill" || s == "task" ||
                   s == "process" || s == "workcell";
    }
    if (!statement_.empty() && statement_.front().kind == TokenKind::kImport) {
      if (Find(TokenKind::kSemicolon) == std::string::npos) ImportNames(statement_.size() > 1 ? statement_[1].begin : word_begin_);
      return;
    }
    if (model_seen) return;
    if (!statement_.empty() && !PrevIs(TokenKind::kStereoClose)) return;
    if (tokens_.empty()) Keyword("package");
    if (statement_.empty()) Keyword("import");
    const std::optional<ast::ModelKind> kind =
        ast::ModelKindForExtension(std::filesystem::path(path_).extension().string());
    if (kind) {
      Keyword(ModelKeyword(*kind));
    } else {
      for (const char* k : {"classdiagram", "action", "skill", "task", "process", "workcell"}) Keyword(k);
    }
  }

  void InNet(const std::string& owner) {
    const ast::Net* net = std::get_if<ast::Net>(&tree_.model);
    const std::size_t arrow = Find(TokenKind::kArrow);
    const std::size_t paren = OpenParen();
    if (arrow != std::string::npos && paren != std::string::npos && paren > arrow) {
      // Assignments of a transition: `target (a = …, |`.
      std::size_t segment = paren + 1;
      for (std::size_t i = paren + 1; i < statement_.size(); ++i) {
        if (statement_[i].kind == TokenKind::kComma) segment = i + 1;
      }
      bool has_assign = false;
      for (std::size_t i = segment; i < statement_.size(); ++i) has_assign |= statement_[i].kind == TokenKind::kAssign;
      if (has_assign) {
        Expression();
        return;
      }
      if (segment != statement_.size() || paren == 0 || statement_[paren - 1].kind != TokenKind::kIdentifier) return;
      std::set<std::string> assigned;
      for (std::size_t i = paren + 1; i + 1 < statement_.size(); ++i) {
        if (statement_[i].kind == TokenKind::kIdentifier && statement_[i + 1].kind == TokenKind::kAssign) {
          assigned.insert(std::string(statement_[i].text));
        }
      }
      const ModelSymbol* target = NodeModel(std::string(statement_[paren - 1].text));
      if (target == nullptr || run_ == nullptr) return;
      for (const ParamInfo& p : run_->program->info(target).params) {
        if (p.type.is_robot_api() || assigned.count(p.decl->name.name)) continue;
        Add(p.decl->name.name, item_kind::kField, p.decl->type.ToString(), p.decl->name.name + " = ");
      }
      return;
    }
    if (arrow == std::string::npos && PrevIs(TokenKind::kColon) && PrevIs(TokenKind::kIdentifier, 1)) {
      const ModelSymbol* model = NodeModel(std::string(Prev(1)->text));
      if (model == nullptr || run_ == nullptr) return;
      for (const std::string& outcome : run_->program->info(model).outcomes) {
        Add(outcome, item_kind::kEnumMember, "outcome of " + model->name);
      }
      return;
    }
    if (PrevIs(TokenKind::kArrow)) {
      NodeNames();
      if (net != nullptr) {
        for (const ast::Identifier& outcome : net->outcomes) Add(outcome.name, item_kind::kEnumMember, "outcome");
      }
      return;
    }
    if (arrow == std::string::npos && PrevIs(TokenKind::kComma) && !statement_.empty() &&
        statement_.front().kind == TokenKind::kIdentifier) {
      NodeNames();
      return;
    }
    // `Spin |`: the name of a node, the type's name in lower camel case.
    if (statement_.size() == 1 && statement_[0].kind == TokenKind::kIdentifier) {
      std::string name(statement_[0].text);
      if (!name.empty() && name[0] >= 'A' && name[0] <= 'Z') {
        name[0] = static_cast<char>(name[0] - 'A' + 'a');
        Add(name, item_kind::kVariable, "node name");
      }
      return;
    }
    if (!statement_.empty()) return;
    // The start of a statement: keywords in order, node types until the first transition.
    bool outcomes = false, start = false, transition = false, parameters = false;
    for (std::size_t i = frames_.back().first; i < tokens_.size(); ++i) {
      outcomes |= tokens_[i].kind == TokenKind::kOutcomes;
      start |= tokens_[i].kind == TokenKind::kStart;
      transition |= tokens_[i].kind == TokenKind::kArrow;
      parameters |= tokens_[i].kind == TokenKind::kParameters;
    }
    if (!parameters && !outcomes) Keyword("parameters");
    if (!outcomes) Keyword("outcomes");
    if (net != nullptr) {
      for (const ast::Transition& t : net->transitions) start |= t.from_start;
    }
    if (!start && outcomes) Keyword("start");
    if (outcomes && !transition) NodeTypes(NodeKindOf(owner));
    if (outcomes) NodeNames();
  }

  void InAction() {
    if (statement_.empty()) {
      for (const char* k : {"parameters", "execution", "entry", "exit", "duration"}) Keyword(k);
      return;
    }
    const TokenKind first = statement_.front().kind;
    if (first == TokenKind::kEntry || first == TokenKind::kDuration ||
        (first == TokenKind::kExit && Find(TokenKind::kColon) != std::string::npos)) {
      Expression();
    }
  }

  void InWorkcell() {
    static const std::map<std::string, std::vector<const char*>, std::less<>> kFollowing{
        {"robot", {"urdf", "srdf", "tip", "base", "rpy"}},
        {"tool", {"urdf", "mount", "at", "rpy", "tcp", "open", "suction"}},
        {"box", {"size", "at", "rpy"}},
        {"cylinder", {"radius", "length", "at", "rpy"}},
        {"sphere", {"radius", "at", "rpy"}},
        {"mesh", {"file", "scale", "at", "rpy"}},
        {"contact", {"with"}},
        {"allow", {"with"}},
        {"pose", {"joints", "at", "rpy", "near"}},
    };
    if (statement_.empty()) {
      for (const char* k : {"robot", "tool", "box", "cylinder", "sphere", "mesh", "object", "contact", "allow",
                            "pose", "bind"}) {
        Keyword(k);
      }
      return;
    }
    std::size_t head = 0;
    if (statement_[0].text == "object") {
      if (statement_.size() == 1) {
        for (const char* k : {"box", "cylinder", "sphere", "mesh"}) Keyword(k);
        return;
      }
      head = 1;
    }
    if (statement_.size() <= head + 1 || OpenParen() != std::string::npos) return;
    const Tok& prev = statement_.back();
    if (prev.kind != TokenKind::kIdentifier && prev.kind != TokenKind::kStringLiteral &&
        prev.kind != TokenKind::kRightParen && prev.kind != TokenKind::kIntLiteral &&
        prev.kind != TokenKind::kDoubleLiteral && prev.kind != TokenKind::kQuantityLiteral) {
      return;
    }
    // After a word that takes a value, the value comes first.
    if (prev.kind == TokenKind::kIdentifier && IsWorkcellKeyword(prev.text) && statement_.size() > head + 2) return;
    const auto it = kFollowing.find(statement_[head].text);
    if (it == kFollowing.end()) return;
    std::set<std::string_view> used;
    for (const Tok& t : statement_) used.insert(t.text);
    for (const char* word : it->second) {
      if (!used.count(word) || std::string_view(word) == "rpy") Keyword(word);
    }
  }

  // Inside an expression: the model's parameters, methods after `p.`.
  void Expression() {
    const ModelSymbol* self = SelfModel();
    if (PrevIs(TokenKind::kDot) && PrevIs(TokenKind::kIdentifier, 1)) {
      if (self == nullptr || run_ == nullptr) return;
      const ParamInfo* param = run_->program->info(self).FindParam(Prev(1)->text);
      if (param == nullptr || param->type.kind != Type::Kind::kInterface || param->type.interface == nullptr) return;
      for (const std::string& method : run_->program->MethodNames(param->type.interface)) {
        Add(method, item_kind::kMethod, param->type.interface->qualified_name);
      }
      return;
    }
    const ast::ParameterBlock* block = nullptr;
    if (const auto* net = std::get_if<ast::Net>(&tree_.model)) block = &net->parameters;
    if (const auto* action = std::get_if<ast::Action>(&tree_.model)) block = &action->parameters;
    if (block == nullptr) return;
    for (const ast::ParameterDecl& p : block->parameters) {
      Add(p.name.name, item_kind::kVariable, p.type.ToString());
    }
  }

  // ---- sources of items

  void Keyword(const std::string& word) { Add(word, item_kind::kKeyword, "keyword"); }

  void Types(bool robot_api) {
    for (const char* t : {"boolean", "int", "double", "String"}) Add(t, item_kind::kKeyword, "primitive type");
    Add("Pose", item_kind::kStruct, "taught pose");
    for (const QuantityType& q : AllQuantityTypes()) {
      Add(std::string(q.name), item_kind::kStruct, "quantity (" + std::string(q.si_unit) + ")");
    }
    if (run_ == nullptr) return;
    for (const ModelSymbol* diagram : VisibleModels(ast::ModelKind::kClassDiagram)) {
      for (const InterfaceSymbol* interface : run_->symbols->InterfacesOf(*diagram)) {
        if (interface->robot_api && !robot_api) continue;
        Add(interface->decl->name.name, item_kind::kInterface, interface->qualified_name);
      }
    }
  }

  void Units(std::uint32_t replace_from) {
    std::optional<Dimension> expected = ExpectedDimension();
    const Json range = LineIndex(text_).Range(replace_from, cursor_, context_.encoding);
    for (const Unit& unit : AllUnits()) {
      if (expected && !(unit.dimension == *expected)) continue;
      const QuantityType* type = QuantityTypeOf(unit.dimension);
      Json item{{"label", std::string(unit.spelling)},
                {"kind", item_kind::kUnit},
                {"detail", type ? std::string(type->name) : DimensionString(unit.dimension)},
                {"filterText", std::string(unit.spelling)},
                {"textEdit", {{"range", range}, {"newText", std::string(unit.spelling)}}}};
      Push(std::move(item));
    }
  }

  // The dimension the number before the cursor (statement_ ends before it) should have.
  std::optional<Dimension> ExpectedDimension() {
    std::size_t end = statement_.size();
    while (end > 0 && statement_[end - 1].kind == TokenKind::kMinus) --end;
    const std::string& owner = frames_.back().owner;
    if (owner == "workcell") {
      for (std::size_t i = end; i-- > 0;) {
        const std::string_view w = statement_[i].text;
        if (statement_[i].kind != TokenKind::kIdentifier || !IsWorkcellKeyword(w)) continue;
        if (w == "at" || w == "size" || w == "tcp" || w == "base" || w == "radius" || w == "length") {
          return FindQuantityType("Length")->dimension;
        }
        if (w == "rpy") return FindQuantityType("Angle")->dimension;
        return std::nullopt;
      }
      return std::nullopt;
    }
    if (end < 2 || statement_[end - 1].kind != TokenKind::kAssign || statement_[end - 2].kind != TokenKind::kIdentifier) {
      return std::nullopt;
    }
    const std::string name(statement_[end - 2].text);
    const auto quantity = [](const Type& type) -> std::optional<Dimension> {
      if (type.kind == Type::Kind::kQuantity) return type.dimension;
      return std::nullopt;
    };
    if (owner == "parameters") {
      if (end >= 3 && statement_[end - 3].kind == TokenKind::kIdentifier) {
        if (const QuantityType* q = FindQuantityType(statement_[end - 3].text)) return q->dimension;
      }
      return std::nullopt;
    }
    const std::size_t arrow = Find(TokenKind::kArrow);
    std::size_t paren = std::string::npos;
    for (std::size_t i = arrow == std::string::npos ? end : arrow; i < end; ++i) {
      if (statement_[i].kind == TokenKind::kLeftParen) paren = i;
    }
    if (IsNetKind(owner) && paren != std::string::npos && paren > 0 &&
        statement_[paren - 1].kind == TokenKind::kIdentifier && run_ != nullptr) {
      if (const ModelSymbol* target = NodeModel(std::string(statement_[paren - 1].text))) {
        if (const ParamInfo* p = run_->program->info(target).FindParam(name)) return quantity(p->type);
      }
    }
    return std::nullopt;
  }

  void Poses() {
    if (run_ == nullptr || context_.workspace.workcell().empty()) return;
    const LoadedFile* file = context_.snapshot->FileAt(context_.workspace.workcell());
    if (file == nullptr) return;
    const auto* cell = std::get_if<ast::Workcell>(&file->ast->model);
    if (cell == nullptr) return;
    std::set<std::string> seen;
    for (const ast::WorkcellItem& item : cell->items) {
      if (const auto* pose = std::get_if<ast::PoseItem>(&item.item)) {
        if (!pose->name.name.empty() && seen.insert(pose->name.name).second) {
          Add(pose->name.name, item_kind::kConstant,
              std::string(pose->is_joint_pose ? "joint pose" : "Cartesian pose") + " of " + cell->name.name);
        }
      }
    }
    std::map<std::string, Span> states;
    AddSrdfGroupStates(*cell, file->display_path, &context_.snapshot->overlays, states);
    for (const auto& [name, span] : states) {
      if (seen.insert(name).second) Add(name, item_kind::kConstant, "SRDF group state");
    }
  }

  void NodeNames() {
    if (const auto* net = std::get_if<ast::Net>(&tree_.model)) {
      for (const ast::NetNode& node : net->nodes) {
        if (!node.name.name.empty()) Add(node.name.name, item_kind::kVariable, node.model.ToString());
      }
    }
  }

  void NodeTypes(ast::ModelKind kind) {
    if (run_ == nullptr) return;
    std::set<std::string> visible_names;
    for (const ModelSymbol* model : VisibleModels(kind)) {
      visible_names.insert(model->name);
      Add(model->name, item_kind::kClass, model->qualified_name);
    }
    for (const ModelSymbol& model : run_->symbols->models()) {
      if (model.kind != kind || visible_names.count(model.name) || Visible(model)) continue;
      Json item{{"label", model.name},
                {"kind", item_kind::kClass},
                {"detail", model.qualified_name + " (adds the import)"},
                {"additionalTextEdits", Json::array({ImportEdit(model.qualified_name)})}};
      Push(std::move(item));
    }
  }

  void ImportNames(std::uint32_t replace_from) {
    if (run_ == nullptr) return;
    const Json range = LineIndex(text_).Range(replace_from, cursor_, context_.encoding);
    std::set<std::string> packages;
    for (const ModelSymbol& model : run_->symbols->models()) {
      if (model.package == Package()) continue;
      Push({{"label", model.qualified_name},
            {"kind", item_kind::kClass},
            {"detail", ModelKeyword(model.kind)},
            {"filterText", model.qualified_name},
            {"textEdit", {{"range", range}, {"newText", model.qualified_name}}}});
      if (!model.package.empty()) packages.insert(model.package);
    }
    for (const std::string& package : packages) {
      Push({{"label", package + ".*"},
            {"kind", item_kind::kModule},
            {"detail", "package"},
            {"filterText", package + ".*"},
            {"textEdit", {{"range", range}, {"newText", package + ".*"}}}});
    }
  }

  // ---- the file's scope

  std::string Package() const { return tree_.package ? tree_.package->ToString() : std::string(); }

  bool Visible(const ModelSymbol& model) const {
    if (model.package == Package()) return true;
    for (const ast::Import& import : tree_.imports) {
      const std::string name = import.name.ToString();
      if (import.wildcard ? name == model.package : name == model.qualified_name) return true;
    }
    return false;
  }

  std::vector<const ModelSymbol*> VisibleModels(ast::ModelKind kind) const {
    std::vector<const ModelSymbol*> out;
    if (run_ == nullptr) return out;
    const ModelSymbol* self = SelfModel();
    for (const ModelSymbol& model : run_->symbols->models()) {
      if (model.kind == kind && &model != self && Visible(model)) out.push_back(&model);
    }
    return out;
  }

  // The model a name in this file means, as the checker resolves it (single import, own package,
  // wildcard imports), without reporting.
  const ModelSymbol* ResolveModel(const ast::QualifiedName& name) const {
    if (run_ == nullptr || name.parts.empty()) return nullptr;
    const std::string written = name.ToString();
    if (name.parts.size() > 1) return run_->symbols->FindModel(written);
    for (const ast::Import& import : tree_.imports) {
      if (!import.wildcard && !import.name.parts.empty() && import.name.parts.back().name == written) {
        if (const ModelSymbol* m = run_->symbols->FindModel(import.name.ToString())) return m;
      }
    }
    const std::string package = Package();
    if (const ModelSymbol* m = run_->symbols->FindModel(package.empty() ? written : package + "." + written)) return m;
    for (const ast::Import& import : tree_.imports) {
      if (!import.wildcard) continue;
      if (const ModelSymbol* m = run_->symbols->FindModel(import.name.ToString() + "." + written)) return m;
    }
    return nullptr;
  }

  // This file's model in the snapshot.
  const ModelSymbol* SelfModel() const {
    if (run_ == nullptr) return nullptr;
    const LoadedFile* file = context_.snapshot->FileAt(path_);
    if (file == nullptr) return nullptr;
    return run_->symbols->ModelOfFile(static_cast<std::size_t>(file - run_->models.files.data()));
  }

  // The model of the node `name`: from the current text, else from the snapshot's net.
  const ModelSymbol* NodeModel(const std::string& name) const {
    if (const auto* net = std::get_if<ast::Net>(&tree_.model)) {
      for (const ast::NetNode& node : net->nodes) {
        if (node.name.name != name) continue;
        if (const ModelSymbol* m = ResolveModel(node.model)) return m;
      }
    }
    const ModelSymbol* self = SelfModel();
    if (self == nullptr) return nullptr;
    const auto* net = std::get_if<ast::Net>(&self->file->model);
    if (net == nullptr) return nullptr;
    const ModelInfo& info = run_->program->info(self);
    for (std::size_t i = 0; i < net->nodes.size() && i < info.node_models.size(); ++i) {
      if (net->nodes[i].name.name == name) return info.node_models[i];
    }
    return nullptr;
  }

  // `import NAME;` on a line of its own after the imports (else after the package line).
  Json ImportEdit(const std::string& qualified) const {
    const LineIndex lines(text_);
    std::uint32_t at = 0;
    std::string new_text = "import " + qualified + ";\n";
    Span after{};
    if (!tree_.imports.empty() && tree_.imports.back().span.valid()) {
      after = tree_.imports.back().span;
    } else if (tree_.package_span.valid()) {
      after = tree_.package_span;
      new_text = "\n" + new_text;
    } else {
      new_text += "\n";
    }
    if (after.valid()) {
      const std::size_t line_end = text_.find('\n', after.end);
      if (line_end == std::string::npos) {
        at = static_cast<std::uint32_t>(text_.size());
        new_text = "\n" + new_text.substr(0, new_text.size() - 1);
      } else {
        at = static_cast<std::uint32_t>(line_end + 1);
      }
    }
    return {{"range", lines.Range(at, at, context_.encoding)}, {"newText", new_text}};
  }

  // ---- the answer

  void Add(const std::string& label, int kind, const std::string& detail, const std::string& insert = {}) {
    Json item{{"label", label}, {"kind", kind}, {"detail", detail}};
    if (!insert.empty()) item["insertText"] = insert;
    Push(std::move(item));
  }
  void Push(Json item) {
    const std::string label = item["label"].get<std::string>();
    if (labels_.insert(label).second) items_.push_back(std::move(item));
  }
  Json Result() const { return {{"isIncomplete", false}, {"items", items_}}; }

  RequestContext& context_;
  const CheckRun* run_ = nullptr;
  std::string path_;
  std::string text_;
  std::uint32_t cursor_;
  SourceManager sources_;
  FileId id_ = kNoFile, prefix_id_ = kNoFile;
  ast::ModelFile tree_;
  std::vector<Tok> tokens_;
  std::vector<Frame> frames_;
  std::vector<Tok> statement_;
  std::uint32_t word_begin_ = 0;
  Json items_ = Json::array();
  std::set<std::string> labels_;
};

}  // namespace

Json Completion(RequestContext& context, const Json& params) {
  const Json text_document = params.value("textDocument", Json::object());
  const std::string path = context.PathOf(text_document);
  std::optional<std::string> current = context.TextOf(text_document);
  if (!current) return {{"isIncomplete", false}, {"items", Json::array()}};
  std::string text = std::move(*current);
  const std::uint32_t cursor = std::min<std::uint32_t>(context.OffsetOf(params), static_cast<std::uint32_t>(text.size()));
  return Completer(context, path, text, cursor).Run();
}

void RegisterCompletion(FeatureTable& table) {
  table.requests["textDocument/completion"] = Completion;
  table.capabilities["completionProvider"] = {{"triggerCharacters", Json::array({":", "@", "(", ","})},
                                              {"resolveProvider", false}};
}

}  // namespace lr::lsp
