// `swan wrist ik|fk|map`: the wrist kinematics at the human edge (degrees in, JSON/CSV out).
// Exit codes: 0 success, 1 ran but found no solution (FK not converged), 2 bad input. Numbers
// are typed CLI11 options with range validators, so --help shows FLOAT/INT and the allowed range.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "swan/common/error.hpp"
#include "swan/common/format.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan::cli {
namespace {

using nlohmann::json;

constexpr double kMaxMultiTurnDeg = 1e6;  // joint and duct angles: about 2800 turns

/// The flags as CLI11 parsed them: angles in degrees, range-checked by the validators of
/// AddGeometryOptions and AddWristCommand.
struct GeometryFlags {
  double alpha1{45.0}, alpha2{90.0}, tilt_max{35.0};
  int branch{1};
};

struct IkFlags {
  double delta_d{}, delta_r{}, duct{0.0}, roll{0.0};
  bool apply_limit{false};
  GeometryFlags geom;
};

struct FkFlags {
  std::vector<double> theta;
  GeometryFlags geom;
};

struct MapFlags {
  std::string out;
  int steps{12};
  GeometryFlags geom;
};

/// A bad argument: the message is printed by the command and the exit code becomes 2.
struct BadArgument {
  std::string message;
};

std::string Fmt(double x) { return FormatNumber(x, 10); }

/// A finite number in [lo, hi] (CLI::Range alone lets nan through); the message names the value
/// and the unit.
CLI::Validator DegreesIn(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || v < lo || v > hi) {
          return "'" + text + "' must be a number in [" + Fmt(lo) + ", " + Fmt(hi) + "] deg";
        }
        return {};
      },
      "in [" + Fmt(lo) + ", " + Fmt(hi) + "] deg");
}

/// Builds the model from the geometry flags; a ConfigError from Build is reported under the flag
/// that sets the offending key.
WristModel BuildModel(const GeometryFlags& g) {
  WristParams p;
  p.alpha1 = DegToRad(g.alpha1);
  p.alpha2 = DegToRad(g.alpha2);
  p.tilt_max = DegToRad(g.tilt_max);
  p.branch = g.branch;
  try {
    return WristModel::Build(p, "wrist");
  } catch (const ConfigError& e) {
    const Violation& v = e.violations().front();
    std::string flag = v.key;
    if (v.key == "wrist.alpha1_deg") flag = "--alpha1";
    if (v.key == "wrist.alpha2_deg") flag = "--alpha2";
    if (v.key == "wrist.tilt_max_deg") flag = "--tilt-max";
    if (v.key == "wrist.branch") flag = "--branch";
    throw BadArgument{flag + " = " + v.value + ": " + v.allowed};
  }
}

json Geometry(const WristModel& m) {
  return {{"alpha1_deg", RadToDeg(m.params().alpha1)},
          {"alpha2_deg", RadToDeg(m.params().alpha2)},
          {"branch", m.params().branch},
          {"tilt_max_deg", RadToDeg(m.params().tilt_max)},
          {"tilt_usable_deg", RadToDeg(m.tilt_usable())},
          {"tilt_workspace_deg", RadToDeg(m.tilt_workspace())}};
}

json Degrees(const Vec3& v) { return json::array({RadToDeg(v[0]), RadToDeg(v[1]), RadToDeg(v[2])}); }

void AddMeasures(json& j, const SingularityMeasures& s) {
  j["serial"] = s.serial;
  j["parallel"] = s.parallel;
  j["inv_cond"] = s.inv_cond;
  j["inv_cond_warning"] = s.inv_cond < kWristWarnInvCond;
}

void AddGeometryOptions(CLI::App* sub, GeometryFlags& g) {
  sub->add_option("--alpha1", g.alpha1, "proximal arc alpha1 [deg]")
      ->capture_default_str()
      ->check(DegreesIn(0.0, 90.0));
  sub->add_option("--alpha2", g.alpha2, "distal arc alpha2 [deg]")->capture_default_str()->check(DegreesIn(0.0, 180.0));
  sub->add_option("--branch", g.branch, "IK branch, +1 or -1")->capture_default_str()->check(CLI::IsMember({-1, 1}));
  sub->add_option("--tilt-max", g.tilt_max, "cone tilt limit [deg], must lie in the usable workspace")
      ->capture_default_str()
      ->check(DegreesIn(0.0, 90.0));
}

