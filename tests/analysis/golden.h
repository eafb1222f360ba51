#pragma once
// The golden cases of tests/golden/cases (golden_test.cc), for the coverage test.

#include <string>
#include <vector>

namespace lr::golden {

/// The case folders, sorted.
std::vector<std::string> CaseNames();
/// The findings of a case as `lightrocks` renders them (text, no colour), paths relative to the
/// case (the library as `lib/…`).
std::string Findings(const std::string& case_name);

}  // namespace lr::golden
