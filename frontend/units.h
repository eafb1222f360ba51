#pragma once
/// Physical dimensions and the unit table (docs/language.md, Types and units). Values are stored in SI units.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace lr {

/// Exponents of the base dimensions metre, kilogram, second and radian. The radian is kept as
/// its own dimension, as the spec does: `Angle` never mixes with a dimensionless number.
struct Dimension {
  std::array<std::int8_t, 4> exponents{};  // m, kg, s, rad

  static constexpr Dimension None() { return {}; }
  static constexpr Dimension Of(int m, int kg, int s, int rad) {
    return Dimension{{static_cast<std::int8_t>(m), static_cast<std::int8_t>(kg),
                      static_cast<std::int8_t>(s), static_cast<std::int8_t>(rad)}};
  }
  bool dimensionless() const { return exponents == std::array<std::int8_t, 4>{}; }
  Dimension operator*(Dimension other) const;
  Dimension operator/(Dimension other) const;
  friend bool operator==(const Dimension&, const Dimension&) = default;
};

/// "kg·m²/s²" style; "1" for dimensionless.
std::string DimensionString(Dimension dimension);

/// A built-in quantity type such as `Torque`.
struct QuantityType {
  std::string_view name;
  Dimension dimension;
  std::string_view si_unit;  // "N·m"
};

/// The quantity types of §3; nullopt if `name` is not one.
const QuantityType* FindQuantityType(std::string_view name);
/// The quantity type with this dimension, if any (for naming the result of `Force * Length`).
const QuantityType* QuantityTypeOf(Dimension dimension);
std::span<const QuantityType> AllQuantityTypes();

struct Unit {
  std::string_view spelling;  // "mm/s"
  Dimension dimension;
  double to_si;  // factor: value in SI = literal * to_si
};

/// The unit written `spelling` (exact, case-sensitive), or nullptr.
const Unit* FindUnit(std::string_view spelling);
/// The unit a misspelt unit most likely means: common spellings of each part (`sec`, `secs`,
/// `seconds` → `s`; `mm/sec` → `mm/s`; `degrees` → `deg`), else the nearest spelling within two
/// edits (unless `nearest` is false). nullptr when none is close.
const Unit* SuggestUnit(std::string_view spelling, bool nearest = true);
std::span<const Unit> AllUnits();

}  // namespace lr
