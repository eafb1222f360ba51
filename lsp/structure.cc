// Outline, folding and semantic tokens. All three read the document's CURRENT text (the open
// buffer, else the file as the snapshot loaded it) and parse or lex it here, so that they follow
// typing without waiting for a check; on syntax errors they show what the parser recovered.
//
// Outline symbol kinds (protocol SymbolKind):
//   class diagram Module, interface Interface, method Method;
//   action Function, its exit rules EnumMember (an exit rule is an outcome);
//   skill, task and process Class, their outcomes EnumMember, nodes Variable (detail: the
//   node's model), transitions Event (named `node:outcome -> target`, `start -> target`);
//   parameters of any model Property (detail: the type);
//   workcell Module, its robot and tool Object, obstacles and objects Struct, poses Constant.
//
// Semantic token legend (SemanticTokenTypes, SemanticTokenModifiers):
//   keyword      keywords, and the workcell words inside a workcell (`robot`, `at`, …)
//   type         interfaces, quantity types, `Pose`, models named as node types; a unit in a
//                quantity literal is `type` with the modifier `unit` (its number is `number`)
//   class        the model's name where it is declared (and an imported model)
//   namespace    package names
//   parameter    parameters, at their declaration and where they are used or assigned
//   variable     nodes; the robot, tool and bodies of a workcell; taught poses (`readonly`)
//   enumMember   outcomes (declared, in transitions, exit rules)
//   method       methods, declared and called
//   property     member accesses that are no call, link names in a workcell
//   number, string, comment
//   operator     `->`, `=`, `@`, arithmetic, comparison and logical operators
//   decorator    stereotypes with their `<<` `>>`
// Modifiers: declaration, readonly, defaultLibrary (built-in types), unit.
#include "lsp/structure.h"

#include <algorithm>
#include <set>
#include <type_traits>

#include "frontend/lexer.h"
#include "frontend/parser.h"

namespace lr::lsp {
namespace {

// The current text of the document params.textDocument names; false when there is none.
bool CurrentText(const RequestContext& context, const Json& params, std::string& path, std::string& text) {
  const Json text_document = params.value("textDocument", Json::object());
  path = context.PathOf(text_document);
  std::optional<std::string> current = context.TextOf(text_document);
  if (!current) return false;
  text = std::move(*current);
  return true;
}

// One parsed copy of a text.
struct Parsed {
  SourceManager sources;
  FileId id = kNoFile;
  ast::ModelFile tree;
};

std::unique_ptr<Parsed> ParseText(const std::string& path, const std::string& text) {
  auto parsed = std::make_unique<Parsed>();
  parsed->id = parsed->sources.Add(path, text);
  DiagnosticSink sink;
  parsed->tree = Parse(parsed->sources.file(parsed->id), parsed->id, sink);
  return parsed;
}

// ---------------------------------------------------------------------------------------------
// Outline

namespace symbol_kind {
constexpr int kModule = 2, kClass = 5, kMethod = 6, kProperty = 7, kInterface = 11, kFunction = 12,
              kVariable = 13, kConstant = 14, kObject = 19, kStruct = 23, kEnumMember = 22, kEvent = 24;
}

class Outline {
 public:
  Outline(const LineIndex& lines, PositionEncoding encoding) : lines_(lines), encoding_(encoding) {}

  // A DocumentSymbol, or null when the parser left no usable span.
  Json Symbol(const std::string& name, int kind, Span range, Span selection, const std::string& detail = {}) const {
    if (!range.valid() || name.empty()) return nullptr;
    if (!selection.valid() || selection.begin < range.begin || selection.end > range.end) {
      selection = Span{range.file, range.begin, range.begin};
    }
    Json symbol{{"name", name},
                {"kind", kind},
                {"range", lines_.Range(range.begin, range.end, encoding_)},
                {"selectionRange", lines_.Range(selection.begin, selection.end, encoding_)},
                {"children", Json::array()}};
    if (!detail.empty()) symbol["detail"] = detail;
    return symbol;
  }

  static void Add(Json& parent, Json child) {
    if (!child.is_null()) parent["children"].push_back(std::move(child));
  }

