#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/frontend/test_util.h"

namespace lr {
namespace {

using testing_util::LexAll;

TEST(Lexer, QuantityLiteralsCarrySiValuesAndDimensions) {
  struct Case {
    const char* text;
    double si;
    const char* unit;
  };
  const Case cases[] = {
      {"90 deg", std::numbers::pi / 2, "deg"}, {"10 mm/s", 0.01, "mm/s"},
      {"300 Nm/rad", 300, "Nm/rad"},           {"2.5 Nm", 2.5, "Nm"},
      {"25 mm", 0.025, "mm"},                  {"49N", 49, "N"},
      {"1e3 ms", 1.0, "ms"},                   {"5 g", 0.005, "g"},
      {"30 deg/s", 30 * std::numbers::pi / 180, "deg/s"}, {"2000 N/m", 2000, "N/m"},
  };
  for (const Case& c : cases) {
    std::vector<Diagnostic> diagnostics;
    const auto tokens = LexAll(c.text, &diagnostics);
    ASSERT_EQ(tokens.size(), 1u) << c.text;
    EXPECT_EQ(tokens[0].kind, TokenKind::kQuantityLiteral) << c.text;
    ASSERT_NE(tokens[0].unit, nullptr) << c.text;
    EXPECT_EQ(tokens[0].unit->spelling, c.unit);
    EXPECT_NEAR(tokens[0].number * tokens[0].unit->to_si, c.si, 1e-12) << c.text;
    EXPECT_TRUE(diagnostics.empty()) << c.text;
  }
}

TEST(Lexer, UnitDimensionsFollowTheSpec) {
  EXPECT_EQ(FindUnit("Nm")->dimension, FindQuantityType("Torque")->dimension);
  EXPECT_EQ(FindUnit("N")->dimension * FindUnit("m")->dimension,
            FindQuantityType("Torque")->dimension);
  EXPECT_EQ(FindUnit("Nm/rad")->dimension, FindQuantityType("RotationalStiffness")->dimension);
  EXPECT_EQ(FindUnit("mm/s")->dimension, FindQuantityType("Velocity")->dimension);
  EXPECT_NE(FindUnit("rad")->dimension, Dimension::None());
  EXPECT_EQ(FindUnit("cm")->to_si, 0.01);
}

TEST(Lexer, UnknownUnitIsLR004WithSuggestion) {
  std::vector<Diagnostic> diagnostics;
  const auto tokens = LexAll("90 degs", &diagnostics);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].code, Code::LR004);
  EXPECT_EQ(diagnostics[0].span.begin, 3u);
  EXPECT_EQ(diagnostics[0].span.end, 7u);
  ASSERT_TRUE(diagnostics[0].help.has_value());
  EXPECT_NE(diagnostics[0].help->find("`deg`"), std::string::npos);
  ASSERT_EQ(tokens.size(), 1u);
  EXPECT_EQ(tokens[0].unit, nullptr);
}

TEST(Lexer, CompoundUnitFallsBackToDivision) {
  // `m/x` is no unit: the quantity is `2 m`, then `/`, then `x`.
  const auto tokens = LexAll("2 m/x");
  ASSERT_EQ(tokens.size(), 3u);
  EXPECT_EQ(tokens[0].unit_text, "m");
  EXPECT_EQ(tokens[1].kind, TokenKind::kSlash);
  EXPECT_EQ(tokens[2].kind, TokenKind::kIdentifier);
}

TEST(Lexer, KeywordsAfterNumbersAreNotUnits) {
  std::vector<Diagnostic> diagnostics;
  const auto tokens = LexAll("length 0.3 at (", &diagnostics);
  EXPECT_TRUE(diagnostics.empty());
  ASSERT_EQ(tokens.size(), 4u);
  EXPECT_EQ(tokens[1].kind, TokenKind::kDoubleLiteral);
  EXPECT_EQ(tokens[2].text, "at");
}

TEST(Lexer, NumberAtEndOfLineDoesNotTakeTheNextLine) {
  const auto tokens = LexAll("x = 2\n  deg");
  ASSERT_EQ(tokens.size(), 4u);
  EXPECT_EQ(tokens[2].kind, TokenKind::kIntLiteral);
}

