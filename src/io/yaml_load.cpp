#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>

#include "io/yaml_load_internal.hpp"
#include "swan/common/angles.hpp"
#include "swan/io/scenario_io.hpp"

namespace swan::io_internal {
namespace {

constexpr std::string_view kFromOverride = " (from --set)";

int ToLine(const YAML::Mark& m) { return m.is_null() || m.line < 0 ? 0 : m.line + 1; }
int ToColumn(const YAML::Mark& m) { return m.is_null() || m.column < 0 ? 0 : m.column + 1; }

bool IsPlain(const YAML::Node& n) { return n.Tag() == "?"; }

/// YAML 1.2 spellings of infinity and not-a-number.
bool IsYamlNonFinite(std::string_view s) {
  static constexpr std::string_view kSpellings[] = {".inf",  ".Inf",  ".INF",  "+.inf", "+.Inf", "+.INF",
                                                    "-.inf", "-.Inf", "-.INF", ".nan",  ".NaN",  ".NAN"};
  return std::find(std::begin(kSpellings), std::end(kSpellings), s) != std::end(kSpellings);
}

enum class NumberParse { kOk, kNotNumber, kNotFinite };

/// Strict decimal number: optional sign, digits, fraction, exponent; the whole text.
NumberParse ParseDouble(std::string_view s, double& out) {
  if (IsYamlNonFinite(s)) return NumberParse::kNotFinite;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+') return NumberParse::kNotNumber;
  const char* end = s.data() + s.size();
  const auto res = std::from_chars(s.data(), end, out, std::chars_format::general);
  if (res.ptr != end) return NumberParse::kNotNumber;
  if (res.ec == std::errc::result_out_of_range) return NumberParse::kNotFinite;
  if (res.ec != std::errc()) return NumberParse::kNotNumber;
  // from_chars also accepts "inf", "nan", "infinity".
  if (!std::isfinite(out)) return NumberParse::kNotFinite;
  return NumberParse::kOk;
}

bool ParseInteger(std::string_view s, long long& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+') return false;
  const char* end = s.data() + s.size();
  const auto res = std::from_chars(s.data(), end, out);
  return res.ec == std::errc() && res.ptr == end;
}

std::string WithBounds(std::string what, const Bounds& b, std::string_view unit) {
  std::string desc = DescribeBounds(b, unit);
  if (!desc.empty()) what += ' ' + desc;
  return what;
}

std::string Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

bool IsKeyPath(std::string_view key) {
  if (key.empty() || key.front() == '.' || key.back() == '.') return false;
  char prev = 0;
  for (char c : key) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.';
    if (!ok || (c == '.' && prev == '.')) return false;
    prev = c;
  }
  return true;
}

/// The closest candidate within edit distance 2, or "".
std::string Suggest(std::string_view word, const std::vector<std::string>& candidates) {
  std::size_t best = 3;
  std::string out;
  for (const auto& c : candidates) {
    const std::size_t d = EditDistance(word, c);
    if (d < best) {
      best = d;
      out = c;
    }
  }
  return out;
}

std::string UnknownKeyText(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string hint = Suggest(word, candidates);
  if (!hint.empty()) return "unknown key; did you mean '" + hint + "'?";
  if (candidates.empty()) return "unknown key; nothing is expected here";
  std::string out = "unknown key; expected one of: ";
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (k > 0) out += ", ";
    out += candidates[k];
  }
  return out;
}

}  // namespace

// ---- LoadContext -----------------------------------------------------------------------------

void LoadContext::Add(std::string key, std::string value, std::string allowed, const YAML::Mark& mark,
                      bool from_override) {
  Violation v;
  v.key = std::move(key);
  v.value = std::move(value);
  v.allowed = std::move(allowed);
  v.line = from_override ? 0 : ToLine(mark);
  v.column = from_override ? 0 : ToColumn(mark);
  violations_.push_back({std::move(v), from_override});
}

void LoadContext::NotePosition(const std::string& path, const YAML::Mark& mark, const YAML::Node& value) {
  if (mark.is_null()) return;
  positions[path] = {ToLine(mark), ToColumn(mark)};
  texts[path] = RenderNode(value);
}

const OverrideValue* LoadContext::FindOverride(const std::string& path) const {
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
    if (it->first == path) return &it->second;
  }
  return nullptr;
}

