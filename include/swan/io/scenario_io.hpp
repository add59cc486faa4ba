#pragma once
/// Scenario files in and out (swan::io). yaml-cpp stays private to the library: this header only
/// declares the entry points; they are defined in src/io/scenario_io.cpp by instantiating the
/// generic visitors of src/io/yaml_load_internal.hpp and src/io/yaml_write_internal.hpp.
#include <cstddef>
#include <string>
#include <vector>

namespace swan {

struct ScenarioParams;

/// Limits on what the loader accepts (docs/reliability.md "Limits"). They are checked while the
/// text streams through the YAML event parser, before any node tree is built, so a refused file
/// costs one linear pass and no more memory than its text.
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{4} << 20;  ///< file size: 4 MiB
inline constexpr int kMaxScenarioNesting = 16;                          ///< collections inside collections
inline constexpr std::size_t kMaxScenarioListLength = 10'000;           ///< elements of one sequence
inline constexpr std::size_t kMaxScenarioMappingKeys = 1'000;           ///< keys of one mapping
inline constexpr std::size_t kMaxScenarioNodes = 100'000;               ///< scalars and collections in all

/// Loads a scenario file strictly (unknown keys, wrong types, NaN/inf, out-of-range values are
/// errors; missing keys keep the paper's defaults), then applies `overrides` ("key.path=value",
/// the value a YAML scalar or flow sequence such as "[1, 2, 3]"). Angles are degrees in the file.
/// Throws ConfigError listing every violation (file, line, column, key, value, what is allowed);
/// violations that come only from overrides name the file "<--set>".
ScenarioParams LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides);

/// Same as LoadScenarioFile for YAML text already in memory; messages name `name_for_messages`.
ScenarioParams LoadScenarioText(const std::string& text, const std::string& name_for_messages,
                                const std::vector<std::string>& overrides);

/// scenario.resolved.yaml: every key with its value (angles in degrees, enums by name). Loading
/// it gives back exactly the same ScenarioParams (doubles bit for bit).
std::string WriteResolvedYaml(const ScenarioParams& params);

/// Markdown table (header + one row per key: key, unit, default, allowed, range from, source, doc)
/// for docs/scenario.md.
std::string ScenarioKeyReference();

/// Markdown table of the shared physical ranges (name, bound, why) for docs/scenario.md.
std::string ScenarioRangeReference();

}  // namespace swan

namespace swan {

class ConfigError;
struct ScenarioModel;

/// Violations found after loading (by ScenarioModel::Build: wrist geometry, plant consistency,
/// rates, mission feasibility) carry a key but no line. This fills in the line and column of
/// every key that appears in `yaml_text` and returns the annotated error.
ConfigError AnnotateLines(const ConfigError& e, const std::string& yaml_text);

/// The text of a scenario file, read with the loader's checks and messages (a directory, an
/// unreadable file, more than the largest scenario allowed): throws ConfigError naming the file.
std::string ReadScenarioFile(const std::string& path);

/// Loads a scenario file with overrides and builds its models; every violation (of the file or
/// of the models) is reported in one ConfigError with file and line where the key was written.
ScenarioModel LoadAndBuildScenario(const std::string& path, const std::vector<std::string>& overrides);

/// The same for YAML text in memory (messages name `name_for_messages`).
ScenarioModel LoadAndBuildScenarioText(const std::string& text, const std::string& name_for_messages,
                                       const std::vector<std::string>& overrides);

}  // namespace swan
