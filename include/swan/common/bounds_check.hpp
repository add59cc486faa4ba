#pragma once
/// Re-checks a params struct against the bounds its Visit() declares (common/params.hpp). The YAML
/// loader checks every key already; the model builders check again so that params set from C++
/// or Python are just as safe. One violation per bad value, named "<prefix>.<key>[index]".
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swan/common/error.hpp"
#include "swan/common/params.hpp"
#include "swan/common/types.hpp"

namespace swan {

/// "in [a, b] unit", "> a unit", "<= b unit", or "finite" for an unbounded field.
std::string BoundsText(const Bounds& b, std::string_view unit);

/// The Visit() visitor behind CheckBounds.
class BoundsChecker {
 public:
  BoundsChecker(std::string prefix, std::vector<Violation>& out) : prefix_(std::move(prefix)), out_(out) {}

  void Field(std::string_view name, double& x, const FieldInfo& info) { Check(name, x, info.bounds, info.unit); }
  void Angle(std::string_view name, double& rad, const FieldInfo& info) {
    Check(name, rad * (180.0 / kPi), info.bounds, "deg");
  }
  void Field(std::string_view name, int& x, const FieldInfo& info) {
    Check(name, static_cast<double>(x), info.bounds, info.unit);
  }
  void Field(std::string_view, bool&, const FieldInfo&) {}
  void Field(std::string_view, std::string&, const FieldInfo&) {}
  void Field(std::string_view name, Vec3& x, const FieldInfo& info) {
    for (int k = 0; k < 3; ++k) {
      Check(std::string(name) + "[" + std::to_string(k) + "]", x[k], info.bounds, info.unit);
    }
  }
  void Field(std::string_view name, std::vector<Vec4>& rows, const FieldInfo& info) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      for (int k = 0; k < 4; ++k) {
        Check(std::string(name) + "[" + std::to_string(i) + "][" + std::to_string(k) + "]", rows[i][k], info.bounds,
              "");
      }
    }
  }
  template <class E>
  void Enum(std::string_view, E&, std::span<const EnumName<E>>, const FieldInfo&) {}
  template <class Sub>
  void Group(std::string_view name, Sub& sub) {
    BoundsChecker inner(prefix_ + "." + std::string(name), out_);
    sub.Visit(inner);
  }

 private:
  void Check(std::string_view name, double x, const Bounds& b, std::string_view unit) {
    if (std::isfinite(x) && b.Contains(x)) return;
    out_.push_back({prefix_ + "." + std::string(name), FormatNumber(x), "must be " + BoundsText(b, unit)});
  }
  std::string prefix_;
  std::vector<Violation>& out_;
};

/// The bounds a params struct's Visit() declares for one of its fields (none when it has no such
/// field), so that a check of a related value can reuse them instead of restating them.
class DeclaredBounds {
 public:
  explicit DeclaredBounds(std::string_view name) : name_(name) {}
  template <class T>
  void Field(std::string_view name, T&, const FieldInfo& info) {
    Take(name, info);
  }
  void Angle(std::string_view name, double&, const FieldInfo& info) { Take(name, info); }
  template <class E>
  void Enum(std::string_view, E&, std::span<const EnumName<E>>, const FieldInfo&) {}
  template <class Sub>
  void Group(std::string_view, Sub&) {}
  const Bounds& bounds() const { return bounds_; }

 private:
  void Take(std::string_view name, const FieldInfo& info) {
    if (name == name_) bounds_ = info.bounds;
  }
  std::string_view name_;
  Bounds bounds_{};
};

/// Appends a violation for every field of `p` outside its declared bounds (p is copied: Visit is
/// non-const by protocol).
template <class P>
void CheckBounds(const char* prefix, P p, std::vector<Violation>& out) {
  BoundsChecker c(prefix, out);
  p.Visit(c);
}

}  // namespace swan