void LoadContext::ThrowIfAny(const std::string& file_name) const {
  if (violations_.empty()) return;
  const bool all_override =
      std::all_of(violations_.begin(), violations_.end(), [](const Entry& e) { return e.from_override; });
  std::vector<Entry> sorted = violations_;
  // File violations in reading order, override violations after them in command-line order.
  std::stable_sort(sorted.begin(), sorted.end(), [](const Entry& a, const Entry& b) {
    if (a.from_override != b.from_override) return !a.from_override;
    if (a.from_override) return false;
    return std::pair(a.v.line, a.v.column) < std::pair(b.v.line, b.v.column);
  });
  // A file of thousands of unknown keys gets a readable report: the first kMaxListed problems.
  constexpr std::size_t kMaxListed = 100;
  std::vector<Violation> out;
  out.reserve(std::min(sorted.size(), kMaxListed + 1));
  for (auto& e : sorted) {
    if (out.size() == kMaxListed) {
      Violation more;
      more.allowed = "and " + std::to_string(sorted.size() - kMaxListed) + " more problem(s), not listed";
      out.push_back(std::move(more));
      break;
    }
    out.push_back(e.v);
    if (e.from_override && !all_override) out.back().allowed += kFromOverride;
  }
  throw ConfigError(all_override ? std::string("<--set>") : file_name, std::move(out));
}

// ---- overrides (the document and the file: yaml_document.cpp) --------------------------------

void ParseOverrides(const std::vector<std::string>& overrides, const std::vector<KeyEntry>& keys, LoadContext& ctx) {
  std::vector<std::string> paths;
  paths.reserve(keys.size());
  for (const auto& k : keys) paths.push_back(k.path);
  const YAML::Mark none = YAML::Mark::null_mark();
  for (const std::string& arg : overrides) {
    const auto eq = arg.find('=');
    if (eq == std::string::npos) {
      ctx.Add(arg, "", "an override of the form key.path=value", none, true);
      continue;
    }
    const std::string key = Trim(std::string_view(arg).substr(0, eq));
    const std::string value = Trim(std::string_view(arg).substr(eq + 1));
    if (!IsKeyPath(key)) {
      ctx.Add(key, value, "a dotted key path (letters, digits, '_', '.') before '='", none, true);
      continue;
    }
    if (std::find(paths.begin(), paths.end(), key) == paths.end()) {
      const std::string hint = Suggest(key, paths);
      ctx.Add(key, value, hint.empty() ? std::string("unknown key") : "unknown key; did you mean '" + hint + "'?", none,
              true);
      continue;
    }
    try {
      ctx.overrides.push_back({key, OverrideValue{YAML::Load(value), value}});
    } catch (const YAML::Exception& e) {
      ctx.Add(key, value, "a YAML scalar or flow sequence (" + e.msg + ")", none, true);
    }
  }
}

std::string RenderNode(const YAML::Node& node) {
  constexpr std::size_t kMax = 60;
  std::string out;
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: return "";
    case YAML::NodeType::Scalar: out = IsPlain(node) ? node.Scalar() : QuoteYamlString(node.Scalar()); break;
    case YAML::NodeType::Map: return "{...}";
    case YAML::NodeType::Sequence: {
      out = "[";
      bool first = true;
      for (const auto& e : node) {
        if (!first) out += ", ";
        first = false;
        // Nested lists as written ([[5, 0, 0], [5, 0, 0]]); nesting is bounded by the loader's limit.
        out += e.IsScalar() || e.IsSequence() ? RenderNode(e) : (e.IsMap() ? "{...}" : "~");
        if (out.size() > kMax) break;
      }
      out += "]";
      break;
    }
  }
  if (out.size() > kMax) out = out.substr(0, kMax - 3) + "...";
  return out;
}

// ---- YamlLoadVisitor -------------------------------------------------------------------------

YamlLoadVisitor::YamlLoadVisitor(LoadContext& ctx, std::string prefix, const YAML::Node* map, bool from_override)
    : ctx_(ctx), prefix_(std::move(prefix)), from_override_(from_override) {
  if (map == nullptr) return;
  for (auto it = map->begin(); it != map->end(); ++it) {
    // Copies: the iterator hands out a temporary pair, references into it would dangle.
    const YAML::Node k = it->first;
    const YAML::Node value = it->second;
    const YAML::Mark key_mark = from_override_ ? YAML::Mark::null_mark() : k.Mark();
    if (!k.IsScalar()) {
      ctx_.Add(prefix_, RenderNode(k), "keys must be plain names", key_mark, from_override_);
      continue;
    }
    const std::string name = k.Scalar();
    const auto [slot, fresh] = index_.try_emplace(name, entries_.size());
    if (!fresh) {
      const int first_line = ToLine(entries_[slot->second].key_mark);
      ctx_.Add(JoinKey(prefix_, name), RenderNode(value),
               first_line > 0 ? "duplicate key (first given at line " + std::to_string(first_line) + ")"
                              : std::string("duplicate key"),
               key_mark, from_override_);
      continue;
    }
    entries_.push_back({name, key_mark, value, false});
  }
}