  void AddParameters(Json& parent, const ast::ParameterBlock& block) const {
    if (!block.present) return;
    for (const ast::ParameterDecl& p : block.parameters) {
      Add(parent, Symbol(p.name.name, symbol_kind::kProperty, p.span, p.name.span, p.type.ToString()));
    }
  }

  Json ClassDiagram(const ast::ClassDiagram& diagram) const {
    Json model = Symbol(diagram.name.name, symbol_kind::kModule, diagram.span, diagram.name.span, "classdiagram");
    if (model.is_null()) return model;
    for (const ast::Interface& interface : diagram.interfaces) {
      std::string detail;
      for (const ast::QualifiedName& base : interface.extends) {
        detail += (detail.empty() ? "extends " : ", ") + base.ToString();
      }
      Json symbol = Symbol(interface.name.name, symbol_kind::kInterface, interface.span, interface.name.span, detail);
      if (symbol.is_null()) continue;
      for (const ast::Method& method : interface.methods) {
        std::string signature = method.return_type.ToString() + " (";
        for (std::size_t i = 0; i < method.params.size(); ++i) {
          signature += (i ? ", " : "") + method.params[i].type.ToString() + " " + method.params[i].name.name;
        }
        Add(symbol, Symbol(method.name.name, symbol_kind::kMethod, method.span, method.name.span, signature + ")"));
      }
      Add(model, std::move(symbol));
    }
    return model;
  }

  Json Action(const ast::Action& action) const {
    Json model = Symbol(action.name.name, symbol_kind::kFunction, action.span, action.name.span, "action");
    if (model.is_null()) return model;
    AddParameters(model, action.parameters);
    for (const ast::ExitRule& exit : action.exits) {
      Add(model, Symbol(exit.outcome.name, symbol_kind::kEnumMember, exit.span, exit.outcome.span, "exit"));
    }
    return model;
  }

  Json Net(const ast::Net& net) const {
    Json model = Symbol(net.name.name, symbol_kind::kClass, net.span, net.name.span, std::string(ast::Spelling(net.kind)));
    if (model.is_null()) return model;
    AddParameters(model, net.parameters);
    for (const ast::Identifier& outcome : net.outcomes) {
      Add(model, Symbol(outcome.name, symbol_kind::kEnumMember, outcome.span, outcome.span, "outcome"));
    }
    for (const ast::NetNode& node : net.nodes) {
      Add(model, Symbol(node.name.name, symbol_kind::kVariable, node.span, node.name.span, node.model.ToString()));
    }
    for (const ast::Transition& transition : net.transitions) {
      std::string name;
      Span selection = transition.start_span;
      if (transition.from_start) name = "start";
      for (const ast::TransitionSource& source : transition.sources) {
        name += (name.empty() ? "" : ", ") + source.node.name;
        if (source.outcome) name += ":" + source.outcome->name;
        if (!selection.valid()) selection = source.span;
      }
      if (name.empty() || transition.target.name.empty()) continue;
      Add(model, Symbol(name + " -> " + transition.target.name, symbol_kind::kEvent, transition.span, selection));
    }
    return model;
  }

  Json Workcell(const ast::Workcell& cell) const {
    Json model = Symbol(cell.name.name, symbol_kind::kModule, cell.span, cell.name.span, "workcell");
    if (model.is_null()) return model;
    for (const ast::WorkcellItem& item : cell.items) {
      if (const auto* robot = std::get_if<ast::RobotItem>(&item.item)) {
        Add(model, Symbol(robot->name.name, symbol_kind::kObject, item.span, robot->name.span, "robot"));
      } else if (const auto* tool = std::get_if<ast::ToolItem>(&item.item)) {
        Add(model, Symbol(tool->name.name, symbol_kind::kObject, item.span, tool->name.span, "tool"));
      } else if (const auto* shape = std::get_if<ast::ShapeItem>(&item.item)) {
        std::string detail = std::string(shape->movable ? "object " : "") + std::string(ast::Spelling(shape->kind));
        Add(model, Symbol(shape->name.name, symbol_kind::kStruct, item.span, shape->name.span, detail));
      } else if (const auto* pose = std::get_if<ast::PoseItem>(&item.item)) {
        Add(model, Symbol(pose->name.name, symbol_kind::kConstant, item.span, pose->name.span,
                          pose->is_joint_pose ? "joint pose" : "Cartesian pose"));
      }
    }
    return model;
  }

