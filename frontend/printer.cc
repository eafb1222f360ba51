#include "frontend/printer.h"

#include <type_traits>

namespace lr {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

// Precedence of an expression for parenthesisation; primaries bind tightest.
int ExprPrecedence(const ast::Expr& expr) {
  if (const auto* binary = std::get_if<ast::BinaryExpr>(&expr.node)) {
    return ast::Precedence(binary->op);
  }
  if (std::holds_alternative<ast::UnaryExpr>(expr.node)) return 6;
  return 7;
}

void AppendExpr(std::string& out, const ast::Expr& expr);

void AppendOperand(std::string& out, const ast::Expr& operand, int min_precedence) {
  const bool parens = ExprPrecedence(operand) < min_precedence;
  if (parens) out += '(';
  AppendExpr(out, operand);
  if (parens) out += ')';
}

void AppendExpr(std::string& out, const ast::Expr& expr) {
  std::visit(Overloaded{
                 [&](const ast::IntLiteral& e) { out += e.spelling; },
                 [&](const ast::DoubleLiteral& e) { out += e.spelling; },
                 [&](const ast::QuantityLiteral& e) {
                   out += e.number_spelling;
                   out += ' ';
                   out += e.unit_spelling;
                 },
                 [&](const ast::StringLiteral& e) { out += e.spelling; },
                 [&](const ast::BoolLiteral& e) { out += e.value ? "true" : "false"; },
                 [&](const ast::PoseRef& e) { out += "@" + e.name.name; },
                 [&](const ast::NameRef& e) { out += e.name.name; },
                 [&](const ast::MemberExpr& e) {
                   AppendOperand(out, *e.base, 7);
                   out += '.';
                   out += e.member.name;
                   if (e.is_call) {
                     out += '(';
                     for (std::size_t i = 0; i < e.arguments.size(); ++i) {
                       if (i > 0) out += ", ";
                       AppendExpr(out, *e.arguments[i]);
                     }
                     out += ')';
                   }
                 },
                 [&](const ast::UnaryExpr& e) {
                   out += ast::Spelling(e.op);
                   AppendOperand(out, *e.operand, 6);
                 },
                 [&](const ast::BinaryExpr& e) {
                   const int precedence = ast::Precedence(e.op);
                   // Left-associative: an equal-precedence right operand needs parentheses;
                   // comparisons do not chain, so both sides need them.
                   AppendOperand(out, *e.lhs, precedence == 3 ? 4 : precedence);
                   out += ' ';
                   out += ast::Spelling(e.op);
                   out += ' ';
                   AppendOperand(out, *e.rhs, precedence + 1);
                 },
                 [&](const ast::ErrorExpr&) { out += "<error>"; },
             },
             expr.node);
}

class Printer {
 public:
  Printer(const ast::ModelFile& file, const SourceFile& source)
      : file_(file), text_(source.text()) {}

  std::string Run() {
    if (file_.package) {
      Begin(file_.package_span);
      out_ += "package " + file_.package->ToString() + ";";
      End(file_.package_span);
    }
    for (const ast::Import& import : file_.imports) {
      Begin(import.span);
      out_ += "import " + import.name.ToString() + (import.wildcard ? ".*" : "") + ";";
      End(import.span);
    }
    if (file_.package || !file_.imports.empty()) force_blank_ = true;
    std::visit(Overloaded{[](const std::monostate&) {}, [&](const auto& m) { Model(m); }},
               file_.model);
    FlushComments(static_cast<std::uint32_t>(text_.size()));
    if (!out_.empty() && out_.back() != '\n') out_ += '\n';
    return std::move(out_);
  }

 private:
  // --- layout machinery -----------------------------------------------------------------------

  bool BlankLineBetween(std::uint32_t from, std::uint32_t to) const {
    int newlines = 0;
    for (std::uint32_t i = from; i < to && i < text_.size(); ++i) {
      if (text_[i] == '\n' && ++newlines >= 2) return true;
    }
    return false;
  }

