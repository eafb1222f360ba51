#include "frontend/ast_dump.h"

#include <type_traits>

namespace lr {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

class Dumper {
 public:
  std::string out;

  void Line(int indent, const std::string& text) {
    out.append(static_cast<std::size_t>(indent) * 2, ' ');
    out += text;
    out += '\n';
  }

  static std::string Expr(const ast::Expr* expr) { return expr ? DumpExpr(*expr) : "-"; }

  static std::string Type(const ast::TypeRef& type) { return type.ToString(); }

  static std::string Stereo(const ast::Stereotypes& s) {
    std::string result;
    for (const auto& name : s.names) result += "<<" + name.name + ">>";
    return result;
  }

  static std::string Vec(const ast::Vec3& v) {
    return "(" + Expr(v.x.get()) + " " + Expr(v.y.get()) + " " + Expr(v.z.get()) + ")";
  }

  static std::string OptVec(const std::optional<ast::Vec3>& v) { return v ? Vec(*v) : "-"; }

  // `label v1 v2 …`, or nothing for no values.
  static std::string Values(const std::string& label, const std::vector<ast::ExprPtr>& values) {
    if (values.empty()) return "";
    std::string out = label;
    for (const auto& value : values) out += " " + Expr(value.get());
    return out;
  }

  void Parameters(int indent, const ast::ParameterBlock& block) {
    if (!block.present) return;
    Line(indent, "parameters");
    for (const auto& p : block.parameters) {
      Line(indent + 1, "param " + Type(p.type) + " " + p.name.name + " = " +
                           Expr(p.default_value.get()));
    }
  }

  void Model(const ast::ClassDiagram& cd) {
    Line(0, "classdiagram " + Stereo(cd.stereotypes) + " " + cd.name.name);
    for (const auto& i : cd.interfaces) {
      std::string extends;
      for (const auto& e : i.extends) extends += " " + e.ToString();
      Line(1, "interface " + Stereo(i.stereotypes) + " " + i.name.name + " extends" + extends +
                  (i.has_body ? " {}" : " ;"));
      for (const auto& m : i.methods) {
        std::string params;
        for (const auto& p : m.params) params += " " + Type(p.type) + " " + p.name.name;
        Line(2, "method " + Stereo(m.stereotypes) + " " + Type(m.return_type) + " " +
                    m.name.name + " (" + params + ")");
      }
    }
  }

  void Model(const ast::Action& a) {
    Line(0, "action " + a.name.name);
    Parameters(1, a.parameters);
    for (const auto& s : a.execution) Line(1, "execute " + Expr(s.expr.get()));
    for (const auto& e : a.entries) Line(1, "entry " + Expr(e.condition.get()));
    for (const auto& e : a.exits) {
      Line(1, "exit " + e.outcome.name + " p=" + (e.likelihood ? e.likelihood_spelling : "-") +
                  " " + Expr(e.condition.get()));
    }
    if (a.duration) Line(1, "duration " + Expr(a.duration.get()));
  }

  void Model(const ast::Net& n) {
    Line(0, std::string(Spelling(n.kind)) + " " + n.name.name);
    Parameters(1, n.parameters);
    std::string outcomes;
    for (const auto& o : n.outcomes) outcomes += " " + o.name;
    Line(1, "outcomes" + outcomes);
    for (const auto& node : n.nodes) Line(1, "node " + node.model.ToString() + " " + node.name.name);
    for (const auto& t : n.transitions) {
      std::string sources;
      if (t.from_start) sources = " start";
      for (const auto& s : t.sources) {
        sources += " " + s.node.name + (s.outcome ? ":" + s.outcome->name : "");
      }
      std::string assigns;
      for (const auto& a : t.assignments) {
        assigns += " " + a.parameter.name + "=" + Expr(a.value.get());
      }
      Line(1, "transition" + sources + " -> " + t.target.name + " (" + assigns + ")");
    }
  }