 private:
  const LineIndex& lines_;
  PositionEncoding encoding_;
};

// ---------------------------------------------------------------------------------------------
// Semantic tokens

enum TokenType : int {
  kKeyword, kType, kClass, kNamespace, kParameter, kVariable, kEnumMember, kMethod, kProperty,
  kNumber, kString, kComment, kOperator, kDecorator
};
enum TokenModifier : int { kDeclaration = 1, kReadonly = 2, kDefaultLibrary = 4, kUnit = 8 };

struct Classified {
  int type = 0;
  int modifiers = 0;
};

struct RawToken {
  std::uint32_t begin = 0, end = 0;
  int type = 0;
  int modifiers = 0;
};

// What the tree says the identifiers are, by the offset where each begins.
class Classifier {
 public:
  std::map<std::uint32_t, Classified> by_offset;

  void Mark(const ast::Identifier& id, int type, int modifiers = 0) {
    if (id.span.valid() && id.span.end > id.span.begin) by_offset[id.span.begin] = {type, modifiers};
  }
  void Qualified(const ast::QualifiedName& name, int last_type, int last_modifiers = 0) {
    for (std::size_t i = 0; i < name.parts.size(); ++i) {
      if (i + 1 < name.parts.size()) {
        Mark(name.parts[i], kNamespace);
      } else {
        Mark(name.parts[i], last_type, last_modifiers);
      }
    }
  }
  void Type(const ast::TypeRef& type) {
    if (type.primitive != ast::PrimitiveType::kNone || type.name.parts.empty()) return;
    const std::string& last = type.name.parts.back().name;
    const bool builtin = type.name.parts.size() == 1 && (last == "Pose" || FindQuantityType(last) != nullptr);
    Qualified(type.name, kType, builtin ? kDefaultLibrary : 0);
  }
  void Parameters(const ast::ParameterBlock& block) {
    for (const ast::ParameterDecl& p : block.parameters) {
      Type(p.type);
      Mark(p.name, kParameter, kDeclaration);
      Expr(p.default_value.get());
    }
  }
  void Expr(const ast::Expr* expr) {
    if (expr == nullptr) return;
    std::visit(
        [&](const auto& node) {
          using T = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<T, ast::PoseRef>) {
            Mark(node.name, kVariable, kReadonly);
          } else if constexpr (std::is_same_v<T, ast::NameRef>) {
            Mark(node.name, kParameter);
          } else if constexpr (std::is_same_v<T, ast::MemberExpr>) {
            Expr(node.base.get());
            Mark(node.member, node.is_call ? kMethod : kProperty);
            for (const ast::ExprPtr& argument : node.arguments) Expr(argument.get());
          } else if constexpr (std::is_same_v<T, ast::UnaryExpr>) {
            Expr(node.operand.get());
          } else if constexpr (std::is_same_v<T, ast::BinaryExpr>) {
            Expr(node.lhs.get());
            Expr(node.rhs.get());
          }
        },
        expr->node);
  }
  void Vec(const std::optional<ast::Vec3>& v) {
    if (!v) return;
    Expr(v->x.get());
    Expr(v->y.get());
    Expr(v->z.get());
  }
  void Vec(const ast::Vec3& v) {
    Expr(v.x.get());
    Expr(v.y.get());
    Expr(v.z.get());
  }
  void Link(const ast::LinkName& link) {
    if (!link.is_string) Mark(link.name, kProperty);
  }