  void StartLine(std::uint32_t source_offset) {
    if (!out_.empty() && out_.back() != '\n') out_ += '\n';
    if (!out_.empty() && !at_block_start_ &&
        (force_blank_ || BlankLineBetween(last_end_, source_offset))) {
      out_ += '\n';
    }
    force_blank_ = false;
    at_block_start_ = false;
    out_.append(static_cast<std::size_t>(indent_) * 2, ' ');
  }

  void EmitComment(const Comment& comment) {
    StartLine(comment.span.begin);
    std::string_view text = comment.text;
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
    out_ += text;
    last_end_ = comment.span.end;
  }

  void FlushComments(std::uint32_t before) {
    while (next_comment_ < file_.comments.size() &&
           file_.comments[next_comment_].span.begin < before) {
      EmitComment(file_.comments[next_comment_++]);
    }
  }

  // Starts an item that begins at `span.begin` in the source.
  void Begin(Span span) {
    FlushComments(span.begin);
    StartLine(span.begin);
    last_end_ = span.begin;
  }

  // Ends an item. Comments inside it and comments after it on the same source line are kept
  // with it: the first at the end of its printed line, any further ones on their own lines
  // right after it (so that a re-print finds them in the same place).
  void End(Span span) {
    std::vector<std::string_view> kept;
    auto trimmed = [](std::string_view text) {
      while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
      return text;
    };
    while (next_comment_ < file_.comments.size() &&
           file_.comments[next_comment_].span.begin < span.end) {
      kept.push_back(trimmed(file_.comments[next_comment_++].text));
    }
    std::uint32_t end = span.end;
    while (next_comment_ < file_.comments.size()) {
      const Comment& comment = file_.comments[next_comment_];
      if (comment.own_line) break;
      bool same_line = true;
      for (std::uint32_t i = end; i < comment.span.begin; ++i) {
        if (text_[i] == '\n') same_line = false;
      }
      if (!same_line) break;
      kept.push_back(trimmed(comment.text));
      end = comment.span.end;
      ++next_comment_;
    }
    for (std::size_t k = 0; k < kept.size(); ++k) {
      if (k == 0) {
        out_ += "  ";
      } else {
        out_ += '\n';
        out_.append(static_cast<std::size_t>(indent_) * 2, ' ');
      }
      out_ += kept[k];
    }
    last_end_ = end;
  }

  void OpenBlock(std::string_view header, Span span) {
    Begin(span);
    out_ += header;
    out_ += " {";
    // Comments on the header line stay there.
    last_end_ = span.begin;
    ++indent_;
    at_block_start_ = true;
  }

  void CloseBlock(Span span) {
    const std::uint32_t close = span.end > 0 ? span.end - 1 : 0;
    FlushComments(close);
    --indent_;
    if (!out_.empty() && out_.back() != '\n') out_ += '\n';
    at_block_start_ = false;
    out_.append(static_cast<std::size_t>(indent_) * 2, ' ');
    out_ += '}';
    last_end_ = span.end;
    End(Span{span.file, span.end, span.end});
  }

  std::string Expr(const ast::ExprPtr& expr) const {
    std::string out;
    if (expr) AppendExpr(out, *expr);
    return out;
  }

  static std::string Stereo(const ast::Stereotypes& stereotypes) {
    if (stereotypes.names.empty()) return "";
    std::string out = "<<";
    for (std::size_t i = 0; i < stereotypes.names.size(); ++i) {
      if (i > 0) out += ", ";
      out += stereotypes.names[i].name;
    }
    return out + ">> ";
  }

  std::string Vec(const ast::Vec3& v) const {
    return "(" + Expr(v.x) + ", " + Expr(v.y) + ", " + Expr(v.z) + ")";
  }

  std::string Tuple(const std::vector<ast::ExprPtr>& values) const {
    std::string out = "(";
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (k > 0) out += ", ";
      out += Expr(values[k]);
    }
    return out + ")";
  }

  static std::string Link(const ast::LinkName& link) {
    return link.is_string ? "\"" + link.name.name + "\"" : link.name.name;
  }

