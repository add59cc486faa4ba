#pragma once
/// Strict YAML loading of any parameter struct T that has `template <class V> void Visit(V&)`
/// (the protocol of swan/common/params.hpp). Internal to swan::io: yaml-cpp types appear here and
/// must never reach an installed header.
///
/// The public API of swan/io/scenario_io.hpp (src/io/scenario_io.cpp) is LoadYamlFile and
/// LoadYamlText instantiated for ScenarioParams; a built-in preset with `--set` on top is
/// `ApplyOverrides(overrides, p)` on the preset's params. The text checks before any key is read
/// (size, encoding, documents, limits) are in yaml_document.cpp, the visitor in yaml_load.cpp.
///
/// Rules (docs/reliability.md): a missing key keeps the struct's value (the default); unknown
/// keys, wrong types, null values, NaN/inf, out-of-range values, integers written with a fraction,
/// bools other than true/false, duplicate keys and syntax errors are violations; every violation
/// is collected and one swan::ConfigError lists them all. Angles are degrees in the file (bounds
/// in degrees) and radians in the struct.
#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "io/params_text_internal.hpp"
#include "swan/common/error.hpp"
#include "swan/common/params.hpp"
#include "swan/common/types.hpp"

namespace swan::io_internal {

// ---- the key schema of a params struct -----------------------------------------------------

/// One key of a params struct: a leaf (a value) or a group (a nested mapping).
struct KeyEntry {
  std::string path;
  bool group{false};
};

/// Visitor that lists every key path of a struct (groups included, in declaration order).
class KeyCollector {
 public:
  explicit KeyCollector(std::vector<KeyEntry>& out, std::string prefix = {}) : out_(out), prefix_(std::move(prefix)) {}
  template <class X>
  void Field(std::string_view name, X&, const FieldInfo&) {
    Add(name, false);
  }
  void Angle(std::string_view name, double&, const FieldInfo&) { Add(name, false); }
  template <class E>
  void Enum(std::string_view name, E&, std::span<const EnumName<E>>, const FieldInfo&) {
    Add(name, false);
  }
  template <class Sub>
  void Group(std::string_view name, Sub& sub) {
    Add(name, true);
    KeyCollector child(out_, JoinKey(prefix_, name));
    sub.Visit(child);
  }

 private:
  void Add(std::string_view name, bool group) { out_.push_back({JoinKey(prefix_, name), group}); }
  std::vector<KeyEntry>& out_;
  std::string prefix_;
};

/// Every key path of T, in declaration order.
template <class T>
std::vector<KeyEntry> CollectKeys(const T& params) {
  std::vector<KeyEntry> out;
  T copy = params;  // Visit is non-const by protocol
  KeyCollector collector(out);
  copy.Visit(collector);
  return out;
}

// ---- shared state of one load ----------------------------------------------------------------

/// Which keys a load saw explicitly (file or --set); every other key kept its default.
struct LoadReport {
  std::set<std::string> given_keys;  ///< dotted paths (groups and leaves) given in the file or by --set
  /// 1-based (line, column) of every value written in the file, by key path, elements included
  /// ("vehicle.cg[1]"). For checks after loading (model Build) that want to point at a line.
  std::map<std::string, std::pair<int, int>> positions;
  /// The value as written (RenderNode) of every key in `positions`, for the same checks.
  std::map<std::string, std::string> texts;
};

/// One `--set key.path=value`, parsed.
struct OverrideValue {
  YAML::Node node;
  std::string value_text;
};

/// Collects violations of one load and holds the parsed overrides.
class LoadContext {
 public:
  /// Records a violation; marks from yaml-cpp are 0-based, Violation wants 1-based (0 unknown).
  void Add(std::string key, std::string value, std::string allowed, const YAML::Mark& mark, bool from_override);
  bool empty() const { return violations_.empty(); }
  std::size_t size() const { return violations_.size(); }
  /// Throws ConfigError when any violation was recorded. The file is `file_name`, or "<--set>"
  /// when every violation comes from an override; override violations in a file report are
  /// tagged "(from --set)".
  void ThrowIfAny(const std::string& file_name) const;

  std::vector<std::pair<std::string, OverrideValue>> overrides;  ///< later entries win
  std::set<std::string> given;
  std::map<std::string, std::pair<int, int>> positions;
  std::map<std::string, std::string> texts;

  /// Remembers where the value of `path` was written and how (ignored for null marks).
  void NotePosition(const std::string& path, const YAML::Mark& mark, const YAML::Node& value);

  const OverrideValue* FindOverride(const std::string& path) const;

 private:
  struct Entry {
    Violation v;
    bool from_override;
  };
  std::vector<Entry> violations_;
};

/// Parses `key.path=value` strings against the schema; unknown keys and unparsable values are
/// violations (from_override). Later duplicates replace earlier ones.
void ParseOverrides(const std::vector<std::string>& overrides, const std::vector<KeyEntry>& keys, LoadContext& ctx);

/// Parses a whole document. Returns false (with violations recorded) when there is nothing to
/// visit: syntax error, binary data, empty file, several documents, top level not a mapping.
bool ParseDocument(std::string_view text, LoadContext& ctx, YAML::Node& root);

/// Reads a scenario file; throws ConfigError naming the file when it cannot be read.
std::string ReadTextFile(const std::string& path);

/// Short rendering of a node for messages: the scalar as written ("\"3\"" when quoted),
/// "[1, 2]" for short sequences of scalars, "{...}" / "[...]" otherwise.
std::string RenderNode(const YAML::Node& node);

// ---- the loading visitor ---------------------------------------------------------------------

/// Visits one mapping level. Lookups check the --set overrides first, then the file's mapping.
class YamlLoadVisitor {
 public:
  /// Marks the visitor that stores values into the struct: a Visit() may react to a value as soon
  /// as it is read (SensorParams applies its profile before the keys that override it).
  static constexpr bool kLoadsValues = true;