YamlLoadVisitor::Slot YamlLoadVisitor::Take(std::string_view name) {
  known_.emplace_back(name);
  Slot s;
  s.path = JoinKey(prefix_, name);
  const auto found = index_.find(std::string(name));
  MapEntry* e = found == index_.end() ? nullptr : &entries_[found->second];
  if (e != nullptr) e->used = true;
  if (const OverrideValue* o = ctx_.FindOverride(s.path); o != nullptr) {
    s.present = true;
    s.node = o->node;
    s.from_override = true;
  } else if (e != nullptr) {
    s.present = true;
    s.node = e->value;
    s.from_override = from_override_;
    // A null value has no useful mark of its own (yaml-cpp points past the line): use the key.
    s.mark = (s.from_override || e->value.IsNull() || e->value.Mark().is_null()) ? e->key_mark : e->value.Mark();
  }
  if (s.present) ctx_.given.insert(s.path);
  if (s.present && !s.from_override) ctx_.NotePosition(s.path, s.mark, s.node);
  return s;
}

YamlLoadVisitor::Slot YamlLoadVisitor::Element(const Slot& parent, const YAML::Node& elem, std::size_t index) const {
  Slot s;
  s.present = true;
  s.node = elem;
  s.from_override = parent.from_override;
  s.path = parent.path + "[" + std::to_string(index) + "]";
  s.mark = (s.from_override || elem.IsNull() || elem.Mark().is_null()) ? parent.mark : elem.Mark();
  if (!s.from_override) ctx_.NotePosition(s.path, s.mark, s.node);
  return s;
}

void YamlLoadVisitor::Report(const Slot& s, std::string value, std::string allowed) {
  ctx_.Add(s.path, std::move(value), std::move(allowed), s.mark, s.from_override);
}

bool YamlLoadVisitor::ReadNumber(const Slot& s, const FieldInfo& info, double& out) {
  if (s.node.IsNull()) {
    Report(s, "", "missing value; expected " + WithBounds("a number", info.bounds, info.unit));
    return false;
  }
  if (!s.node.IsScalar() || !IsPlain(s.node)) {
    Report(s, RenderNode(s.node), WithBounds("a number", info.bounds, info.unit));
    return false;
  }
  double x = 0.0;
  switch (ParseDouble(s.node.Scalar(), x)) {
    case NumberParse::kNotNumber:
      Report(s, RenderNode(s.node), WithBounds("a number", info.bounds, info.unit));
      return false;
    case NumberParse::kNotFinite:
      Report(s, RenderNode(s.node), WithBounds("a finite number", info.bounds, info.unit));
      return false;
    case NumberParse::kOk: break;
  }
  if (!info.bounds.Contains(x)) {
    std::string allowed = DescribeBounds(info.bounds, info.unit);
    if (!info.bounds.basis.empty()) allowed += Cat({" (range: ", info.bounds.basis, ", docs/scenario.md)"});
    Report(s, RenderNode(s.node), std::move(allowed));
    return false;
  }
  out = x;
  return true;
}

template <int N>
bool YamlLoadVisitor::ReadFixed(const Slot& s, const FieldInfo& info, Eigen::Matrix<double, N, 1>& out) {
  const std::string what = "a sequence of " + std::to_string(N) + " numbers";
  if (!s.node.IsSequence() || s.node.size() != static_cast<std::size_t>(N)) {
    Report(s, RenderNode(s.node), s.node.IsNull() ? "missing value; expected " + what : what);
    return false;
  }
  Eigen::Matrix<double, N, 1> v = out;
  bool ok = true;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    double x = 0.0;
    if (ReadNumber(Element(s, s.node[i], i), info, x)) {
      v[static_cast<Eigen::Index>(i)] = x;
    } else {
      ok = false;
    }
  }
  if (ok) out = v;
  return ok;
}

template <int N>
void YamlLoadVisitor::ReadFixedList(const Slot& s, const FieldInfo& info, const char* what,
                                    std::vector<Eigen::Matrix<double, N, 1>>& out) {
  if (!s.node.IsSequence()) {
    Report(s, RenderNode(s.node),
           s.node.IsNull() ? Cat({"missing value; expected a sequence of ", what, " ([] for none)"})
                           : Cat({"a sequence of ", what}));
    return;
  }
  std::vector<Eigen::Matrix<double, N, 1>> v(s.node.size(), Eigen::Matrix<double, N, 1>::Zero());
  bool ok = true;
  for (std::size_t i = 0; i < v.size(); ++i) ok = ReadFixed<N>(Element(s, s.node[i], i), info, v[i]) && ok;
  if (ok) out = std::move(v);
}