  void Parameters(const ast::ParameterBlock& block) {
    if (!block.present) return;
    OpenBlock("parameters", block.span);
    for (const ast::ParameterDecl& p : block.parameters) {
      Begin(p.span);
      out_ += p.type.ToString() + " " + p.name.name;
      if (p.default_value) out_ += " = " + Expr(p.default_value);
      out_ += ';';
      End(p.span);
    }
    CloseBlock(block.span);
  }

  // --- the models -----------------------------------------------------------------------------

  void Model(const ast::ClassDiagram& cd) {
    OpenBlock(Stereo(cd.stereotypes) + "classdiagram " + cd.name.name, cd.span);
    for (const ast::Interface& i : cd.interfaces) {
      std::string header = Stereo(i.stereotypes) + "interface " + i.name.name;
      for (std::size_t k = 0; k < i.extends.size(); ++k) {
        header += (k == 0 ? " extends " : ", ") + i.extends[k].ToString();
      }
      if (!i.has_body) {
        Begin(i.span);
        out_ += header + ";";
        End(i.span);
        continue;
      }
      OpenBlock(header, i.span);
      for (const ast::Method& m : i.methods) {
        Begin(m.span);
        out_ += Stereo(m.stereotypes) + m.return_type.ToString() + " " + m.name.name + "(";
        for (std::size_t k = 0; k < m.params.size(); ++k) {
          if (k > 0) out_ += ", ";
          out_ += m.params[k].type.ToString() + " " + m.params[k].name.name;
        }
        out_ += ");";
        End(m.span);
      }
      CloseBlock(i.span);
    }
    CloseBlock(cd.span);
  }

  void Model(const ast::Action& a) {
    OpenBlock("action " + a.name.name, a.span);
    Parameters(a.parameters);
    OpenBlock("execution", a.execution_span);
    for (const ast::Statement& s : a.execution) {
      Begin(s.span);
      out_ += Expr(s.expr) + ";";
      End(s.span);
    }
    CloseBlock(a.execution_span);
    for (const ast::EntryRule& e : a.entries) {
      Begin(e.span);
      out_ += "entry: " + Expr(e.condition) + ";";
      End(e.span);
    }
    for (const ast::ExitRule& e : a.exits) {
      Begin(e.span);
      out_ += "exit " + e.outcome.name;
      if (e.likelihood) out_ += " (p = " + e.likelihood_spelling + ")";
      out_ += ": " + Expr(e.condition) + ";";
      End(e.span);
    }
    if (a.duration) {
      Begin(a.duration_span);
      out_ += "duration " + Expr(a.duration) + ";";
      End(a.duration_span);
    }
    CloseBlock(a.span);
  }

  void Model(const ast::Net& n) {
    OpenBlock(std::string(Spelling(n.kind)) + " " + n.name.name, n.span);
    Parameters(n.parameters);
    if (!n.outcomes.empty()) {
      Begin(n.outcomes_span);
      out_ += "outcomes ";
      for (std::size_t k = 0; k < n.outcomes.size(); ++k) {
        if (k > 0) out_ += ", ";
        out_ += n.outcomes[k].name;
      }
      out_ += ";";
      End(n.outcomes_span);
      force_blank_ = true;
    }
    for (const ast::NetNode& node : n.nodes) {
      Begin(node.span);
      out_ += node.model.ToString() + " " + node.name.name + ";";
      End(node.span);
    }
    if (!n.nodes.empty()) force_blank_ = true;
    for (const ast::Transition& t : n.transitions) {
      Begin(t.span);
      if (t.from_start) {
        out_ += "start";
      } else {
        for (std::size_t k = 0; k < t.sources.size(); ++k) {
          if (k > 0) out_ += ", ";
          out_ += t.sources[k].node.name;
          if (t.sources[k].outcome) out_ += ":" + t.sources[k].outcome->name;
        }
      }
      out_ += " -> " + t.target.name;
      if (!t.assignments.empty()) {
        out_ += " (";
        for (std::size_t k = 0; k < t.assignments.size(); ++k) {
          if (k > 0) out_ += ", ";
          out_ += t.assignments[k].parameter.name + " = " + Expr(t.assignments[k].value);
        }
        out_ += ")";
      }
      out_ += ";";
      End(t.span);
    }
    force_blank_ = false;
    CloseBlock(n.span);
  }

