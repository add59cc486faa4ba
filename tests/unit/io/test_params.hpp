#pragma once
/// Parameter structs used only by the io tests: nested groups, angles, enums, vectors.
#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "swan/common/angles.hpp"
#include "swan/common/params.hpp"
#include "swan/common/types.hpp"

namespace swan::io_test {

enum class Shape { kCone, kBox };
inline constexpr std::array<EnumName<Shape>, 2> kShapeNames{{{Shape::kCone, "cone"}, {Shape::kBox, "box"}}};

struct HullParams {
  double mass{80.0};
  double length{1.6};
  Vec3 cg{0.0, 0.01, 0.0};
  template <class V>
  void Visit(V& v) {
    v.Field("mass", mass, {.unit = "kg", .bounds = Bounds::Positive(), .doc = "dry mass", .source = "paper"});
    v.Field("length", length, {.unit = "m", .bounds = {0, 10, true, false}, .doc = "hull length", .source = "paper"});
    v.Field("cg", cg, {.unit = "m", .bounds = {-1, 1}, .doc = "centre of gravity | body axes", .source = "math.md §9"});
  }
};

struct MotorParams {
  double resistance{2.0};
  int poles{4};
  bool enabled{true};
  template <class V>
  void Visit(V& v) {
    v.Field("resistance", resistance, {.unit = "ohm", .bounds = Bounds::Positive(), .doc = "winding resistance"});
    v.Field("poles", poles, {.bounds = {2, 64}, .doc = "pole count"});
    v.Field("enabled", enabled, {.doc = "motor present"});
  }
};

struct InnerParams {
  double x{1.0};
  template <class V>
  void Visit(V& v) {
    v.Field("x", x, {.doc = "an unbounded number"});
  }
};
struct DeepParams {
  InnerParams inner;
  template <class V>
  void Visit(V& v) {
    v.Group("inner", inner);
  }
};
struct EmptyParams {
  template <class V>
  void Visit(V&) {}
};

struct TestParams {
  std::string name{"default"};
  double dt{0.01};
  int seed{7};
  bool verbose{false};
  double tilt_max{DegToRad(35.0)};
  double heading{0.0};
  double quarter{kPi / 4};
  Shape shape{Shape::kCone};
  std::vector<Vec3> waypoints{Vec3(0, 0, 0), Vec3(10, 0, 5)};
  std::vector<double> gains{1.0, 0.5};
  HullParams vehicle;
  MotorParams motor;
  DeepParams deep;
  EmptyParams nothing;

  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {.doc = "scenario name"});
    v.Field("dt", dt, {.unit = "s", .bounds = {0, 1, true, false}, .doc = "time step"});
    v.Field("seed", seed, {.bounds = {0, 1000}, .doc = "random seed"});
    v.Field("verbose", verbose, {.doc = "print more"});
    v.Angle("tilt_max_deg", tilt_max, {.unit = "deg", .bounds = {0, 90, false, true}, .doc = "tilt limit"});
    v.Angle("heading_deg", heading, {.unit = "deg", .bounds = {-180, 180}, .doc = "initial heading"});
    v.Angle("quarter_deg", quarter, {.unit = "deg", .doc = "an angle whose default is pi/4"});
    v.Enum("shape", shape, std::span<const EnumName<Shape>>(kShapeNames), {.doc = "limit shape"});
    v.Field("waypoints", waypoints, {.unit = "m", .bounds = {-1000, 1000}, .doc = "path"});
    v.Field("gains", gains, {.bounds = Bounds::NonNegative(), .doc = "gains"});
    v.Group("vehicle", vehicle);
    v.Group("motor", motor);
    v.Group("deep", deep);
    v.Group("nothing", nothing);
  }
};

/// Flattens every value of a params struct into exact tokens (doubles by bit pattern), so two
/// structs can be compared bit for bit without going through any io code.
class BitsVisitor {
 public:
  std::vector<std::string> tokens;
  void Field(std::string_view n, double& x, const FieldInfo&) { Add(n, Bits(x)); }
  void Angle(std::string_view n, double& x, const FieldInfo&) { Add(n, Bits(x)); }
  void Field(std::string_view n, int& x, const FieldInfo&) { Add(n, std::to_string(x)); }
  void Field(std::string_view n, bool& x, const FieldInfo&) { Add(n, x ? "T" : "F"); }
  void Field(std::string_view n, std::string& x, const FieldInfo&) { Add(n, "s:" + x); }
  void Field(std::string_view n, Vec3& x, const FieldInfo&) { Add(n, Bits(x.x()) + Bits(x.y()) + Bits(x.z())); }
  void Field(std::string_view n, std::vector<Vec3>& x, const FieldInfo&) {
    std::string s = std::to_string(x.size()) + ":";
    for (const auto& p : x) s += Bits(p.x()) + Bits(p.y()) + Bits(p.z());
    Add(n, s);
  }
  void Field(std::string_view n, std::vector<double>& x, const FieldInfo&) {
    std::string s = std::to_string(x.size()) + ":";
    for (double d : x) s += Bits(d);
    Add(n, s);
  }
  template <class E>
  void Enum(std::string_view n, E& e, std::span<const EnumName<E>>, const FieldInfo&) {
    Add(n, std::to_string(static_cast<int>(e)));
  }
  template <class Sub>
  void Group(std::string_view n, Sub& sub) {
    Add(n, "{");
    sub.Visit(*this);
    Add(n, "}");
  }

 private:
  static std::string Bits(double x) { return std::to_string(std::bit_cast<std::uint64_t>(x)) + ";"; }
  void Add(std::string_view n, std::string s) { tokens.push_back(std::string(n) + "=" + s); }
};

template <class T>
std::vector<std::string> Bits(T p) {
  BitsVisitor v;
  p.Visit(v);
  return v.tokens;
}

}  // namespace swan::io_test