  void File(const ast::ModelFile& file) {
    if (file.package) Qualified(*file.package, kNamespace);
    for (const ast::Import& import : file.imports) Qualified(import.name, import.wildcard ? kNamespace : kClass);
    if (const auto* diagram = std::get_if<ast::ClassDiagram>(&file.model)) {
      Mark(diagram->name, kClass, kDeclaration);
      for (const ast::Interface& interface : diagram->interfaces) {
        Mark(interface.name, kType, kDeclaration);
        for (const ast::QualifiedName& base : interface.extends) Qualified(base, kType);
        for (const ast::Method& method : interface.methods) {
          Type(method.return_type);
          Mark(method.name, kMethod, kDeclaration);
          for (const ast::MethodParam& param : method.params) {
            Type(param.type);
            Mark(param.name, kParameter, kDeclaration);
          }
        }
      }
    } else if (const auto* action = std::get_if<ast::Action>(&file.model)) {
      Mark(action->name, kClass, kDeclaration);
      Parameters(action->parameters);
      for (const ast::Statement& statement : action->execution) Expr(statement.expr.get());
      for (const ast::EntryRule& entry : action->entries) Expr(entry.condition.get());
      for (const ast::ExitRule& exit : action->exits) {
        Mark(exit.outcome, kEnumMember, kDeclaration);
        Expr(exit.condition.get());
      }
      Expr(action->duration.get());
    } else if (const auto* net = std::get_if<ast::Net>(&file.model)) {
      Mark(net->name, kClass, kDeclaration);
      Parameters(net->parameters);
      std::set<std::string> outcomes;
      for (const ast::Identifier& outcome : net->outcomes) {
        Mark(outcome, kEnumMember, kDeclaration);
        outcomes.insert(outcome.name);
      }
      for (const ast::NetNode& node : net->nodes) {
        Qualified(node.model, kType);
        Mark(node.name, kVariable, kDeclaration);
      }
      for (const ast::Transition& transition : net->transitions) {
        for (const ast::TransitionSource& source : transition.sources) {
          Mark(source.node, kVariable);
          if (source.outcome) Mark(*source.outcome, kEnumMember);
        }
        Mark(transition.target, outcomes.count(transition.target.name) ? kEnumMember : kVariable);
        for (const ast::Assignment& assignment : transition.assignments) {
          Mark(assignment.parameter, kParameter);
          Expr(assignment.value.get());
        }
      }
    } else if (const auto* cell = std::get_if<ast::Workcell>(&file.model)) {
      Mark(cell->name, kClass, kDeclaration);
      for (const ast::WorkcellItem& item : cell->items) WorkcellItem(item);
    }
  }