  /// `map` may be null (group absent from the file): then only overrides and defaults apply.
  YamlLoadVisitor(LoadContext& ctx, std::string prefix, const YAML::Node* map, bool from_override);

  void Field(std::string_view name, double& x, const FieldInfo& info);
  void Field(std::string_view name, int& x, const FieldInfo& info);
  void Field(std::string_view name, bool& x, const FieldInfo& info);
  void Field(std::string_view name, std::string& x, const FieldInfo& info);
  void Field(std::string_view name, Vec3& x, const FieldInfo& info);
  void Field(std::string_view name, std::vector<Vec3>& x, const FieldInfo& info);
  void Field(std::string_view name, std::vector<Vec4>& x, const FieldInfo& info);
  void Field(std::string_view name, std::vector<double>& x, const FieldInfo& info);
  void Angle(std::string_view name, double& radians, const FieldInfo& info);

  template <class E>
  void Enum(std::string_view name, E& value, std::span<const EnumName<E>> names, const FieldInfo&) {
    Slot s = Take(name);
    if (!s.present) return;
    std::vector<std::string_view> texts;
    texts.reserve(names.size());
    for (const auto& n : names) texts.push_back(n.name);
    std::size_t index = 0;
    if (ReadEnumIndex(s, texts, index)) value = names[index].value;
  }

  template <class Sub>
  void Group(std::string_view name, Sub& sub) {
    Slot s = Take(name);
    const bool is_map = s.present && s.node.IsMap();
    if (s.present && !is_map) Report(s, RenderNode(s.node), "a mapping");
    YamlLoadVisitor child(ctx_, s.path, is_map ? &s.node : nullptr, s.from_override);
    sub.Visit(child);
    child.Finish();
  }

  /// Reports the keys of this mapping that the struct did not ask for.
  void Finish();

  /// Where a value was found (file or override) and how to point at it in a message.
  struct Slot {
    bool present{false};
    YAML::Node node;
    YAML::Mark mark{YAML::Mark::null_mark()};
    bool from_override{false};
    std::string path;
  };

 private:
  struct MapEntry {
    std::string key;
    YAML::Mark key_mark;
    YAML::Node value;
    bool used{false};
  };

  Slot Take(std::string_view name);
  Slot Element(const Slot& parent, const YAML::Node& elem, std::size_t index) const;
  void Report(const Slot& s, std::string value, std::string allowed);
  bool ReadNumber(const Slot& s, const FieldInfo& info, double& out);
  template <int N>
  bool ReadFixed(const Slot& s, const FieldInfo& info, Eigen::Matrix<double, N, 1>& out);
  template <int N>
  void ReadFixedList(const Slot& s, const FieldInfo& info, const char* what,
                     std::vector<Eigen::Matrix<double, N, 1>>& out);
  bool ReadEnumIndex(const Slot& s, const std::vector<std::string_view>& names, std::size_t& index);

  LoadContext& ctx_;
  std::string prefix_;
  bool from_override_;
  std::vector<MapEntry> entries_;                       ///< in file order, for messages
  std::unordered_map<std::string, std::size_t> index_;  ///< key -> entries_ index: linear loading
  std::vector<std::string> known_;                      ///< names the struct asked for, for "did you mean"
};

// ---- entry points ----------------------------------------------------------------------------

/// Loads YAML text on top of the current values of `params` (they act as defaults), then applies
/// `overrides` ("key.path=value"). Strong guarantee: `params` is unchanged when it throws.
/// Throws ConfigError(name_for_messages or "<--set>", all violations).
template <class T>
void LoadYamlInto(std::string_view text, const std::string& name_for_messages,
                  const std::vector<std::string>& overrides, T& params, LoadReport* report = nullptr) {
  LoadContext ctx;
  ParseOverrides(overrides, CollectKeys(params), ctx);
  YAML::Node root;
  T result = params;
  if (ParseDocument(text, ctx, root)) {
    YamlLoadVisitor v(ctx, "", &root, false);
    result.Visit(v);
    v.Finish();
  }
  ctx.ThrowIfAny(name_for_messages);
  params = std::move(result);
  if (report != nullptr) {
    report->given_keys = std::move(ctx.given);
    report->positions = std::move(ctx.positions);
    report->texts = std::move(ctx.texts);
  }
}

/// Applies only `--set` overrides to `params` (e.g. on a built-in preset).
template <class T>
void ApplyOverrides(const std::vector<std::string>& overrides, T& params, LoadReport* report = nullptr) {
  LoadContext ctx;
  ParseOverrides(overrides, CollectKeys(params), ctx);
  T result = params;
  YamlLoadVisitor v(ctx, "", nullptr, false);
  result.Visit(v);
  v.Finish();
  ctx.ThrowIfAny("<--set>");
  params = std::move(result);
  if (report != nullptr) report->given_keys = std::move(ctx.given);
}

/// T{} (the defaults) with the YAML text and the overrides applied.
template <class T>
T LoadYamlText(std::string_view text, const std::string& name_for_messages, const std::vector<std::string>& overrides,
               LoadReport* report = nullptr) {
  T params{};
  LoadYamlInto(text, name_for_messages, overrides, params, report);
  return params;
}

/// Reads `path` and loads it; messages name the path. Throws ConfigError.
template <class T>
T LoadYamlFile(const std::string& path, const std::vector<std::string>& overrides, LoadReport* report = nullptr) {
  return LoadYamlText<T>(ReadTextFile(path), path, overrides, report);
}

}  // namespace swan::io_internal
