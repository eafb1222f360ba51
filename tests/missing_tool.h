#pragma once
// What a test does when an external tool it cross-checks with (spin, javac, Qt's qscxmlc,
// chromium) or the published robot descriptions in ../shared/robots are missing
// (docs/decisions.md): on a developer's machine it is skipped, saying what to install; under CI
// (`CI=true`, which CI sets, and where .ci/run installs every tool) it fails, so that a cross-check
// cannot silently stop running. `LR_ALLOW_MISSING_TOOLS=1` turns the failure back into a skip
// for a CI that deliberately runs without a tool.
//
//   if (!HaveSpin()) LR_MISSING_TOOL() << "spin is not on PATH (Debian package spin)";

#include <gtest/gtest.h>

#include <cstdlib>
#include <string_view>

namespace lr::testing_util {

inline bool EnvironmentIs(const char* name, std::string_view value) {
  const char* set = std::getenv(name);
  return set != nullptr && value == set;
}

/// True under CI (`CI=true`) unless `LR_ALLOW_MISSING_TOOLS=1`.
inline bool MissingToolFails() {
  return EnvironmentIs("CI", "true") && !EnvironmentIs("LR_ALLOW_MISSING_TOOLS", "1");
}

}  // namespace lr::testing_util

/// Ends the test (like GTEST_SKIP, and like it takes `<< message`): a skip, or under CI a
/// failure.
#define LR_MISSING_TOOL()                                                                      \
  return ::testing::internal::AssertHelper(                                                    \
             ::lr::testing_util::MissingToolFails() ? ::testing::TestPartResult::kFatalFailure \
                                                    : ::testing::TestPartResult::kSkip,        \
             __FILE__, __LINE__,                                                               \
             ::lr::testing_util::MissingToolFails()                                            \
                 ? "a tool or data set the test needs is missing under CI (CI=true; "          \
                   "LR_ALLOW_MISSING_TOOLS=1 skips instead)"                                   \
                 : "") = ::testing::Message()