  void WorkcellItem(const ast::WorkcellItem& item) {
    if (const auto* robot = std::get_if<ast::RobotItem>(&item.item)) {
      Mark(robot->name, kVariable, kDeclaration);
      if (robot->tip) Link(*robot->tip);
      Vec(robot->base);
      Vec(robot->rpy);
    } else if (const auto* tool = std::get_if<ast::ToolItem>(&item.item)) {
      Mark(tool->name, kVariable, kDeclaration);
      if (!tool->mount_is_string) Mark(tool->mount, kProperty);
      Vec(tool->mount_at);
      Vec(tool->mount_rpy);
      Vec(tool->tcp);
      Vec(tool->rpy);
      for (const ast::ExprPtr& e : tool->open) Expr(e.get());
    } else if (const auto* shape = std::get_if<ast::ShapeItem>(&item.item)) {
      Mark(shape->name, kVariable, kDeclaration);
      Vec(shape->size);
      Expr(shape->radius.get());
      Expr(shape->length.get());
      Expr(shape->scale.get());
      Vec(shape->place.at);
      Vec(shape->place.rpy);
    } else if (const auto* contact = std::get_if<ast::ContactItem>(&item.item)) {
      Mark(contact->first, kVariable);
      Mark(contact->second, kVariable);
    } else if (const auto* allow = std::get_if<ast::AllowItem>(&item.item)) {
      Link(allow->first);
      Link(allow->second);
    } else if (const auto* pose = std::get_if<ast::PoseItem>(&item.item)) {
      Mark(pose->name, kVariable, kDeclaration | kReadonly);
      for (const ast::ExprPtr& e : pose->joints) Expr(e.get());
      Vec(pose->at);
      Vec(pose->rpy);
      for (const ast::ExprPtr& e : pose->near) Expr(e.get());
    } else if (const auto* bind = std::get_if<ast::BindItem>(&item.item)) {
      Qualified(bind->interface_name, kType);
      Mark(bind->device, kVariable);
    }
  }
};

bool IsOperator(TokenKind kind) {
  switch (kind) {
    case TokenKind::kArrow: case TokenKind::kAt: case TokenKind::kAssign: case TokenKind::kEqual:
    case TokenKind::kNotEqual: case TokenKind::kLess: case TokenKind::kLessEqual:
    case TokenKind::kGreater: case TokenKind::kGreaterEqual: case TokenKind::kPlus:
    case TokenKind::kMinus: case TokenKind::kStar: case TokenKind::kSlash: case TokenKind::kBang:
    case TokenKind::kAndAnd: case TokenKind::kOrOr:
      return true;
    default:
      return false;
  }
}

bool IsKeyword(TokenKind kind) {
  switch (kind) {
#define LR_KEYWORD_CASE(kind, spelling) case TokenKind::kind:
    LR_KEYWORDS(LR_KEYWORD_CASE)
#undef LR_KEYWORD_CASE
    return true;
    default:
      return false;
  }
}

// The tokens of `text` in offset order, classified by the lexer and the tree.
std::vector<RawToken> Classify(const Parsed& parsed) {
  const SourceFile& file = parsed.sources.file(parsed.id);
  const std::string_view text = file.text();
  Classifier classifier;
  classifier.File(parsed.tree);
  const bool in_workcell = std::holds_alternative<ast::Workcell>(parsed.tree.model);
  std::vector<RawToken> out;
  DiagnosticSink sink;
  Lexer lexer(file, parsed.id, sink);
  bool in_stereotype = false;
  for (Token token = lexer.Next(); token.kind != TokenKind::kEndOfFile; token = lexer.Next()) {
    const std::uint32_t begin = token.span.begin, end = token.span.end;
    if (end <= begin) continue;
    if (token.kind == TokenKind::kStereoOpen || token.kind == TokenKind::kStereoClose) {
      in_stereotype = token.kind == TokenKind::kStereoOpen;
      out.push_back({begin, end, kDecorator, 0});
    } else if (IsKeyword(token.kind)) {
      out.push_back({begin, end, kKeyword, 0});
    } else if (token.kind == TokenKind::kIdentifier) {
      if (in_stereotype) {
        out.push_back({begin, end, kDecorator, 0});
      } else if (const auto it = classifier.by_offset.find(begin); it != classifier.by_offset.end()) {
        out.push_back({begin, end, it->second.type, it->second.modifiers});
      } else if (in_workcell && IsWorkcellKeyword(token.text)) {
        out.push_back({begin, end, kKeyword, 0});
      }
    } else if (token.kind == TokenKind::kIntLiteral || token.kind == TokenKind::kDoubleLiteral) {
      out.push_back({begin, end, kNumber, 0});
    } else if (token.kind == TokenKind::kQuantityLiteral) {
      const auto offset_of = [&](std::string_view part) {
        return static_cast<std::uint32_t>(part.data() - text.data());
      };
      if (!token.number_text.empty() && !token.unit_text.empty()) {
        const std::uint32_t number = offset_of(token.number_text);
        const std::uint32_t unit = offset_of(token.unit_text);
        out.push_back({number, number + static_cast<std::uint32_t>(token.number_text.size()), kNumber, 0});
        out.push_back({unit, unit + static_cast<std::uint32_t>(token.unit_text.size()), kType, kUnit});
      } else {
        out.push_back({begin, end, kNumber, 0});
      }
    } else if (token.kind == TokenKind::kStringLiteral) {
      out.push_back({begin, end, kString, 0});
    } else if (IsOperator(token.kind)) {
      out.push_back({begin, end, kOperator, 0});
    }
  }
  for (const Comment& comment : lexer.comments()) {
    if (comment.span.end > comment.span.begin) out.push_back({comment.span.begin, comment.span.end, kComment, 0});
  }
  std::sort(out.begin(), out.end(), [](const RawToken& a, const RawToken& b) { return a.begin < b.begin; });
  return out;
}

// Length of `text` in the position encoding's code units.
std::uint32_t EncodedLength(std::string_view text, PositionEncoding encoding) {
  if (encoding == PositionEncoding::kUtf8) return static_cast<std::uint32_t>(text.size());
  std::uint32_t units = 0;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte & 0xC0) == 0x80) continue;  // continuation byte
    units += byte >= 0xF0 ? 2 : 1;        // outside the BMP: a surrogate pair
  }
  return units;
}