int RunIk(const IkFlags& t) {
  const WristModel m = BuildModel(t.geom);
  Deflection req{DegToRad(t.delta_d), DegToRad(t.delta_r)};
  const double duct = DegToRad(t.duct);
  const double roll = DegToRad(t.roll);
  LimitStatus limit = LimitStatus::kInside;
  const Deflection d = t.apply_limit ? ApplyTiltLimit(m, req, &limit) : req;
  const IkResult ik = SolveThrustIk(m, d, duct, roll);
  const TiltAzimuth ta = ToTiltAzimuth(d);
  const Deflection used = ToDeflection({ik.tilt, ta.azimuth});
  const Mat3 R_sp = ThrustIkOrientation(d, ik.tilt, duct, roll);
  json j;
  j["command"] = "wrist ik";
  j["request"] = {{"delta_d_deg", RadToDeg(req.delta_d)},
                  {"delta_r_deg", RadToDeg(req.delta_r)},
                  {"duct_deg", RadToDeg(duct)},
                  {"roll_deg", RadToDeg(roll)}};
  j["theta_deg"] = Degrees(ik.theta);
  j["q_deg"] = Degrees(MotorCoordinates(m, ik.theta));
  j["theta_home_deg"] = Degrees(m.theta_home());
  j["tilt_request_deg"] = RadToDeg(ToTiltAzimuth(req).tilt);
  j["tilt_deg"] = RadToDeg(ik.tilt);
  j["azimuth_deg"] = RadToDeg(ta.azimuth);
  j["delta_d_deg"] = RadToDeg(used.delta_d);
  j["delta_r_deg"] = RadToDeg(used.delta_r);
  j["limit"] = t.apply_limit ? (limit == LimitStatus::kClamped ? "clamped" : "inside") : "not_applied";
  AddMeasures(j, CalcSingularity(m, ik.theta, R_sp));
  // As swan.wrist.ik: a request the tilt limit changed and the IK then reached is "clamped".
  const bool clamped = limit == LimitStatus::kClamped && ik.status == IkStatus::kOk;
  j["status"] = clamped ? std::string("clamped") : std::string(ToString(ik.status));
  j["geometry"] = Geometry(m);
  std::cout << j.dump(2) << "\n";
  return ik.status == IkStatus::kUnreachable ? 1 : 0;
}

int RunFk(const FkFlags& t) {
  const WristModel m = BuildModel(t.geom);
  if (t.theta.size() != 3) throw BadArgument{"THETA: expected three joint angles [deg]"};
  const Vec3 theta(DegToRad(t.theta[0]), DegToRad(t.theta[1]), DegToRad(t.theta[2]));
  const FkResult fk = SolveFk(m, theta);
  const TiltAzimuth ta = ToTiltAzimuth(fk.deflection);
  json j;
  j["command"] = "wrist fk";
  j["theta_deg"] = Degrees(theta);
  j["q_deg"] = Degrees(MotorCoordinates(m, theta));
  j["delta_d_deg"] = RadToDeg(fk.deflection.delta_d);
  j["delta_r_deg"] = RadToDeg(fk.deflection.delta_r);
  j["duct_deg"] = RadToDeg(fk.duct_angle);
  j["tilt_deg"] = RadToDeg(ta.tilt);
  j["azimuth_deg"] = RadToDeg(ta.azimuth);
  j["residual"] = fk.residual;
  j["iterations"] = fk.iterations;
  if (fk.status != FkStatus::kNotConverged) AddMeasures(j, CalcSingularity(m, theta, fk.R_sp));
  j["status"] = std::string(ToString(fk.status));
  j["geometry"] = Geometry(m);
  std::cout << j.dump(2) << "\n";
  if (fk.status == FkStatus::kNotConverged) {
    std::cerr << "swan wrist fk: no working-mode pose closes all three legs at these joint angles (residual "
              << Fmt(fk.residual) << ")\n";
    return 1;
  }
  return 0;
}

