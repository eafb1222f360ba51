// Workcells (docs/language.md, Workcells). The workcell words (`robot`, `box`, `at`, …) are reserved only
// here, so they are lexed as identifiers and recognised by their text.
#include "frontend/internal/parser_impl.h"

namespace lr::internal {

std::optional<ast::Vec3> Parser::ParseVec3(std::string_view context) {
  const std::uint32_t begin = current_.span.begin;
  if (!Expect(TokenKind::kLeftParen, context)) return std::nullopt;
  ast::Vec3 vec;
  vec.x = ParseExpression();
  if (panic_ || !Expect(TokenKind::kComma, "between coordinates")) return std::nullopt;
  vec.y = ParseExpression();
  if (panic_ || !Expect(TokenKind::kComma, "between coordinates")) return std::nullopt;
  vec.z = ParseExpression();
  if (panic_ || !Expect(TokenKind::kRightParen, "after three coordinates")) return std::nullopt;
  vec.span = SpanFrom(begin);
  return vec;
}

std::optional<ast::LinkName> Parser::ParseLinkName(std::string_view context) {
  if (At(TokenKind::kStringLiteral)) {
    const Span span = current_.span;
    ast::StringLiteral link = ParseStringLiteral();
    return ast::LinkName{ast::Identifier{link.value, span}, true};
  }
  auto link = ParseIdentifier(context);
  if (!link) return std::nullopt;
  return ast::LinkName{std::move(*link), false};
}

bool Parser::ParseTuple(std::string_view context, std::vector<ast::ExprPtr>& values, Span& span) {
  const std::uint32_t begin = current_.span.begin;
  if (!Expect(TokenKind::kLeftParen, context)) return false;
  do {
    values.push_back(ParseExpression());
    if (panic_) return false;
  } while (Accept(TokenKind::kComma));
  if (!Expect(TokenKind::kRightParen, "to close the values")) return false;
  span = SpanFrom(begin);
  return true;
}

std::optional<ast::Placement> Parser::ParsePlacement(std::string_view context) {
  if (!ExpectWord("at", context)) return std::nullopt;
  ast::Placement place;
  auto at = ParseVec3("after `at`");
  if (!at) return std::nullopt;
  place.at = std::move(*at);
  if (AtWord("rpy")) {
    Advance();
    auto rpy = ParseVec3("after `rpy`");
    if (!rpy) return std::nullopt;
    place.rpy = std::move(*rpy);
  }
  return place;
}

std::optional<ast::ShapeItem> Parser::ParseShape(bool movable) {
  ast::ShapeItem shape;
  shape.movable = movable;
  const std::string_view word = current_.text;
  if (word == "box") shape.kind = ast::ShapeKind::kBox;
  else if (word == "cylinder") shape.kind = ast::ShapeKind::kCylinder;
  else if (word == "sphere") shape.kind = ast::ShapeKind::kSphere;
  else if (word == "mesh") shape.kind = ast::ShapeKind::kMesh;
  else {
    ErrorExpected("`box`, `cylinder`, `sphere` or `mesh`");
    return std::nullopt;
  }
  Advance();
  if (At(TokenKind::kIdentifier) && IsWorkcellKeyword(current_.text)) {
    ErrorExpected("a name", "for the shape (workcell words are reserved here)");
    return std::nullopt;
  }
  auto name = ParseIdentifier("as the shape name");
  if (!name) return std::nullopt;
  shape.name = std::move(*name);
  switch (shape.kind) {
    case ast::ShapeKind::kBox: {
      if (!ExpectWord("size", "after the box name")) return std::nullopt;
      auto size = ParseVec3("after `size`");
      if (!size) return std::nullopt;
      shape.size = std::move(*size);
      break;
    }
    case ast::ShapeKind::kCylinder:
      if (!ExpectWord("radius", "after the cylinder name")) return std::nullopt;
      shape.radius = ParseExpression();
      if (panic_ || !ExpectWord("length", "after the radius")) return std::nullopt;
      shape.length = ParseExpression();
      if (panic_) return std::nullopt;
      break;
    case ast::ShapeKind::kSphere:
      if (!ExpectWord("radius", "after the sphere name")) return std::nullopt;
      shape.radius = ParseExpression();
      if (panic_) return std::nullopt;
      break;
    case ast::ShapeKind::kMesh:
      if (!ExpectWord("file", "after the mesh name")) return std::nullopt;
      shape.file_span = current_.span;
      shape.file = ParseStringLiteral();
      if (panic_) return std::nullopt;
      if (AtWord("scale")) {
        Advance();
        shape.scale = ParseExpression();
        if (panic_) return std::nullopt;
      }
      break;
  }
  auto place = ParsePlacement("to place the shape");
  if (!place) return std::nullopt;
  shape.place = std::move(*place);
  return shape;
}

ast::Workcell Parser::ParseWorkcell() {
  ast::Workcell cell;
  const std::uint32_t begin = current_.span.begin;
  Advance();  // `workcell`
  if (auto name = ParseIdentifier("as the workcell name")) cell.name = std::move(*name);
  ParseBlock("workcell `" + cell.name.name + "`", BlockKind::kModel,
             [&]() { return ParseWorkcellItem(cell); });
  cell.span = SpanFrom(begin);
  return cell;
}

bool Parser::ParseWorkcellItem(ast::Workcell& cell) {
  const std::uint32_t begin = current_.span.begin;
  auto name_after = [&](std::string_view what) -> std::optional<ast::Identifier> {
    if (At(TokenKind::kIdentifier) && IsWorkcellKeyword(current_.text)) {
      ErrorExpected("a name", std::string("for the ") + std::string(what) +
                                  " (workcell words are reserved here)");
      return std::nullopt;
    }
    return ParseIdentifier(std::string("as the ") + std::string(what) + " name");
  };
  ast::WorkcellItem item;
  if (AtWord("robot")) {
    Advance();
    ast::RobotItem robot;
    auto name = name_after("robot");
    if (!name) return false;
    robot.name = std::move(*name);
    if (!ExpectWord("urdf", "after the robot name")) return false;
    robot.urdf_span = current_.span;
    robot.urdf = ParseStringLiteral();
    if (panic_) return false;
    if (AtWord("srdf")) {
      Advance();
      robot.srdf_span = current_.span;
      robot.srdf = ParseStringLiteral();
      if (panic_) return false;
    }
    if (AtWord("tip")) {
      Advance();
      auto tip = ParseLinkName("as the flange link after `tip`");
      if (!tip) return false;
      robot.tip = std::move(*tip);
    }
    if (!ExpectWord("base", "after the URDF file")) return false;
    auto base = ParseVec3("after `base`");
    if (!base) return false;
    robot.base = std::move(*base);
    if (AtWord("rpy")) {
      Advance();
      auto rpy = ParseVec3("after `rpy`");
      if (!rpy) return false;
      robot.rpy = std::move(*rpy);
    }
    item.item = std::move(robot);
  } else if (AtWord("tool")) {
    Advance();
    ast::ToolItem tool;
    auto name = name_after("tool");
    if (!name) return false;
    tool.name = std::move(*name);
    if (!ExpectWord("urdf", "after the tool name")) return false;
    tool.urdf_span = current_.span;
    tool.urdf = ParseStringLiteral();
    if (panic_ || !ExpectWord("mount", "after the URDF file")) return false;
    auto mount = ParseLinkName("as the link the tool is mounted on");
    if (!mount) return false;
    tool.mount = std::move(mount->name);
    tool.mount_is_string = mount->is_string;
    if (AtWord("at")) {
      Advance();
      auto at = ParseVec3("after `at`");
      if (!at) return false;
      tool.mount_at = std::move(*at);
    }
    if (AtWord("rpy")) {
      Advance();
      auto rpy = ParseVec3("after `rpy`");
      if (!rpy) return false;
      tool.mount_rpy = std::move(*rpy);
    }
    if (!ExpectWord("tcp", "after the mount link")) return false;
    auto tcp = ParseVec3("after `tcp`");
    if (!tcp) return false;
    tool.tcp = std::move(*tcp);
    if (AtWord("rpy")) {
      Advance();
      auto rpy = ParseVec3("after `rpy`");
      if (!rpy) return false;
      tool.rpy = std::move(*rpy);
    }
    if (AtWord("open")) {
      Advance();
      if (!ParseTuple("after `open`", tool.open, tool.open_span)) return false;
    }
    if (AtWord("suction")) {
      Advance();
      tool.suction = true;
    }
    item.item = std::move(tool);
  } else if (AtWord("box") || AtWord("cylinder") || AtWord("sphere") || AtWord("mesh")) {
    auto shape = ParseShape(false);
    if (!shape) return false;
    item.item = std::move(*shape);
  } else if (AtWord("object")) {
    Advance();
    auto shape = ParseShape(true);
    if (!shape) return false;
    item.item = std::move(*shape);
  } else if (AtWord("contact")) {
    Advance();
    ast::ContactItem contact;
    auto first = ParseIdentifier("after `contact`");
    if (!first) return false;
    contact.first = std::move(*first);
    if (!ExpectWord("with", "between the two bodies")) return false;
    auto second = ParseIdentifier("after `with`");
    if (!second) return false;
    contact.second = std::move(*second);
    item.item = std::move(contact);
  } else if (AtWord("allow")) {
    Advance();
    ast::AllowItem allow;
    auto first = ParseLinkName("after `allow`");
    if (!first) return false;
    allow.first = std::move(*first);
    if (!ExpectWord("with", "between the two bodies")) return false;
    auto second = ParseLinkName("after `with`");
    if (!second) return false;
    allow.second = std::move(*second);
    item.item = std::move(allow);
  } else if (AtWord("pose")) {
    Advance();
    ast::PoseItem pose;
    auto name = name_after("pose");
    if (!name) return false;
    pose.name = std::move(*name);
    if (AtWord("joints")) {
      Advance();
      pose.is_joint_pose = true;
      if (!ParseTuple("after `joints`", pose.joints, pose.joints_span)) return false;
    } else if (AtWord("at")) {
      Advance();
      auto at = ParseVec3("after `at`");
      if (!at) return false;
      pose.at = std::move(*at);
      if (!ExpectWord("rpy", "after the position of a Cartesian pose")) return false;
      auto rpy = ParseVec3("after `rpy`");
      if (!rpy) return false;
      pose.rpy = std::move(*rpy);
      if (AtWord("near")) {
        Advance();
        if (!ParseTuple("after `near`", pose.near, pose.near_span)) return false;
      }
    } else {
      ErrorExpected("`joints` or `at`", "after the pose name");
      return false;
    }
    item.item = std::move(pose);
  } else if (AtWord("bind")) {
    Advance();
    ast::BindItem bind;
    auto interface_name = ParseQualifiedName("as the interface to bind");
    if (!interface_name) return false;
    bind.interface_name = std::move(*interface_name);
    if (!Expect(TokenKind::kArrow, "after the interface")) return false;
    auto device = ParseIdentifier("as the device (robot or tool name)");
    if (!device) return false;
    bind.device = std::move(*device);
    item.item = std::move(bind);
  } else {
    ErrorExpected(
        "a workcell item (`robot`, `tool`, `box`, `cylinder`, `sphere`, `mesh`, `object`, "
        "`contact`, `allow`, `pose` or `bind`)");
    return false;
  }
  if (!Expect(TokenKind::kSemicolon, "after the workcell item")) return false;
  item.span = SpanFrom(begin);
  cell.items.push_back(std::move(item));
  return true;
}

}  // namespace lr::internal
