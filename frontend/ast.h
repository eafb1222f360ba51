#pragma once
/// The syntax tree of one model file. Every node carries the span it was parsed from; the tree
/// keeps what the user wrote (literal spellings, the order of items) so that the pretty printer
/// can print it back canonically and diagnostics can point at it.

#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "frontend/lexer.h"
#include "frontend/source.h"
#include "frontend/units.h"

namespace lr::ast {

struct Identifier {
  std::string name;
  Span span;
};

/// `a.b.C`
struct QualifiedName {
  std::vector<Identifier> parts;
  Span span;
  std::string ToString() const;
};

// ---------------------------------------------------------------------------------------------
// Expressions (docs/language.md, Expressions)

enum class UnaryOp : std::uint8_t { kNot, kNegate };
enum class BinaryOp : std::uint8_t {
  kOr, kAnd, kEqual, kNotEqual, kLess, kLessEqual, kGreater, kGreaterEqual, kAdd, kSubtract,
  kMultiply, kDivide
};
std::string_view Spelling(UnaryOp op);
std::string_view Spelling(BinaryOp op);
/// Binding strength, higher binds tighter: `||` 1, `&&` 2, comparisons 3, `+ -` 4, `* /` 5.
int Precedence(BinaryOp op);

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

struct IntLiteral { std::int64_t value = 0; std::string spelling; };
struct DoubleLiteral { double value = 0; std::string spelling; };
/// `90 deg`: `value_in_si` is in SI units; `unit` is nullptr when the unit was unknown (LR004).
struct QuantityLiteral {
  double value_in_si = 0;
  std::string number_spelling;
  std::string unit_spelling;
  const Unit* unit = nullptr;
};
struct StringLiteral { std::string value; std::string spelling; };  // spelling with quotes
struct BoolLiteral { bool value = false; };
struct PoseRef { Identifier name; };                   // `@home`
struct NameRef { Identifier name; };                   // `maxTorque`
/// `base.member` or `base.member(args)`.
struct MemberExpr {
  ExprPtr base;
  Identifier member;
  bool is_call = false;
  std::vector<ExprPtr> arguments;
};
struct UnaryExpr { UnaryOp op; ExprPtr operand; };
struct BinaryExpr { BinaryOp op; ExprPtr lhs; ExprPtr rhs; };
/// Placeholder left where a syntax error made an expression unreadable (already reported).
struct ErrorExpr {};

struct Expr {
  std::variant<IntLiteral, DoubleLiteral, QuantityLiteral, StringLiteral, BoolLiteral, PoseRef,
               NameRef, MemberExpr, UnaryExpr, BinaryExpr, ErrorExpr>
      node;
  Span span;
};

// ---------------------------------------------------------------------------------------------
// Types and shared pieces

enum class PrimitiveType : std::uint8_t { kNone, kVoid, kBoolean, kInt, kDouble, kString };
std::string_view Spelling(PrimitiveType type);

/// A written type: a primitive keyword or a (qualified) name of an interface, `Pose` or a
/// quantity type.
struct TypeRef {
  PrimitiveType primitive = PrimitiveType::kNone;
  QualifiedName name;  // when primitive == kNone
  Span span;
  std::string ToString() const;
};

/// `<<robot>>`, `<<ptp, sensor>>`
struct Stereotypes {
  std::vector<Identifier> names;
  Span span;
  bool Has(std::string_view name) const;
};

/// `Type name [= default];` in a `parameters` block.
struct ParameterDecl {
  TypeRef type;
  Identifier name;
  ExprPtr default_value;  // may be null
  Span span;
};

struct ParameterBlock {
  bool present = false;
  std::vector<ParameterDecl> parameters;
  Span span;
};

// ---------------------------------------------------------------------------------------------
// Class diagrams (docs/language.md, Class diagrams)

struct MethodParam {
  TypeRef type;
  Identifier name;
};

struct Method {
  Stereotypes stereotypes;
  TypeRef return_type;
  Identifier name;
  std::vector<MethodParam> params;
  Span span;
};

struct Interface {
  Stereotypes stereotypes;
  Identifier name;
  std::vector<QualifiedName> extends;
  bool has_body = false;  // `interface X { … }` rather than `interface X;`
  std::vector<Method> methods;
  Span span;
};

struct ClassDiagram {
  Stereotypes stereotypes;
  Identifier name;
  std::vector<Interface> interfaces;
  Span span;
  bool IsRobotApi() const { return stereotypes.Has("robot"); }
};

// ---------------------------------------------------------------------------------------------
// Actions (docs/language.md, Actions)

struct Statement {
  ExprPtr expr;
  Span span;
};

struct ExitRule {
  Identifier outcome;
  std::optional<double> likelihood;  // `(p = 0.7)`
  std::string likelihood_spelling;
  Span likelihood_span;
  ExprPtr condition;
  Span span;
};

struct EntryRule {
  ExprPtr condition;
  Span span;
};

struct Action {
  Identifier name;
  ParameterBlock parameters;
  Span execution_span;
  std::vector<Statement> execution;
  std::vector<EntryRule> entries;
  std::vector<ExitRule> exits;
  ExprPtr duration;  // may be null
  Span duration_span;
  Span span;
};

// ---------------------------------------------------------------------------------------------
// Skills, tasks, processes (docs/language.md, Skills, tasks and processes)

enum class NetKind : std::uint8_t { kSkill, kTask, kProcess };
std::string_view Spelling(NetKind kind);

struct NetNode {
  QualifiedName model;
  Identifier name;
  Span span;
};

struct TransitionSource {
  Identifier node;
  std::optional<Identifier> outcome;
  Span span;
};

struct Assignment {
  Identifier parameter;
  ExprPtr value;
  Span span;
};

struct Transition {
  bool from_start = false;
  Span start_span;
  std::vector<TransitionSource> sources;
  Identifier target;
  std::vector<Assignment> assignments;
  Span span;
};

struct Net {
  NetKind kind = NetKind::kSkill;
  Identifier name;
  ParameterBlock parameters;
  std::vector<Identifier> outcomes;
  Span outcomes_span;
  std::vector<NetNode> nodes;
  std::vector<Transition> transitions;
  Span span;
};

// ---------------------------------------------------------------------------------------------
// Workcells (docs/language.md, Workcells)

struct Vec3 {
  ExprPtr x, y, z;
  Span span;
};

struct Placement {
  Vec3 at;
  std::optional<Vec3> rpy;
};

/// A URDF link or body name: an identifier or a string literal (`"iiwa_link_ee"`).
struct LinkName {
  Identifier name;
  bool is_string = false;
};

struct RobotItem {
  Identifier name;
  StringLiteral urdf;
  Span urdf_span;
  std::optional<StringLiteral> srdf;  // `srdf "…"`: MoveIt collision filters, named states
  Span srdf_span;
  std::optional<LinkName> tip;        // `tip LINK`: the flange
  Vec3 base;
  std::optional<Vec3> rpy;
};

struct ToolItem {
  Identifier name;
  StringLiteral urdf;
  Span urdf_span;
  Identifier mount;         // link name
  bool mount_is_string = false;
  std::optional<Vec3> mount_at;   // the tool's root on the mount link (m)
  std::optional<Vec3> mount_rpy;
  Vec3 tcp;                 // in the mount link's frame
  std::optional<Vec3> rpy;
  std::vector<ExprPtr> open;  // `open (…)`: the tool's moving joints, URDF order
  Span open_span;
  bool suction = false;     // a vacuum gripper
};

enum class ShapeKind : std::uint8_t { kBox, kCylinder, kSphere, kMesh };
std::string_view Spelling(ShapeKind kind);

struct ShapeItem {
  bool movable = false;  // `object …`
  ShapeKind kind = ShapeKind::kBox;
  Identifier name;
  std::optional<Vec3> size;  // box
  ExprPtr radius;            // cylinder, sphere
  ExprPtr length;            // cylinder
  StringLiteral file;        // mesh
  Span file_span;
  ExprPtr scale;             // mesh, optional
  Placement place;
};

struct ContactItem {
  Identifier first;
  Identifier second;
};

/// `allow A with B;`: the pair never counts as colliding, in any motion.
struct AllowItem {
  LinkName first;
  LinkName second;
};

struct PoseItem {
  Identifier name;
  bool is_joint_pose = false;
  std::vector<ExprPtr> joints;  // `joints (…)`
  Span joints_span;
  std::optional<Vec3> at;       // `at (…) rpy (…)`
  std::optional<Vec3> rpy;
  std::vector<ExprPtr> near;    // `near (…)`: the IK branch, closest to these joints
  Span near_span;
};

struct BindItem {
  QualifiedName interface_name;
  Identifier device;
};

struct WorkcellItem {
  std::variant<RobotItem, ToolItem, ShapeItem, ContactItem, AllowItem, PoseItem, BindItem> item;
  Span span;
};

struct Workcell {
  Identifier name;
  std::vector<WorkcellItem> items;
  Span span;
};

// ---------------------------------------------------------------------------------------------
// Files

struct Import {
  QualifiedName name;  // without the `.*`
  bool wildcard = false;
  Span span;
};

enum class ModelKind : std::uint8_t {
  kClassDiagram, kAction, kSkill, kTask, kProcess, kWorkcell
};
std::string_view Spelling(ModelKind kind);       // "class diagram", "action", …
std::string_view FileExtension(ModelKind kind);  // ".cd", ".action", …
std::optional<ModelKind> ModelKindForExtension(std::string_view extension);

using Model = std::variant<std::monostate, ClassDiagram, Action, Net, Workcell>;

struct ModelFile {
  FileId file = kNoFile;
  std::optional<QualifiedName> package;
  Span package_span;
  std::vector<Import> imports;
  Model model;  // monostate when nothing could be parsed
  std::vector<Comment> comments;

  bool has_model() const { return !std::holds_alternative<std::monostate>(model); }
  std::optional<ModelKind> kind() const;
  const Identifier* model_name() const;
  Span model_span() const;
};

}  // namespace lr::ast