  void Model(const ast::Workcell& w) {
    Line(0, "workcell " + w.name.name);
    for (const auto& item : w.items) {
      std::visit(
          Overloaded{
              [&](const ast::RobotItem& r) {
                Line(1, "robot " + r.name.name + " " + r.urdf.spelling +
                            (r.srdf ? " srdf=" + r.srdf->spelling : "") +
                            (r.tip ? " tip=" + r.tip->name.name : "") + " " + Vec(r.base) + " " +
                            OptVec(r.rpy));
              },
              [&](const ast::ToolItem& t) {
                Line(1, "tool " + t.name.name + " " + t.urdf.spelling + " " + t.mount.name +
                            (t.mount_is_string ? "(s) " : " ") +
                            (t.mount_at || t.mount_rpy
                                 ? "mount_at=" + OptVec(t.mount_at) + " " + OptVec(t.mount_rpy) + " "
                                 : "") +
                            Vec(t.tcp) + " " + OptVec(t.rpy) + Values(" open", t.open) +
                            (t.suction ? " suction" : ""));
              },
              [&](const ast::ShapeItem& s) {
                Line(1, std::string(s.movable ? "object " : "") + std::string(Spelling(s.kind)) +
                            " " + s.name.name + " size=" + OptVec(s.size) +
                            " radius=" + Expr(s.radius.get()) +
                            " length=" + Expr(s.length.get()) + " file=" + s.file.spelling +
                            " scale=" + Expr(s.scale.get()) + " at " + Vec(s.place.at) +
                            " " + OptVec(s.place.rpy));
              },
              [&](const ast::ContactItem& c) {
                Line(1, "contact " + c.first.name + " " + c.second.name);
              },
              [&](const ast::AllowItem& a) {
                Line(1, "allow " + a.first.name.name + " " + a.second.name.name);
              },
              [&](const ast::PoseItem& p) {
                Line(1, "pose " + p.name.name + (p.is_joint_pose ? Values(" joints", p.joints) : "") +
                            " at " + OptVec(p.at) + " " + OptVec(p.rpy) + Values(" near", p.near));
              },
              [&](const ast::BindItem& b) {
                Line(1, "bind " + b.interface_name.ToString() + " " + b.device.name);
              },
          },
          item.item);
    }
  }
};

}  // namespace

std::string DumpExpr(const ast::Expr& expr) {
  return std::visit(
      Overloaded{
          [](const ast::IntLiteral& e) { return "int:" + e.spelling; },
          [](const ast::DoubleLiteral& e) { return "double:" + e.spelling; },
          [](const ast::QuantityLiteral& e) {
            return "qty:" + e.number_spelling + "_" + e.unit_spelling;
          },
          [](const ast::StringLiteral& e) { return "str:" + e.spelling; },
          [](const ast::BoolLiteral& e) { return std::string(e.value ? "true" : "false"); },
          [](const ast::PoseRef& e) { return "@" + e.name.name; },
          [](const ast::NameRef& e) { return e.name.name; },
          [](const ast::MemberExpr& e) {
            std::string result = "(. " + DumpExpr(*e.base) + " " + e.member.name;
            if (e.is_call) {
              result += " (";
              for (const auto& a : e.arguments) result += " " + DumpExpr(*a);
              result += ")";
            }
            return result + ")";
          },
          [](const ast::UnaryExpr& e) {
            return "(" + std::string(Spelling(e.op)) + " " + DumpExpr(*e.operand) + ")";
          },
          [](const ast::BinaryExpr& e) {
            return "(" + std::string(Spelling(e.op)) + " " + DumpExpr(*e.lhs) + " " +
                   DumpExpr(*e.rhs) + ")";
          },
          [](const ast::ErrorExpr&) { return std::string("<error>"); },
      },
      expr.node);
}

std::string DumpAst(const ast::ModelFile& file) {
  Dumper d;
  d.Line(0, "package " + (file.package ? file.package->ToString() : std::string("-")));
  for (const auto& import : file.imports) {
    d.Line(0, "import " + import.name.ToString() + (import.wildcard ? ".*" : ""));
  }
  std::visit(Overloaded{[](const std::monostate&) {}, [&](const auto& model) { d.Model(model); }},
             file.model);
  for (const auto& comment : file.comments) {
    std::string_view text = comment.text;
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
    d.Line(0, "comment " + std::string(text));
  }
  return d.out;
}

}  // namespace lr
