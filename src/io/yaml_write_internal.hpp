#pragma once
/// Writing visitors over any T with `template <class V> void Visit(V&)` (swan/common/params.hpp):
///   WriteYaml(params)        scenario.resolved.yaml text: every key with its current value
///   MakeKeyReference(params) Markdown table of every key (for docs/scenario.md)
/// Internal to swan::io (no yaml-cpp needed here). Numbers are written as the shortest text that
/// parses back to the same double, angles in degrees chosen so that loading gives back the same
/// radians bit for bit (see FormatAngleDegrees), so LoadYamlText(WriteYaml(p)) == p.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/params_text_internal.hpp"
#include "swan/common/error.hpp"
#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/common/types.hpp"

namespace swan::io_internal {

// ---- value texts shared by both visitors ------------------------------------------------------

inline std::string ValueText(double x) { return FormatShortest(x); }
inline std::string ValueText(int x) { return std::to_string(x); }
inline std::string ValueText(bool x) { return x ? "true" : "false"; }
inline std::string ValueText(const std::string& x) { return QuoteYamlString(x); }
inline std::string ValueText(const Vec3& x) {
  return Cat({"[", FormatShortest(x.x()), ", ", FormatShortest(x.y()), ", ", FormatShortest(x.z()), "]"});
}
inline std::string ValueText(const Vec4& x) {
  return Cat({"[", FormatShortest(x[0]), ", ", FormatShortest(x[1]), ", ", FormatShortest(x[2]), ", ",
              FormatShortest(x[3]), "]"});
}
inline std::string ValueText(const std::vector<double>& x) {
  std::string out = "[";
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (i > 0) out += ", ";
    out += FormatShortest(x[i]);
  }
  return out + "]";
}
template <int N>
std::string ValueText(const std::vector<Eigen::Matrix<double, N, 1>>& x) {
  std::string out = "[";
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (i > 0) out += ", ";
    out += ValueText(x[i]);
  }
  return out + "]";
}

template <class E>
std::string_view EnumText(const E& value, std::span<const EnumName<E>> names) {
  for (const auto& n : names) {
    if (n.value == value) return n.name;
  }
  SWAN_DEMAND(!"enum value missing from its name table");
  return {};
}

template <class E>
std::string EnumChoices(std::span<const EnumName<E>> names) {
  std::string out = "one of: ";
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k > 0) out += ", ";
    out += names[k].name;
  }
  return out;
}

// ---- resolved YAML ---------------------------------------------------------------------------

/// Emits block YAML, two spaces per level, one key per line with "# unit" when the field has one.
class YamlWriteVisitor {
 public:
  YamlWriteVisitor(std::string& out, int depth) : out_(out), depth_(depth) {}

  template <class X>
  void Field(std::string_view name, X& x, const FieldInfo& info) {
    Line(name, ValueText(x), info.unit);
  }
  template <int N>
  void Field(std::string_view name, std::vector<Eigen::Matrix<double, N, 1>>& x, const FieldInfo& info) {
    if (x.empty()) {
      Line(name, "[]", info.unit);
      return;
    }
    Line(name, "", info.unit);
    for (const auto& p : x) {
      Indent(depth_ + 1);
      out_ += "- ";
      out_ += ValueText(p);
      out_ += '\n';
    }
  }
  void Angle(std::string_view name, double& radians, const FieldInfo& info) {
    Line(name, FormatAngleDegrees(radians), info.unit.empty() ? std::string_view("deg") : info.unit);
  }
  template <class E>
  void Enum(std::string_view name, E& value, std::span<const EnumName<E>> names, const FieldInfo& info) {
    Line(name, std::string(EnumText(value, names)), info.unit);
  }
  template <class Sub>
  void Group(std::string_view name, Sub& sub) {
    std::string body;
    YamlWriteVisitor child(body, depth_ + 1);
    sub.Visit(child);
    if (body.empty()) {
      Line(name, "{}", {});
      return;
    }
    Line(name, "", {});
    out_ += body;
  }

 private:
  void Indent(int depth) { out_.append(static_cast<std::size_t>(2 * depth), ' '); }
  void Line(std::string_view name, const std::string& value, std::string_view unit) {
    Indent(depth_);
    out_ += name;
    out_ += ':';
    if (!value.empty()) {
      out_ += ' ';
      out_ += value;
    }
    if (!unit.empty()) {
      out_ += "  # ";
      out_ += unit;
    }
    out_ += '\n';
  }
  std::string& out_;
  int depth_;
};

/// The YAML text of `params` with every key (groups nested). `header` (may be empty) becomes a
/// leading comment block, one "# " line per line.
template <class T>
std::string WriteYaml(const T& params, std::string_view header = {}) {
  std::string out;
  while (!header.empty()) {
    const auto nl = header.find('\n');
    out += "# ";
    out += header.substr(0, nl);
    out += '\n';
    header = nl == std::string_view::npos ? std::string_view{} : header.substr(nl + 1);
  }
  T copy = params;  // Visit is non-const by protocol
  YamlWriteVisitor v(out, 0);
  copy.Visit(v);
  return out;
}

