#pragma once
// Literals and names the C-family targets (C++, Java) write the same way.

#include <string>
#include <string_view>

#include "analysis/types.h"

namespace lr {

/// A double that reads back exactly, always with a point or exponent (`2.0`, `0.1`).
std::string Number(double value);
/// A double-quoted string literal; quotes and backslashes escaped, control bytes in octal.
std::string StringLiteral(std::string_view text);
/// `_m_per_s` for a `Velocity` parameter: the SI unit, for parameter names; empty otherwise.
std::string UnitSuffix(const Type& type);

}  // namespace lr
