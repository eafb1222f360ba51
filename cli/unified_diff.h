#pragma once
/// The unified diff of `lightrocks fmt --check`, in the format of `diff -u` and `git diff`, so
/// that `patch -p0` applies it.

#include <cstddef>
#include <string>
#include <string_view>

namespace lr {

/// The unified diff that turns `before` into `after`: `--- old_name` and `+++ new_name`, then
/// one `@@ -line,count +line,count @@` hunk per group of changed lines with `context` unchanged
/// lines around it (lines counted from 1). Empty when the texts are equal. A last line without
/// a newline is marked `\ No newline at end of file`.
std::string UnifiedDiff(std::string_view before, std::string_view after, std::string_view old_name,
                        std::string_view new_name, std::size_t context = 3);

}  // namespace lr
