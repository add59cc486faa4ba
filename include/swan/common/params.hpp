#pragma once
/// The parameter-visitor protocol (after Drake's Serialize/DRAKE_NVP). Every *Params struct is a
/// plain struct with defaults and one member template
///
///     template <class V> void Visit(V& v) {
///       v.Field("mass", mass, {.unit = "kg", .bounds = Bounds::Positive(), .doc = "...", .source = "paper"});
///       v.Angle("delta_max_deg", delta_max, {.bounds = {0, 45}, .doc = "...", .range_source = "why 45"});
///       v.Enum("integrator", integrator, kIntegratorNames, {.doc = "..."});
///       v.Group("hull", hull);
///     }
///
/// One visitor loads YAML (strict: unknown keys, wrong types, NaN/inf and out-of-range values are
/// errors), another writes scenario.resolved.yaml, another applies `--set key.path=value`, another
/// lists every key for docs/scenario.md. Visitor methods that a visitor must provide:
///   Field(name, double&, FieldInfo)          SI value, bounds in the same unit
///   Angle(name, double& radians, FieldInfo)  written in degrees in YAML, bounds in degrees
///   Field(name, int&, FieldInfo), Field(name, bool&, FieldInfo), Field(name, std::string&, FieldInfo)
///   Field(name, Vec3&, FieldInfo)            YAML sequence of 3 numbers, bounds per component
///   Field(name, std::vector<Vec3>&, FieldInfo)  YAML sequence of 3-sequences
///   Field(name, std::vector<Vec4>&, FieldInfo)  YAML sequence of 4-sequences (table rows)
///   Field(name, std::vector<double>&, FieldInfo)
///   Enum(name, E&, std::span<const EnumName<E>>, FieldInfo)
///   Group(name, Sub&)                        nested mapping, calls Sub::Visit
/// Names are snake_case; an angle key ends in "_deg" so the unit is visible in the file.
#include <limits>
#include <span>
#include <string_view>

namespace swan {

/// Allowed closed/open interval of a scalar field.
struct Bounds {
  double min{-std::numeric_limits<double>::infinity()};
  double max{std::numeric_limits<double>::infinity()};
  bool min_open{false};
  bool max_open{false};
  /// Where the range comes from when it is one of the shared physical ranges of
  /// swan/common/ranges.hpp ("workspace", "speed", ...): the name of its entry in
  /// ranges::kSharedRanges, which states the reason (docs/scenario.md prints it).
  std::string_view basis{};

  static constexpr Bounds Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static constexpr Bounds NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static constexpr Bounds Any() { return {}; }
  constexpr bool Contains(double x) const { return (min_open ? x > min : x >= min) && (max_open ? x < max : x <= max); }
};

/// Metadata of one scenario key, used for validation messages and the generated key reference.
struct FieldInfo {
  std::string_view unit{};    ///< unit as written in the YAML file ("kg", "deg", "" for none)
  Bounds bounds{};            ///< allowed range (in the YAML unit)
  std::string_view doc{};     ///< one line of documentation
  std::string_view source{};  ///< where the default comes from ("paper", "math.md §9", ...)
  /// Why the bounds are what they are, for a range of the key's own (a physical law, a class of
  /// hardware, the integrator's stability, the paper's value times a factor, ...). A key whose
  /// bounds are a shared range (Bounds::basis) takes that range's reason instead; every numeric
  /// key has exactly one of the two (Ranges.EveryNumericKeyStatesWhereItsRangeComesFrom).
  std::string_view range_source{};
};

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

}  // namespace swan
