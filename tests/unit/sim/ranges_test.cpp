// Every numeric scenario key has a finite physical range (swan/common/ranges.hpp), and a scenario
// with any key at either end of its range is either refused with a ConfigError or runs with every
// output finite: telemetry rows, metrics and summary.json (issue 18, class 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swan/common/error.hpp"
#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/io/run_output.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/step.hpp"
#include "unit/sim/sim_test_util.hpp"

namespace swan {
namespace {

/// One numeric key and the shape its value takes in --set.
struct NumericKey {
  std::string path;
  Bounds bounds;
  std::string_view range_source;  ///< the key's own reason for its range (FieldInfo::range_source)
  enum class Shape { kScalar, kInteger, kTriple, kTripleList, kRowList, kList } shape;
};

/// Visitor that lists every numeric key with its bounds (in the YAML unit: degrees for angles).
class NumericKeys {
 public:
  NumericKeys(std::vector<NumericKey>& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  void Field(std::string_view n, double&, const FieldInfo& i) { Add(n, i, NumericKey::Shape::kScalar); }
  void Field(std::string_view n, int&, const FieldInfo& i) { Add(n, i, NumericKey::Shape::kInteger); }
  void Field(std::string_view, bool&, const FieldInfo&) {}
  void Field(std::string_view, std::string&, const FieldInfo&) {}
  void Field(std::string_view n, Vec3&, const FieldInfo& i) { Add(n, i, NumericKey::Shape::kTriple); }
  void Field(std::string_view n, std::vector<Vec3>&, const FieldInfo& i) { Add(n, i, NumericKey::Shape::kTripleList); }
  void Field(std::string_view n, std::vector<Vec4>&, const FieldInfo& i) { Add(n, i, NumericKey::Shape::kRowList); }
  void Field(std::string_view n, std::vector<double>&, const FieldInfo& i) { Add(n, i, NumericKey::Shape::kList); }
  void Angle(std::string_view n, double&, const FieldInfo& i) { Add(n, i, NumericKey::Shape::kScalar); }
  template <class E>
  void Enum(std::string_view, E&, std::span<const EnumName<E>>, const FieldInfo&) {}
  template <class Sub>
  void Group(std::string_view n, Sub& sub) {
    NumericKeys child(out_, Path(n));
    sub.Visit(child);
  }

 private:
  std::string Path(std::string_view n) const {
    return prefix_.empty() ? std::string(n) : prefix_ + "." + std::string(n);
  }
  void Add(std::string_view n, const FieldInfo& i, NumericKey::Shape s) {
    out_.push_back({Path(n), i.bounds, i.range_source, s});
  }
  std::vector<NumericKey>& out_;
  std::string prefix_;
};

std::vector<NumericKey> AllNumericKeys() {
  std::vector<NumericKey> keys;
  ScenarioParams p;
  NumericKeys v(keys, "");
  p.Visit(v);
  return keys;
}

/// The override text putting every number of `key` at `x`.
std::string OverrideAt(const NumericKey& key, double x) {
  char num[40];
  std::snprintf(num, sizeof num, key.shape == NumericKey::Shape::kInteger ? "%.0f" : "%.17g", x);
  const std::string v(num);
  const std::string triple = "[" + v + ", " + v + ", " + v + "]";
  switch (key.shape) {
    case NumericKey::Shape::kScalar:
    case NumericKey::Shape::kInteger: return key.path + "=" + v;
    case NumericKey::Shape::kTriple: return key.path + "=" + triple;
    case NumericKey::Shape::kTripleList: return key.path + "=[[0, 0, 0], " + triple + "]";
    case NumericKey::Shape::kRowList: return key.path + "=[[" + v + ", " + v + ", " + v + ", " + v + "]]";
    case NumericKey::Shape::kList: return key.path + "=[" + v + "]";
  }
  return {};
}

/// The two ends of the range, moved inside where the end is open; ±1e300 for an end that is
/// missing (the test above fails then, and this one shows what such a value does).
std::vector<double> Ends(const Bounds& b) {
  const double inf = std::numeric_limits<double>::infinity();
  const double min = std::isfinite(b.min) ? b.min : -1e300;
  const double max = std::isfinite(b.max) ? b.max : 1e300;
  const double lo = b.min_open ? std::nextafter(min, inf) : min;
  const double hi = b.max_open ? std::nextafter(max, -inf) : max;
  return {lo, hi};
}

TEST(Ranges, EveryNumericKeyHasAFiniteRange) {
  const std::vector<NumericKey> keys = AllNumericKeys();
  ASSERT_GT(keys.size(), 200u);
  for (const NumericKey& k : keys) {
    EXPECT_TRUE(std::isfinite(k.bounds.min) && std::isfinite(k.bounds.max))
        << k.path << ": [" << k.bounds.min << ", " << k.bounds.max << "]";
  }
}

TEST(Ranges, EveryNumericKeyStatesWhereItsRangeComesFrom) {
  // Exactly one reason per key: a shared range of swan/common/ranges.hpp (whose entry states why)
  // or a reason of the key's own; docs/scenario.md prints it in its "range from" column.
  const std::vector<NumericKey> keys = AllNumericKeys();
  ASSERT_GT(keys.size(), 200u);
  int shared = 0, own = 0;
  for (const NumericKey& k : keys) {
    const bool has_basis = !k.bounds.basis.empty(), has_own = !k.range_source.empty();
    EXPECT_TRUE(has_basis != has_own) << k.path << ": needs either a shared range (Bounds::basis) or its own "
                                      << "FieldInfo::range_source, not " << (has_basis ? "both" : "neither");
    if (has_basis) {
      const ranges::SharedRange* r = ranges::FindSharedRange(k.bounds.basis);
      ASSERT_NE(r, nullptr) << k.path << ": shared range '" << k.bounds.basis << "' is not in ranges::kSharedRanges";
      EXPECT_GT(r->why.size(), 20u) << r->name;
      ++shared;
    } else if (has_own) {
      EXPECT_GT(k.range_source.size(), 20u) << k.path << ": '" << k.range_source << "' explains nothing";
      ++own;
    }
  }
  std::printf("%zu numeric keys: %d on a shared range, %d with a range of their own\n", keys.size(), shared, own);
}

TEST(Ranges, EveryDivisorOfAFeedForwardHasAPhysicalLowerBound) {
  // The controller divides by these estimates (math.md §4.1, §4.2, §5, §7); just above zero they made
  // the references non-finite (issue 18). Each now has a positive lower bound of its own.
  for (const char* path : {"controller.model.torque_constant", "controller.model.duct_drag", "controller.model.k_t",
                           "controller.vehicle_model.d2x", "controller.vehicle_model.prop_kt"}) {
    const std::vector<NumericKey> keys = AllNumericKeys();
    const auto it = std::find_if(keys.begin(), keys.end(), [&](const NumericKey& k) { return k.path == path; });
    ASSERT_NE(it, keys.end()) << path;
    EXPECT_GE(it->bounds.min, 1e-5) << path;
    EXPECT_THROW(LoadScenarioText("name: t\n", "t", {std::string(path) + "=1e-300"}), ConfigError) << path;
  }
}

TEST(Ranges, EveryKeyAtEitherEndOfItsRangeIsRefusedOrRunsWithEveryOutputFinite) {
  // Three bases so that the mission keys are live: the default open loop (every key), a docking
  // (the keys a closed loop reads) and a path (its own keys and the guidance's).
  struct Base {
    const char* preset;
    std::vector<std::string_view> prefixes;  ///< the keys tried on it ("" = all)
  };
  const Base kBases[] = {{nullptr, {""}},
                         {"fig8_dock_free", {"mission.dock", "controller.", "environment.", "initial.", "vehicle."}},
                         {"fig11_path", {"mission.path", "controller.guidance", "controller.speed"}}};
  int runs = 0, refused = 0, diverged = 0;
  for (const Base& b : kBases) {
    const char* base = b.preset;
    for (const NumericKey& k : AllNumericKeys()) {
      const bool tried = std::any_of(b.prefixes.begin(), b.prefixes.end(),
                                     [&](std::string_view p) { return k.path.rfind(p, 0) == 0; });
      if (!tried) continue;
      for (double x : Ends(k.bounds)) {
        const std::string set = OverrideAt(k, x);
        SCOPED_TRACE(std::string(base ? base : "default") + " --set " + set);
        ScenarioModel m;
        try {
          ScenarioParams p = base ? testing::LoadPreset(base, {set}) : LoadScenarioText("name: t\n", "t", {set});
          m = ScenarioModel::Build(p, "t");
        } catch (const ConfigError&) {
          ++refused;
          continue;
        }
        // At most 1 s of simulated time, or 200 vehicle periods, whatever the duration key says.
        testing::CollectingSink sink;
        Simulation sim(m, &sink);
        for (int i = 0; i < 200 && !sim.done() && sim.time() < 1.0; ++i) sim.Step();
        const RunResult r = sim.Finish();
        ++runs;
        if (r.status == RunStatus::kDiverged) {
          ++diverged;
          EXPECT_FALSE(r.message.empty());
          std::printf("[ info ] diverged: %s --set %s: %s\n", base ? base : "default", set.c_str(), r.message.c_str());
        }
        for (const TelemetryRow& row : sink.rows) {
          for (double v : row) ASSERT_TRUE(std::isfinite(v)) << "a telemetry value is " << v;
        }
        for (const Metric& mt : r.metrics) EXPECT_TRUE(std::isfinite(mt.value)) << mt.name;
        const std::string json = SummaryJson(m, r, "t.yaml");
        EXPECT_EQ(json.find("null"), std::string::npos) << json;
        EXPECT_EQ(json.find("NaN"), std::string::npos) << json;
      }
    }
  }
  std::printf("ends of ranges: %d runs (%d diverged), %d refused\n", runs, diverged, refused);
  EXPECT_GT(runs, 500);
}

}  // namespace
}  // namespace swan
