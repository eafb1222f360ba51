#include "frontend/units.h"

#include <algorithm>
#include <numbers>
#include <string>

#include "frontend/lexer.h"

namespace lr {
namespace {

constexpr Dimension kLength = Dimension::Of(1, 0, 0, 0);
constexpr Dimension kAngle = Dimension::Of(0, 0, 0, 1);
constexpr Dimension kForce = Dimension::Of(1, 1, -2, 0);
constexpr Dimension kTorque = Dimension::Of(2, 1, -2, 0);
constexpr Dimension kDuration = Dimension::Of(0, 0, 1, 0);
constexpr Dimension kMass = Dimension::Of(0, 1, 0, 0);
constexpr Dimension kVelocity = Dimension::Of(1, 0, -1, 0);
constexpr Dimension kAngularVelocity = Dimension::Of(0, 0, -1, 1);
constexpr Dimension kStiffness = Dimension::Of(0, 1, -2, 0);
constexpr Dimension kRotationalStiffness = Dimension::Of(2, 1, -2, -1);

constexpr std::array kQuantityTypes = {
    QuantityType{"Length", kLength, "m"},
    QuantityType{"Angle", kAngle, "rad"},
    QuantityType{"Force", kForce, "N"},
    QuantityType{"Torque", kTorque, "N·m"},
    QuantityType{"Duration", kDuration, "s"},
    QuantityType{"Mass", kMass, "kg"},
    QuantityType{"Velocity", kVelocity, "m/s"},
    QuantityType{"AngularVelocity", kAngularVelocity, "rad/s"},
    QuantityType{"Stiffness", kStiffness, "N/m"},
    QuantityType{"RotationalStiffness", kRotationalStiffness, "N·m/rad"},
};

constexpr double kDegree = std::numbers::pi / 180.0;

constexpr std::array kUnits = {
    Unit{"m", kLength, 1.0},
    Unit{"cm", kLength, 0.01},
    Unit{"mm", kLength, 0.001},
    Unit{"rad", kAngle, 1.0},
    Unit{"deg", kAngle, kDegree},
    Unit{"N", kForce, 1.0},
    Unit{"Nm", kTorque, 1.0},
    Unit{"s", kDuration, 1.0},
    Unit{"ms", kDuration, 0.001},
    Unit{"kg", kMass, 1.0},
    Unit{"g", kMass, 0.001},
    Unit{"m/s", kVelocity, 1.0},
    Unit{"mm/s", kVelocity, 0.001},
    Unit{"rad/s", kAngularVelocity, 1.0},
    Unit{"deg/s", kAngularVelocity, kDegree},
    Unit{"N/m", kStiffness, 1.0},
    Unit{"Nm/rad", kRotationalStiffness, 1.0},
};

// How people write the units in prose and other tools.
constexpr std::array<std::pair<std::string_view, std::string_view>, 31> kUnitSpellings = {{
    {"sec", "s"},          {"secs", "s"},        {"second", "s"},       {"seconds", "s"},
    {"msec", "ms"},        {"msecs", "ms"},      {"millisecond", "ms"}, {"milliseconds", "ms"},
    {"meter", "m"},        {"meters", "m"},      {"metre", "m"},        {"metres", "m"},
    {"millimeter", "mm"},  {"millimeters", "mm"}, {"millimetre", "mm"}, {"millimetres", "mm"},
    {"centimeter", "cm"},  {"centimeters", "cm"}, {"degree", "deg"},    {"degrees", "deg"},
    {"degs", "deg"},       {"radian", "rad"},    {"radians", "rad"},    {"rads", "rad"},
    {"newton", "N"},       {"newtons", "N"},     {"n", "N"},            {"kilogram", "kg"},
    {"kilograms", "kg"},   {"gram", "g"},        {"N.m", "Nm"},
}};

}  // namespace

const Unit* SuggestUnit(std::string_view spelling, bool nearest) {
  // Part by part through the common spellings: `mm/sec` → `mm/s`.
  std::string rewritten;
  std::size_t begin = 0;
  while (begin <= spelling.size()) {
    const std::size_t slash = std::min(spelling.find('/', begin), spelling.size());
    std::string_view part = spelling.substr(begin, slash - begin);
    for (const auto& [written, unit] : kUnitSpellings) {
      if (part == written) part = unit;
    }
    rewritten += std::string(part) + (slash < spelling.size() ? "/" : "");
    begin = slash + 1;
  }
  if (rewritten != spelling) {
    if (const Unit* unit = FindUnit(rewritten)) return unit;
  }
  if (!nearest) return nullptr;
  // The nearest spelling; between equally near ones the one sharing the longer start (`Nmm` is
  // `Nm` rather than `mm`).
  auto shared_start = [&](std::string_view unit) {
    std::size_t n = 0;
    while (n < unit.size() && n < spelling.size() && unit[n] == spelling[n]) ++n;
    return n;
  };
  const Unit* best = nullptr;
  std::size_t best_distance = 3;
  for (const Unit& unit : kUnits) {
    const std::size_t distance = EditDistance(spelling, unit.spelling);
    if (distance < best_distance ||
        (best != nullptr && distance == best_distance &&
         shared_start(unit.spelling) > shared_start(best->spelling))) {
      best_distance = distance;
      best = &unit;
    }
  }
  return best;
}

Dimension Dimension::operator*(Dimension other) const {
  Dimension result;
  for (std::size_t i = 0; i < exponents.size(); ++i) {
    result.exponents[i] = static_cast<std::int8_t>(exponents[i] + other.exponents[i]);
  }
  return result;
}

Dimension Dimension::operator/(Dimension other) const {
  Dimension result;
  for (std::size_t i = 0; i < exponents.size(); ++i) {
    result.exponents[i] = static_cast<std::int8_t>(exponents[i] - other.exponents[i]);
  }
  return result;
}

std::string DimensionString(Dimension dimension) {
  static constexpr std::array<std::string_view, 4> kBase = {"m", "kg", "s", "rad"};
  std::string numerator;
  std::string denominator;
  for (std::size_t i = 0; i < kBase.size(); ++i) {
    const int e = dimension.exponents[i];
    if (e == 0) continue;
    std::string& part = e > 0 ? numerator : denominator;
    if (!part.empty()) part += "·";
    part += kBase[i];
    const int magnitude = e > 0 ? e : -e;
    if (magnitude != 1) part += "^" + std::to_string(magnitude);
  }
  if (numerator.empty()) numerator = "1";
  return denominator.empty() ? numerator : numerator + "/" + denominator;
}

const QuantityType* FindQuantityType(std::string_view name) {
  for (const QuantityType& type : kQuantityTypes) {
    if (type.name == name) return &type;
  }
  return nullptr;
}

const QuantityType* QuantityTypeOf(Dimension dimension) {
  for (const QuantityType& type : kQuantityTypes) {
    if (type.dimension == dimension) return &type;
  }
  return nullptr;
}

std::span<const QuantityType> AllQuantityTypes() { return kQuantityTypes; }

const Unit* FindUnit(std::string_view spelling) {
  for (const Unit& unit : kUnits) {
    if (unit.spelling == spelling) return &unit;
  }
  return nullptr;
}

std::span<const Unit> AllUnits() { return kUnits; }

}  // namespace lr
