// Every parameter block declares keys with docs and sources, and its defaults lie in its bounds.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "swan/control/attitude.hpp"
#include "swan/control/autopilot.hpp"

namespace swan {
namespace {

struct CheckingVisitor {
  std::string prefix;
  std::set<std::string> keys;
  std::vector<std::string> problems;
  void Check(std::string_view name, const FieldInfo& f, bool in_bounds) {
    const std::string key = prefix + std::string(name);
    if (!keys.insert(key).second) problems.push_back(key + ": duplicate key");
    if (f.doc.empty()) problems.push_back(key + ": no doc");
    if (f.source.empty()) problems.push_back(key + ": no source");
    if (!in_bounds) problems.push_back(key + ": default out of bounds");
  }
  void Field(std::string_view n, double& x, const FieldInfo& f) { Check(n, f, f.bounds.Contains(x)); }
  void Angle(std::string_view n, double& x, const FieldInfo& f) {
    if (!n.ends_with("_deg")) problems.push_back(std::string(n) + ": angle key without _deg");
    Check(n, f, f.bounds.Contains(RadToDeg(x)));
  }
  void Field(std::string_view n, int& x, const FieldInfo& f) { Check(n, f, f.bounds.Contains(x)); }
  void Field(std::string_view n, bool&, const FieldInfo& f) { Check(n, f, true); }
  void Field(std::string_view n, std::string&, const FieldInfo& f) { Check(n, f, true); }
  void Field(std::string_view n, Vec3& x, const FieldInfo& f) {
    Check(n, f, f.bounds.Contains(x.x()) && f.bounds.Contains(x.y()) && f.bounds.Contains(x.z()));
  }
  void Field(std::string_view n, std::vector<Vec3>&, const FieldInfo& f) { Check(n, f, true); }
  void Field(std::string_view n, std::vector<double>&, const FieldInfo& f) { Check(n, f, true); }
  template <class E>
  void Enum(std::string_view n, E& e, std::span<const EnumName<E>> names, const FieldInfo& f) {
    bool found = false;
    for (const auto& nm : names) found = found || nm.value == e;
    Check(n, f, found);
  }
  template <class Sub>
  void Group(std::string_view n, Sub& s) {
    const std::string saved = prefix;
    prefix += std::string(n) + ".";
    s.Visit(*this);
    prefix = saved;
  }
};

template <class P>
CheckingVisitor VisitAll(P p, const char* root) {
  CheckingVisitor v;
  v.Group(root, p);
  return v;
}

TEST(GuidanceParams, EveryKeyHasDocSourceAndADefaultInsideItsBounds) {
  for (const CheckingVisitor& v :
       {VisitAll(AttitudeParams{}, "controller.attitude"), VisitAll(SpeedParams{}, "controller.speed"),
        VisitAll(GuidanceParams{}, "controller.guidance"), VisitAll(MissionParams{}, "mission"),
        VisitAll(VehicleModelParams{}, "controller.vehicle_model")}) {
    EXPECT_TRUE(v.problems.empty()) << v.problems.front();
    EXPECT_GT(v.keys.size(), 3u);
  }
  const CheckingVisitor m = VisitAll(MissionParams{}, "mission");
  EXPECT_TRUE(m.keys.count("mission.dock.final_heading_deg"));
  EXPECT_TRUE(m.keys.count("mission.path.helix.climb_per_turn"));
}

TEST(GuidanceParams, PaperPresetCarriesThePapersGainsInBothBlocks) {
  const AttitudeParams p = AttitudeParams::Paper();
  for (const AttitudeBlockParams& b : {p.heading, p.pitch}) {
    EXPECT_EQ(b.t1, 0.02);
    EXPECT_EQ(b.t2, 0.06);
    EXPECT_EQ(b.k_y, 10.0);
  }
  // The paper's values lie inside the bounds the block declares, and keep its docs and sources.
  const CheckingVisitor v = VisitAll(p, "controller.attitude");
  EXPECT_TRUE(v.problems.empty()) << v.problems.front();
  EXPECT_EQ(v.keys, VisitAll(AttitudeParams{}, "controller.attitude").keys);
}

}  // namespace
}  // namespace swan