// The relative encoding of the tokens that begin in [from, to), multi-line tokens split per line.
Json EncodeTokens(const std::vector<RawToken>& tokens, std::string_view text, PositionEncoding encoding,
                  std::uint32_t from, std::uint32_t to) {
  const LineIndex lines(text);
  Json data = Json::array();
  std::uint32_t previous_line = 0, previous_start = 0;
  const auto emit = [&](std::uint32_t begin, std::uint32_t end, const RawToken& token) {
    if (end <= begin) return;
    const Json position = lines.Position(begin, encoding);
    const auto line = position["line"].get<std::uint32_t>();
    const auto start = position["character"].get<std::uint32_t>();
    data.push_back(line - previous_line);
    data.push_back(line == previous_line ? start - previous_start : start);
    data.push_back(EncodedLength(text.substr(begin, end - begin), encoding));
    data.push_back(token.type);
    data.push_back(token.modifiers);
    previous_line = line;
    previous_start = start;
  };
  for (const RawToken& token : tokens) {
    if (token.begin < from || token.begin >= to) continue;
    std::uint32_t piece = token.begin;
    for (std::uint32_t i = token.begin; i < token.end; ++i) {
      if (text[i] == '\n' || text[i] == '\r') {
        emit(piece, i, token);
        piece = i + 1;
      }
    }
    emit(piece, token.end, token);
  }
  return {{"data", data}};
}

}  // namespace

const std::vector<std::string>& SemanticTokenTypes() {
  static const std::vector<std::string> kTypes{
      "keyword", "type",     "class",  "namespace", "parameter", "variable", "enumMember",
      "method",  "property", "number", "string",    "comment",   "operator", "decorator"};
  return kTypes;
}

const std::vector<std::string>& SemanticTokenModifiers() {
  static const std::vector<std::string> kModifiers{"declaration", "readonly", "defaultLibrary", "unit"};
  return kModifiers;
}

Json DocumentSymbols(RequestContext& context, const Json& params) {
  std::string path, text;
  if (!CurrentText(context, params, path, text)) return nullptr;
  const std::unique_ptr<Parsed> parsed = ParseText(path, text);
  const LineIndex lines(text);
  const Outline outline(lines, context.encoding);
  Json model;
  const ast::ModelFile& tree = parsed->tree;
  if (const auto* diagram = std::get_if<ast::ClassDiagram>(&tree.model)) {
    model = outline.ClassDiagram(*diagram);
  } else if (const auto* action = std::get_if<ast::Action>(&tree.model)) {
    model = outline.Action(*action);
  } else if (const auto* net = std::get_if<ast::Net>(&tree.model)) {
    model = outline.Net(*net);
  } else if (const auto* cell = std::get_if<ast::Workcell>(&tree.model)) {
    model = outline.Workcell(*cell);
  }
  Json symbols = Json::array();
  if (!model.is_null()) symbols.push_back(std::move(model));
  return symbols;
}