bool YamlLoadVisitor::ReadEnumIndex(const Slot& s, const std::vector<std::string_view>& names, std::size_t& index) {
  std::string allowed = "one of: ";
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k > 0) allowed += ", ";
    allowed += names[k];
  }
  if (s.node.IsScalar()) {
    const auto it = std::find(names.begin(), names.end(), s.node.Scalar());
    if (it != names.end()) {
      index = static_cast<std::size_t>(it - names.begin());
      return true;
    }
  }
  Report(s, RenderNode(s.node), s.node.IsNull() ? "missing value; expected " + allowed : allowed);
  return false;
}

void YamlLoadVisitor::Field(std::string_view name, double& x, const FieldInfo& info) {
  Slot s = Take(name);
  if (s.present) ReadNumber(s, info, x);
}

void YamlLoadVisitor::Angle(std::string_view name, double& radians, const FieldInfo& info) {
  Slot s = Take(name);
  double deg = 0.0;
  if (s.present && ReadNumber(s, info, deg)) radians = DegToRad(deg);
}

void YamlLoadVisitor::Field(std::string_view name, int& x, const FieldInfo& info) {
  Slot s = Take(name);
  if (!s.present) return;
  const std::string allowed = WithBounds("an integer", info.bounds, info.unit);
  long long n = 0;
  if (s.node.IsNull()) {
    Report(s, "", "missing value; expected " + allowed);
  } else if (!s.node.IsScalar() || !IsPlain(s.node) || !ParseInteger(s.node.Scalar(), n) ||
             n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max()) {
    Report(s, RenderNode(s.node), allowed);
  } else if (!info.bounds.Contains(static_cast<double>(n))) {
    Report(s, RenderNode(s.node), DescribeBounds(info.bounds, info.unit));
  } else {
    x = static_cast<int>(n);
  }
}

void YamlLoadVisitor::Field(std::string_view name, bool& x, const FieldInfo&) {
  Slot s = Take(name);
  if (!s.present) return;
  if (s.node.IsScalar() && IsPlain(s.node) && (s.node.Scalar() == "true" || s.node.Scalar() == "false")) {
    x = s.node.Scalar() == "true";
  } else {
    Report(s, RenderNode(s.node), s.node.IsNull() ? "missing value; expected true or false" : "true or false");
  }
}

void YamlLoadVisitor::Field(std::string_view name, std::string& x, const FieldInfo&) {
  Slot s = Take(name);
  if (!s.present) return;
  if (s.node.IsScalar()) {
    x = s.node.Scalar();
  } else {
    Report(s, RenderNode(s.node), s.node.IsNull() ? "missing value; expected a string (\"\" for empty)" : "a string");
  }
}

void YamlLoadVisitor::Field(std::string_view name, Vec3& x, const FieldInfo& info) {
  Slot s = Take(name);
  if (s.present) ReadFixed<3>(s, info, x);
}

void YamlLoadVisitor::Field(std::string_view name, std::vector<Vec3>& x, const FieldInfo& info) {
  Slot s = Take(name);
  if (s.present) ReadFixedList<3>(s, info, "[x, y, z] triples", x);
}

void YamlLoadVisitor::Field(std::string_view name, std::vector<Vec4>& x, const FieldInfo& info) {
  Slot s = Take(name);
  if (s.present) ReadFixedList<4>(s, info, "rows of 4 numbers", x);
}

void YamlLoadVisitor::Field(std::string_view name, std::vector<double>& x, const FieldInfo& info) {
  Slot s = Take(name);
  if (!s.present) return;
  if (!s.node.IsSequence()) {
    Report(s, RenderNode(s.node),
           s.node.IsNull() ? "missing value; expected a sequence of numbers ([] for none)" : "a sequence of numbers");
    return;
  }
  std::vector<double> v(s.node.size(), 0.0);
  bool ok = true;
  for (std::size_t i = 0; i < v.size(); ++i) ok = ReadNumber(Element(s, s.node[i], i), info, v[i]) && ok;
  if (ok) x = std::move(v);
}

void YamlLoadVisitor::Finish() {
  for (const MapEntry& e : entries_) {
    if (e.used) continue;
    // The report lists 100 problems: past 1000 the "did you mean" search is not worth its time.
    ctx_.Add(JoinKey(prefix_, e.key), RenderNode(e.value),
             ctx_.size() < 1000 ? UnknownKeyText(e.key, known_) : std::string("unknown key"), e.key_mark,
             from_override_);
  }
}

}  // namespace swan::io_internal