  void Model(const ast::Workcell& w) {
    OpenBlock("workcell " + w.name.name, w.span);
    for (const ast::WorkcellItem& item : w.items) {
      Begin(item.span);
      std::visit(
          Overloaded{
              [&](const ast::RobotItem& r) {
                out_ += "robot " + r.name.name + " urdf " + r.urdf.spelling;
                if (r.srdf) out_ += " srdf " + r.srdf->spelling;
                if (r.tip) out_ += " tip " + Link(*r.tip);
                out_ += " base " + Vec(r.base);
                if (r.rpy) out_ += " rpy " + Vec(*r.rpy);
              },
              [&](const ast::ToolItem& t) {
                out_ += "tool " + t.name.name + " urdf " + t.urdf.spelling + " mount " +
                        Link(ast::LinkName{t.mount, t.mount_is_string});
                if (t.mount_at) out_ += " at " + Vec(*t.mount_at);
                if (t.mount_rpy) out_ += " rpy " + Vec(*t.mount_rpy);
                out_ += " tcp " + Vec(t.tcp);
                if (t.rpy) out_ += " rpy " + Vec(*t.rpy);
                if (!t.open.empty()) out_ += " open " + Tuple(t.open);
                if (t.suction) out_ += " suction";
              },
              [&](const ast::ShapeItem& s) {
                if (s.movable) out_ += "object ";
                out_ += std::string(Spelling(s.kind)) + " " + s.name.name;
                switch (s.kind) {
                  case ast::ShapeKind::kBox: out_ += " size " + Vec(*s.size); break;
                  case ast::ShapeKind::kCylinder:
                    out_ += " radius " + Expr(s.radius) + " length " + Expr(s.length);
                    break;
                  case ast::ShapeKind::kSphere: out_ += " radius " + Expr(s.radius); break;
                  case ast::ShapeKind::kMesh:
                    out_ += " file " + s.file.spelling;
                    if (s.scale) out_ += " scale " + Expr(s.scale);
                    break;
                }
                out_ += " at " + Vec(s.place.at);
                if (s.place.rpy) out_ += " rpy " + Vec(*s.place.rpy);
              },
              [&](const ast::ContactItem& c) {
                out_ += "contact " + c.first.name + " with " + c.second.name;
              },
              [&](const ast::AllowItem& a) {
                out_ += "allow " + Link(a.first) + " with " + Link(a.second);
              },
              [&](const ast::PoseItem& p) {
                out_ += "pose " + p.name.name;
                if (p.is_joint_pose) {
                  out_ += " joints " + Tuple(p.joints);
                } else {
                  out_ += " at " + Vec(*p.at) + " rpy " + Vec(*p.rpy);
                  if (!p.near.empty()) out_ += " near " + Tuple(p.near);
                }
              },
              [&](const ast::BindItem& b) {
                out_ += "bind " + b.interface_name.ToString() + " -> " + b.device.name;
              },
          },
          item.item);
      out_ += ";";
      End(item.span);
    }
    CloseBlock(w.span);
  }

  const ast::ModelFile& file_;
  std::string_view text_;
  std::string out_;
  int indent_ = 0;
  std::size_t next_comment_ = 0;
  std::uint32_t last_end_ = 0;
  bool at_block_start_ = false;
  bool force_blank_ = false;
};

}  // namespace

std::string PrintExpr(const ast::Expr& expr) {
  std::string out;
  AppendExpr(out, expr);
  return out;
}

std::string PrintModelFile(const ast::ModelFile& file, const SourceFile& source) {
  return Printer(file, source).Run();
}

}  // namespace lr
