// Gain design of the drive servo against margin targets (docs/analysis.md §9.2, math.md §12.8).
#include "swan/analysis/servo_tune.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "margins_json_internal.hpp"
#include "swan/analysis/servo_loop.hpp"
#include "swan/common/format.hpp"

namespace swan {
namespace {

/// Excess above which a target counts as met with room, and the weight of the distance from the
/// scenario's gains (math.md §12.8). Smaller room than the attitude design's 0.2: with the
/// bandwidth floor the phase is bought by moving the derivative zero down, which lowers k_y, the
/// servo's stiffness against friction at low frequency; more room would cost more of it.
constexpr double kExcessCap = 0.05;
constexpr double kStayNear = 0.01;

struct Problem {
  StateSpace motor;  ///< the sampled drive (ScenarioSampledMotor)
  ServoParams base;  ///< the scenario's servo parameters (t_i, t_f kept)
  ServoTuneTargets targets;
  std::array<double, 2> start{};  ///< log(k_y, t_d) of the scenario's gains
  double crossover_floor{0.0};
  bool full_grid{false};
  int evaluations{0};
};

ServoParams GainsOf(const Problem& pr, const std::array<double, 2>& x) {
  ServoParams p = pr.base;
  p.k_y = std::exp(x[0]);
  p.t_d = std::exp(x[1]);
  return p;
}

/// The search's coarser grid: 100 points a decade, four decades below the Nyquist frequency.
MarginOptions Grid(const Problem& pr) {
  if (pr.full_grid) return {};
  const double nyquist = 3.14159265358979323846 / pr.motor.dt;
  return {.omega_min = 1e-4 * nyquist, .omega_max = nyquist, .points_per_decade = 100};
}

/// Smallest normalised excess over the targets; below −1 when the closed loop is unstable.
double Excess(const Problem& pr, const ServoParams& p) {
  const StateSpace loop = ServoLoop(pr.motor, p, 1);
  const LoopMargins m = ComputeMargins(loop, Grid(pr));
  if (!m.closed_loop_stable) {
    const Eigen::VectorXcd z = ClosedLoopPoles(loop);
    double worst = 0.0;
    for (Eigen::Index k = 0; k < z.size(); ++k) worst = std::max(worst, std::abs(z[k]) - 1.0);
    return -1.0 - 100.0 * worst;
  }
  const ServoTuneTargets& t = pr.targets;
  double e = std::min({(m.phase_margin_deg - t.pm_min_deg) / std::max(t.pm_min_deg, 1.0),
                       (std::min(m.gain_margin_db, 60.0) - t.gm_min_db) / std::max(t.gm_min_db, 1.0),
                       (std::min(m.delay_margin_samples, 1e3) - t.dm_min_samples) / std::max(t.dm_min_samples, 1.0)});
  const double wc = std::isfinite(m.crossover_rad_s) ? m.crossover_rad_s : 0.0;
  if (pr.crossover_floor > 0.0) e = std::min(e, wc / pr.crossover_floor - 1.0);
  return e;
}

double Cost(Problem& pr, const std::array<double, 2>& x) {
  ++pr.evaluations;
  for (const double v : x) {
    if (!(std::abs(v) < 12.0)) return 1e6;  // gains outside e^±12: refused
  }
  double d2 = 0.0;
  for (int i = 0; i < 2; ++i) d2 += (x[i] - pr.start[i]) * (x[i] - pr.start[i]);
  return -std::min(Excess(pr, GainsOf(pr, x)), kExcessCap) + kStayNear * d2;
}

/// Factors ×1/4 … ×4 of k_y and t_d around the scenario's gains.
std::array<double, 2> Scan(Problem& pr) {
  std::array<double, 2> best = pr.start;
  double best_cost = Cost(pr, best);
  for (int a = -4; a <= 4; ++a) {
    for (int b = -4; b <= 4; ++b) {
      const std::array<double, 2> x{pr.start[0] + 0.3466 * a, pr.start[1] + 0.3466 * b};  // steps of ×√2
      const double c = Cost(pr, x);
      if (c < best_cost) best_cost = c, best = x;
    }
  }
  return best;
}

/// Compass search: a step along ± each axis while it lowers the cost, the step halved otherwise.
std::array<double, 2> Refine(Problem& pr, std::array<double, 2> x) {
  double cost = Cost(pr, x);
  for (double step = 0.17; step > 1e-3;) {
    bool moved = false;
    for (int i = 0; i < 2 && !moved; ++i) {
      for (const double s : {step, -step}) {
        std::array<double, 2> y = x;
        y[i] += s;
        const double c = Cost(pr, y);
        if (c < cost) {
          cost = c, x = y, moved = true;
          break;
        }
      }
    }
    if (!moved) step /= 2.0;
  }
  return x;
}

LoopMargins Margins(const Problem& pr, const ServoParams& p) { return ComputeMargins(ServoLoop(pr.motor, p, 1)); }

/// The unmet targets of the tuned loop, one line each with the value reached.
std::vector<std::string> Unmet(const ServoTuneResult& r, const std::string& drive, const LoopMargins& m) {
  std::vector<std::string> out;
  const ServoTuneTargets& t = r.targets;
  auto fail = [&](const char* what, double value, double want) {
    out.push_back(Printf("%s: %s %.4g, target %.4g (best found)", drive.c_str(), what, value, want));
  };
  if (!m.closed_loop_stable) out.push_back(drive + ": closed loop unstable (best found)");
  if (!(m.phase_margin_deg >= t.pm_min_deg)) fail("phase margin [deg]", m.phase_margin_deg, t.pm_min_deg);
  if (!(m.gain_margin_db >= t.gm_min_db)) fail("gain margin [dB]", m.gain_margin_db, t.gm_min_db);
  if (!(m.delay_margin_samples >= t.dm_min_samples))
    fail("delay margin [samples]", m.delay_margin_samples, t.dm_min_samples);
  if (r.crossover_floor > 0.0 && !(m.crossover_rad_s >= r.crossover_floor && std::isfinite(m.crossover_rad_s)))
    fail("crossover [rad/s] (bandwidth floor)", m.crossover_rad_s, r.crossover_floor);
  return out;
}

}  // namespace

ServoTuneResult TuneServo(const ScenarioModel& model, const ServoTuneTargets& targets) {
  ServoTuneResult r;
  r.targets = targets;
  r.before = model.params.controller.tvc.servo;
  Problem pr{.motor = ScenarioSampledMotor(model), .base = r.before, .targets = targets};
  // Without derivative action (t_d = 0) the search starts from t_d = 10 t_f (tvc_params.hpp).
  pr.start = {std::log(r.before.k_y), std::log(r.before.t_d > 0.0 ? r.before.t_d : 10.0 * r.before.t_f)};
  const double wc0 = Margins(pr, r.before).crossover_rad_s;
  pr.crossover_floor = std::isfinite(wc0) ? targets.crossover_keep * wc0 : 0.0;
  r.crossover_floor = pr.crossover_floor;
  pr.full_grid = true;
  // Gains that already hold every target are kept: the search would trade them for room nobody asked for.
  r.kept = Excess(pr, r.before) >= 0.0;
  std::array<double, 2> x = pr.start;
  if (!r.kept) {
    pr.full_grid = false;
    const std::array<double, 2> scanned = Scan(pr);
    x = Refine(pr, scanned);
    // The coarse grid can miss close crossings: the three candidates are judged again on the full one.
    pr.full_grid = true;
    double best = Cost(pr, x);
    for (const std::array<double, 2>& y : {scanned, pr.start}) {
      const double c = Cost(pr, y);
      if (c < best) best = c, x = y;
    }
  }
  r.tuned = r.kept ? r.before : GainsOf(pr, x);
  r.evaluations = pr.evaluations;
  ScenarioModel tuned = model;
  tuned.params.controller.tvc.servo = r.tuned;
  const std::vector<LoopReport> before = ServoLoopReports(model), after = ServoLoopReports(tuned);
  for (std::size_t k = 0; k < before.size(); ++k) {
    if (before[k].delay_samples != 1) continue;
    r.drives.push_back({.name = before[k].name, .before = before[k].margins, .after = after[k].margins});
    for (const std::string& why : Unmet(r, before[k].name, after[k].margins)) r.unmet.push_back(why);
  }
  return r;
}

std::string TunedServoYaml(const ServoParams& p) {
  return Printf("  servo: {k_y: %s, t_d: %s, t_i: %s}\n", FormatShortest(p.k_y).c_str(), FormatShortest(p.t_d).c_str(),
                FormatShortest(p.t_i).c_str());
}

std::vector<std::string> TunedServoOverrides(const ServoParams& p) {
  return {"controller.servo.k_y=" + FormatShortest(p.k_y), "controller.servo.t_d=" + FormatShortest(p.t_d),
          "controller.servo.t_i=" + FormatShortest(p.t_i)};
}

std::string AddServoToTuneJson(const std::string& tune_json, const ServoTuneResult& r) {
  using analysis_internal::MarginsJson;
  nlohmann::json j = nlohmann::json::parse(tune_json);
  auto gains = [](const ServoParams& p) {
    return nlohmann::json{{"k_y", p.k_y}, {"t_d", p.t_d}, {"t_i", p.t_i}, {"t_f", p.t_f}};
  };
  nlohmann::json drives = nlohmann::json::array();
  for (const ServoDriveMargins& d : r.drives)
    drives.push_back({{"name", d.name}, {"before", MarginsJson(d.before)}, {"after", MarginsJson(d.after)}});
  const ServoTuneTargets& t = r.targets;
  j["servo"] = {{"targets",
                 {{"phase_margin_min_deg", t.pm_min_deg},
                  {"gain_margin_min_db", t.gm_min_db},
                  {"delay_margin_min_samples", t.dm_min_samples},
                  {"crossover_keep_ratio", t.crossover_keep},
                  {"crossover_floor_rad_s", r.crossover_floor}}},
                {"loop", "the drive servo broken at the amplifier voltage, one-sample delay (docs/analysis.md §8)"},
                {"gains_before", gains(r.before)},
                {"gains", gains(r.tuned)},
                {"drives", drives},
                {"met", r.met()},
                {"unmet", r.unmet},
                {"gains_kept", r.kept},
                {"evaluations", r.evaluations}};
  j["met"] = j["met"].get<bool>() && r.met();
  for (const std::string& o : TunedServoOverrides(r.tuned)) j["overrides"].push_back(o);
  return j.dump(2) + "\n";
}

}  // namespace swan