// ---- key reference ---------------------------------------------------------------------------

/// One Markdown table row per leaf key: | key | unit | default | allowed | range from | source | doc |.
class KeyReferenceVisitor {
 public:
  KeyReferenceVisitor(std::string& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}

  void Field(std::string_view name, double& x, const FieldInfo& info) {
    Row(name, info, ValueText(x), NumberRange(info));
  }
  void Field(std::string_view name, int& x, const FieldInfo& info) {
    Row(name, info, ValueText(x), Cat({"integer", Suffix(DescribeBounds(info.bounds, info.unit))}));
  }
  void Field(std::string_view name, bool& x, const FieldInfo& info) { Row(name, info, ValueText(x), "true, false"); }
  void Field(std::string_view name, std::string& x, const FieldInfo& info) { Row(name, info, ValueText(x), "string"); }
  void Field(std::string_view name, Vec3& x, const FieldInfo& info) {
    Row(name, info, ValueText(x), Cat({"3 numbers", Each(info)}));
  }
  void Field(std::string_view name, std::vector<Vec3>& x, const FieldInfo& info) {
    Row(name, info, ValueText(x), Cat({"list of [x, y, z]", Each(info)}));
  }
  void Field(std::string_view name, std::vector<Vec4>& x, const FieldInfo& info) {
    Row(name, info, ValueText(x), Cat({"list of rows of 4 numbers", Each(info)}));
  }
  void Field(std::string_view name, std::vector<double>& x, const FieldInfo& info) {
    Row(name, info, ValueText(x), Cat({"list of numbers", Each(info)}));
  }
  void Angle(std::string_view name, double& radians, const FieldInfo& info) {
    FieldInfo deg = info;
    if (deg.unit.empty()) deg.unit = "deg";
    Row(name, deg, FormatAngleDegrees(radians), NumberRange(deg));
  }
  template <class E>
  void Enum(std::string_view name, E& value, std::span<const EnumName<E>> names, const FieldInfo& info) {
    Row(name, info, std::string(EnumText(value, names)), EnumChoices(names));
  }
  template <class Sub>
  void Group(std::string_view name, Sub& sub) {
    KeyReferenceVisitor child(out_, JoinKey(prefix_, name));
    sub.Visit(child);
  }

 private:
  static std::string Suffix(const std::string& s) { return s.empty() ? s : Cat({" ", s}); }
  static std::string NumberRange(const FieldInfo& info) {
    const std::string b = DescribeBounds(info.bounds, info.unit);
    return b.empty() ? "finite number" : b;
  }
  static std::string Each(const FieldInfo& info) {
    const std::string b = DescribeBounds(info.bounds, info.unit);
    return b.empty() ? std::string() : Cat({", each ", b});
  }
  /// The "range from" cell: the shared range's name (its reason is in the table of shared ranges)
  /// or the key's own reason.
  static std::string RangeFrom(const FieldInfo& info) {
    if (!info.bounds.basis.empty()) return Cat({"shared range: ", info.bounds.basis});
    return std::string(info.range_source);
  }
  void Row(std::string_view name, const FieldInfo& info, const std::string& def, const std::string& allowed) {
    out_ +=
        Cat({"| `", EscapeMarkdownCell(JoinKey(prefix_, name)), "` | ", EscapeMarkdownCell(info.unit), " | `",
             EscapeMarkdownCell(def), "` | ", EscapeMarkdownCell(allowed), " | ", EscapeMarkdownCell(RangeFrom(info)),
             " | ", EscapeMarkdownCell(info.source), " | ", EscapeMarkdownCell(info.doc), " |\n"});
  }
  std::string& out_;
  std::string prefix_;
};

/// Header and separator lines of the key-reference table.
inline constexpr std::string_view kKeyReferenceHeader =
    "| key | unit | default | allowed | range from | source | doc |\n"
    "|---|---|---|---|---|---|---|\n";

/// Markdown table of the shared physical ranges (swan/common/ranges.hpp): | range | bound | basis |.
inline std::string MakeSharedRangeReference() {
  std::string out = "| range | bound | basis |\n|---|---|---|\n";
  for (const ranges::SharedRange& r : ranges::kSharedRanges) {
    out += Cat({"| ", EscapeMarkdownCell(r.name), " | ", EscapeMarkdownCell(r.bound), " | ", EscapeMarkdownCell(r.why),
                " |\n"});
  }
  return out;
}

/// Markdown table of every leaf key of `params` (its current values are the "default" column).
template <class T>
std::string MakeKeyReference(const T& params, bool with_header = true) {
  std::string out = with_header ? std::string(kKeyReferenceHeader) : std::string();
  T copy = params;
  KeyReferenceVisitor v(out, "");
  copy.Visit(v);
  return out;
}

}  // namespace swan::io_internal