Json FoldingRanges(RequestContext& context, const Json& params) {
  std::string path, text;
  if (!CurrentText(context, params, path, text)) return nullptr;
  const std::unique_ptr<Parsed> parsed = ParseText(path, text);
  const SourceFile& file = parsed->sources.file(parsed->id);
  const LineIndex lines(text);
  const auto line_of = [&](std::uint32_t offset) {
    return lines.Position(offset, PositionEncoding::kUtf8)["line"].get<std::uint32_t>();
  };
  Json ranges = Json::array();
  const auto add = [&](std::uint32_t first, std::uint32_t last, const char* kind) {
    if (last <= first) return;
    Json range{{"startLine", first}, {"endLine", last}};
    if (kind != nullptr) range["kind"] = kind;
    ranges.push_back(std::move(range));
  };
  // Blocks: from the line of `{` to the line of its `}`.
  DiagnosticSink sink;
  Lexer lexer(file, parsed->id, sink);
  std::vector<std::uint32_t> open;
  for (Token token = lexer.Next(); token.kind != TokenKind::kEndOfFile; token = lexer.Next()) {
    if (token.kind == TokenKind::kLeftBrace) {
      open.push_back(token.span.begin);
    } else if (token.kind == TokenKind::kRightBrace && !open.empty()) {
      add(line_of(open.back()), line_of(token.span.begin), nullptr);
      open.pop_back();
    }
  }
  // Runs of import lines.
  const std::vector<ast::Import>& imports = parsed->tree.imports;
  for (std::size_t i = 0; i < imports.size();) {
    if (!imports[i].span.valid()) {
      ++i;
      continue;
    }
    const std::uint32_t first = line_of(imports[i].span.begin);
    std::uint32_t last = line_of(imports[i].span.end);
    std::size_t j = i + 1;
    while (j < imports.size() && imports[j].span.valid() && line_of(imports[j].span.begin) <= last + 1) {
      last = line_of(imports[j].span.end);
      ++j;
    }
    add(first, last, "imports");
    i = j;
  }
  // Block comments over several lines; runs of line comments each on its own line.
  const std::vector<Comment>& comments = lexer.comments();
  for (std::size_t i = 0; i < comments.size();) {
    const Comment& comment = comments[i];
    const bool line_comment = comment.text.substr(0, 2) == "//";
    if (!line_comment) {
      add(line_of(comment.span.begin), line_of(comment.span.end > 0 ? comment.span.end - 1 : 0), "comment");
      ++i;
      continue;
    }
    const std::uint32_t first = line_of(comment.span.begin);
    std::uint32_t last = first;
    std::size_t j = i + 1;
    while (j < comments.size() && comments[j].own_line && comments[j].text.substr(0, 2) == "//" &&
           line_of(comments[j].span.begin) == last + 1) {
      last = line_of(comments[j].span.begin);
      ++j;
    }
    if (comment.own_line) add(first, last, "comment");
    i = j;
  }
  std::sort(ranges.begin(), ranges.end(), [](const Json& a, const Json& b) {
    return a["startLine"].get<std::uint32_t>() < b["startLine"].get<std::uint32_t>();
  });
  return ranges;
}

Json SemanticTokensFull(RequestContext& context, const Json& params) {
  std::string path, text;
  if (!CurrentText(context, params, path, text)) return nullptr;
  const std::unique_ptr<Parsed> parsed = ParseText(path, text);
  return EncodeTokens(Classify(*parsed), text, context.encoding, 0, static_cast<std::uint32_t>(text.size()) + 1);
}

Json SemanticTokensRange(RequestContext& context, const Json& params) {
  std::string path, text;
  if (!CurrentText(context, params, path, text)) return nullptr;
  const Json range = params.value("range", Json());
  if (!range.is_object() || !range.contains("start") || !range.contains("end")) {
    throw RequestError(error_code::kInvalidParams, "range is missing");
  }
  const LineIndex lines(text);
  const std::uint32_t from = lines.Offset(range["start"], context.encoding);
  const std::uint32_t to = lines.Offset(range["end"], context.encoding);
  const std::unique_ptr<Parsed> parsed = ParseText(path, text);
  return EncodeTokens(Classify(*parsed), text, context.encoding, from, to);
}

void RegisterStructure(FeatureTable& table) {
  table.requests["textDocument/documentSymbol"] = DocumentSymbols;
  table.requests["textDocument/foldingRange"] = FoldingRanges;
  table.requests["textDocument/semanticTokens/full"] = SemanticTokensFull;
  table.requests["textDocument/semanticTokens/range"] = SemanticTokensRange;
  table.capabilities["documentSymbolProvider"] = true;
  table.capabilities["foldingRangeProvider"] = true;
  table.capabilities["semanticTokensProvider"] = {
      {"legend", {{"tokenTypes", SemanticTokenTypes()}, {"tokenModifiers", SemanticTokenModifiers()}}},
      {"full", true},
      {"range", true}};
}

}  // namespace lr::lsp