int RunMap(const MapFlags& t) {
  const WristModel m = BuildModel(t.geom);
  const int n = t.steps;
  std::ofstream file;
  if (!t.out.empty()) {
    file.open(t.out);
    if (!file) throw BadArgument{"--out = '" + t.out + "': cannot open the file for writing"};
  }
  std::ostream& os = t.out.empty() ? std::cout : file;
  os << "tilt_deg,azimuth_deg,duct_deg,serial,parallel,inv_cond,status\n";
  struct Min {
    double value{INFINITY}, tilt{}, azimuth{}, duct{};
  } min_serial, min_parallel, min_inv;
  auto track = [](Min& mn, double v, double e, double a, double s) {
    if (v < mn.value) mn = {v, e, a, s};
  };
  char line[160];
  const double tilt_max = m.params().tilt_max;
  for (int i = 0; i < n; ++i) {
    const double eps = tilt_max * i / (n - 1);
    for (int j = 0; j < n; ++j) {
      const double a = kTwoPi * j / n;
      for (int k = 0; k < n; ++k) {
        const double sigma = kTwoPi * k / n;
        const Mat3 R = TiltTorsion(a, eps, sigma);
        const IkResult ik = SolveIk(m, R);
        const SingularityMeasures s = CalcSingularity(m, ik.theta, R);
        std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%s\n", RadToDeg(eps), RadToDeg(a),
                      RadToDeg(sigma), s.serial, s.parallel, s.inv_cond, std::string(ToString(ik.status)).c_str());
        os << line;
        track(min_serial, s.serial, eps, a, sigma);
        track(min_parallel, s.parallel, eps, a, sigma);
        track(min_inv, s.inv_cond, eps, a, sigma);
      }
    }
  }
  os.flush();
  if (!os) throw BadArgument{"--out = '" + t.out + "': writing failed"};
  auto report = [](const char* name, const Min& mn) {
    std::fprintf(stderr, "min %-8s = %.4f at tilt %.2f deg, azimuth %.2f deg, duct %.2f deg\n", name, mn.value,
                 RadToDeg(mn.tilt), RadToDeg(mn.azimuth), RadToDeg(mn.duct));
  };
  std::fprintf(stderr, "swan wrist map: %d x %d x %d poses, tilt 0..%.2f deg (usable %.2f, workspace %.2f deg)\n", n, n,
               n, RadToDeg(tilt_max), RadToDeg(m.tilt_usable()), RadToDeg(m.tilt_workspace()));
  report("serial", min_serial);
  report("parallel", min_parallel);
  report("inv_cond", min_inv);
  return 0;
}

/// Runs one subcommand body, turning bad arguments into a one-line message and exit code 2.
template <class F>
void Guarded(const char* name, int& exit_code, F&& body) {
  try {
    exit_code = body();
  } catch (const BadArgument& e) {
    std::cerr << "swan " << name << ": " << e.message << "\n";
    exit_code = 2;
  }
}

}  // namespace

void AddWristCommand(CLI::App& app, int& exit_code) {
  CLI::App* wrist =
      app.add_subcommand("wrist",
                         "Spherical-wrist kinematics: ik, fk, map (angles in degrees; negative values as --flag=-10 "
                         "or after --)");
  wrist->require_subcommand(1);

  auto ik = std::make_shared<IkFlags>();
  CLI::App* ik_cmd = wrist->add_subcommand("ik", "Joint angles for a thrust direction, duct angle and roll (JSON)");
  ik_cmd->add_option("--delta-d", ik->delta_d, "vertical deflection delta_d [deg]")
      ->required()
      ->check(DegreesIn(-90.0, 90.0));
  ik_cmd->add_option("--delta-r", ik->delta_r, "horizontal deflection delta_r [deg]")
      ->required()
      ->check(DegreesIn(-180.0, 180.0));
  ik_cmd->add_option("--duct", ik->duct, "duct angle sigma [deg], multi-turn")
      ->capture_default_str()
      ->check(DegreesIn(-kMaxMultiTurnDeg, kMaxMultiTurnDeg));
  ik_cmd->add_option("--roll", ik->roll, "body roll to compensate [deg]")
      ->capture_default_str()
      ->check(DegreesIn(-180.0, 180.0));
  ik_cmd->add_flag("--apply-limit", ik->apply_limit, "clamp the request to the cone --tilt-max first");
  AddGeometryOptions(ik_cmd, ik->geom);
  ik_cmd->callback([ik, &exit_code] { Guarded("wrist ik", exit_code, [&] { return RunIk(*ik); }); });

  auto fk = std::make_shared<FkFlags>();
  CLI::App* fk_cmd =
      wrist->add_subcommand("fk", "Thrust direction and duct angle from three absolute joint angles (JSON)");
  fk_cmd->add_option("theta", fk->theta, "THETA1 THETA2 THETA3: absolute joint angles [deg], multi-turn")
      ->expected(3)
      ->required()
      ->check(DegreesIn(-kMaxMultiTurnDeg, kMaxMultiTurnDeg));
  AddGeometryOptions(fk_cmd, fk->geom);
  fk_cmd->callback([fk, &exit_code] { Guarded("wrist fk", exit_code, [&] { return RunFk(*fk); }); });

  auto map = std::make_shared<MapFlags>();
  CLI::App* map_cmd = wrist->add_subcommand("map", "Conditioning over tilt x azimuth x duct angle (CSV)");
  map_cmd->add_option("--out", map->out, "CSV file (default: stdout)");
  map_cmd->add_option("--steps", map->steps, "grid points per axis")->capture_default_str()->check(CLI::Range(2, 100));
  AddGeometryOptions(map_cmd, map->geom);
  map_cmd->callback([map, &exit_code] { Guarded("wrist map", exit_code, [&] { return RunMap(*map); }); });
}

}  // namespace swan::cli