TEST(Lexer, OperatorsAndStereotypes) {
  const auto tokens = LexAll("<<robot>> -> == != <= >= && || ! @ . : ;");
  std::vector<TokenKind> kinds;
  for (const Token& t : tokens) kinds.push_back(t.kind);
  const std::vector<TokenKind> expected = {
      TokenKind::kStereoOpen, TokenKind::kIdentifier, TokenKind::kStereoClose,
      TokenKind::kArrow, TokenKind::kEqual, TokenKind::kNotEqual, TokenKind::kLessEqual,
      TokenKind::kGreaterEqual, TokenKind::kAndAnd, TokenKind::kOrOr, TokenKind::kBang,
      TokenKind::kAt, TokenKind::kDot, TokenKind::kColon, TokenKind::kSemicolon};
  EXPECT_EQ(kinds, expected);
}

TEST(Lexer, KeywordsAreReserved) {
  const auto tokens = LexAll("skill task process outcomes start String Pose");
  EXPECT_EQ(tokens[0].kind, TokenKind::kSkill);
  EXPECT_EQ(tokens[4].kind, TokenKind::kStart);
  EXPECT_EQ(tokens[5].kind, TokenKind::kStringType);
  EXPECT_EQ(tokens[6].kind, TokenKind::kIdentifier);  // a built-in type, not a keyword
}

TEST(Lexer, CommentsAreCollectedNotTokens) {
  SourceManager sources;
  const FileId id = sources.Add("c.skill", "a // one\n/* two */ b");
  DiagnosticSink sink;
  Lexer lexer(sources.file(id), id, sink);
  EXPECT_EQ(lexer.Next().text, "a");
  EXPECT_EQ(lexer.Next().text, "b");
  EXPECT_EQ(lexer.Next().kind, TokenKind::kEndOfFile);
  ASSERT_EQ(lexer.comments().size(), 2u);
  EXPECT_EQ(lexer.comments()[0].text, "// one");
  EXPECT_FALSE(lexer.comments()[0].own_line);
  EXPECT_TRUE(lexer.comments()[1].own_line);
}

TEST(Lexer, UnterminatedCommentAndStringAreLR002) {
  std::vector<Diagnostic> diagnostics;
  LexAll("a /* never closed", &diagnostics);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].code, Code::LR002);
  EXPECT_EQ(diagnostics[0].span.begin, 2u);
  LexAll("\"open string\nnext", &diagnostics);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].code, Code::LR002);
}

TEST(Lexer, UnexpectedCharactersAreLR001OncePerRun) {
  std::vector<Diagnostic> diagnostics;
  const auto tokens = LexAll("a $$$ b \xff\xfe c", &diagnostics);
  ASSERT_EQ(diagnostics.size(), 2u);
  EXPECT_EQ(diagnostics[0].code, Code::LR001);
  EXPECT_EQ(diagnostics[1].code, Code::LR001);
  EXPECT_NE(diagnostics[1].message.find("0xFF"), std::string::npos);
  EXPECT_EQ(tokens.size(), 3u);
}

TEST(Lexer, SingleAmpersandSuggestsTheOperator) {
  std::vector<Diagnostic> diagnostics;
  const auto tokens = LexAll("a & b", &diagnostics);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].code, Code::LR001);
  ASSERT_TRUE(diagnostics[0].fix.has_value());
  EXPECT_EQ(diagnostics[0].fix->replacement, "&&");
  EXPECT_EQ(tokens[1].kind, TokenKind::kAndAnd);
}

TEST(Lexer, HugeIntegerIsMalformed) {
  std::vector<Diagnostic> diagnostics;
  LexAll("99999999999999999999999", &diagnostics);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].code, Code::LR001);
}

TEST(Source, LineAndColumnCountCodePoints) {
  SourceFile file("f", "ab\n\xc3\xa9x\n");
  EXPECT_EQ(file.Locate(0).line, 1u);
  EXPECT_EQ(file.Locate(3).line, 2u);
  EXPECT_EQ(file.Locate(5).column, 2u);  // after the two-byte é
  EXPECT_EQ(file.Line(2), "\xc3\xa9x");
}

}  // namespace
}  // namespace lr
