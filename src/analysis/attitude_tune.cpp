// Gain design of the attitude blocks against margin targets (docs/analysis.md §9, math.md §12.6).
#include "swan/analysis/attitude_tune.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <utility>

#include "margins_json_internal.hpp"
#include "swan/analysis/attitude_loops.hpp"
#include "swan/analysis/attitude_margins.hpp"
#include "swan/analysis/trim.hpp"
#include "swan/analysis/vehicle_linear.hpp"
#include "swan/common/bounds_check.hpp"
#include "swan/common/format.hpp"

namespace swan {
namespace {

/// One speed of the schedule: the linearised vehicle and the schedule factor at its trim thrust,
/// with the scenario's cap (before) and the tuned one (factor); the bandwidth floor of the axis.
struct SpeedPoint {
  double speed{0.0};
  double thrust{0.0};  ///< trim thrust [N]
  LinearModel vehicle;
  double factor_before{1.0};
  double factor{1.0};
  double crossover_floor{0.0};  ///< [rad/s], 0 = none (TuneTargets::crossover_keep)
};

struct Problem {
  std::vector<SpeedPoint> points;
  AttitudeAxis axis{AttitudeAxis::kHeading};
  TuneTargets targets;
  double period{0.01};
  AttitudeBlockParams base;       ///< t_f and output_max kept from the scenario
  std::array<double, 3> start{};  ///< log(t1, t2, k_y) of the scenario's gains
  bool full_grid{false};          ///< margins on the default grid (the final choice) or the search's
  int evaluations{0};
};

/// The loop exactly as AttitudeLoopReports builds it (with the one-sample delay).
LoopMargins Evaluate(const SpeedPoint& p, AttitudeAxis axis, AttitudeBlockParams gains, double period,
                     const MarginOptions& options = {}) {
  gains.k_y *= p.factor;
  const LoopTiming timing{
      .sample_time = period, .servo_lag = kAttitudeServoLag, .one_sample_delay = true, .delay = 0.0};
  return ComputeMargins(AttitudeOpenLoop(p.vehicle, axis, gains, timing), options);
}

/// The search's coarser frequency grid (100 points a decade, four decades below Nyquist); the
/// result is judged on the default grid of AttitudeLoopReports.
MarginOptions SearchGrid(double period) {
  const double nyquist = 3.14159265358979323846 / period;
  return {.omega_min = 1e-4 * nyquist, .omega_max = nyquist, .points_per_decade = 100};
}

/// Excess above which every target counts as met with room (math.md §12.6), and the weight of
/// the distance from the start that picks, among such gains, those nearest the pole placement.
constexpr double kExcessCap = 0.2;
constexpr double kStayNear = 0.01;

/// Largest |z| of the closed loop beyond the neutral circle (0 when none).
double UnstableExcess(const SpeedPoint& p, AttitudeAxis axis, AttitudeBlockParams gains, double period) {
  gains.k_y *= p.factor;
  const LoopTiming timing{
      .sample_time = period, .servo_lag = kAttitudeServoLag, .one_sample_delay = true, .delay = 0.0};
  const Eigen::VectorXcd z = ClosedLoopPoles(AttitudeOpenLoop(p.vehicle, axis, gains, timing));
  double worst = 0.0;
  for (Eigen::Index k = 0; k < z.size(); ++k) worst = std::max(worst, std::abs(z[k]) - 1.0);
  return worst;
}

/// Normalised excess of every target at one speed; the smallest of them (math.md §12.6).
double SpeedExcess(const Problem& pr, const SpeedPoint& p, const AttitudeBlockParams& g) {
  const LoopMargins m = Evaluate(p, pr.axis, g, pr.period, pr.full_grid ? MarginOptions{} : SearchGrid(pr.period));
  if (!m.closed_loop_stable) return -1.0 - 100.0 * UnstableExcess(p, pr.axis, g, pr.period);
  const TuneTargets& t = pr.targets;
  double e = std::min({(m.phase_margin_deg - t.pm_min_deg) / t.pm_min_deg,
                       std::min(m.gain_margin_db, 60.0) / t.gm_min_db - 1.0,
                       std::min(m.delay_margin_samples, 1e3) / t.dm_min_samples - 1.0});
  const double wc = std::isfinite(m.crossover_rad_s) ? m.crossover_rad_s : 0.0;
  if (std::abs(p.speed - t.nominal_speed) < 1e-9) e = std::min(e, wc / t.crossover_min - 1.0);
  if (p.crossover_floor > 0.0) e = std::min(e, wc / p.crossover_floor - 1.0);
  return e;
}

AttitudeBlockParams GainsOf(const Problem& pr, const std::array<double, 3>& x) {
  AttitudeBlockParams g = pr.base;
  g.t1 = std::exp(x[0]);
  g.t2 = std::exp(x[1]);
  g.k_y = std::exp(x[2]);
  return g;
}

/// Cost to minimise: minus the worst normalised excess over the speeds.
double Cost(Problem& pr, const std::array<double, 3>& x) {
  ++pr.evaluations;
  for (const double v : x) {
    if (!(std::abs(v) < 12.0)) return 1e6;  // gains outside e^±12: refused
  }
  const AttitudeBlockParams g = GainsOf(pr, x);
  double worst = 1e9;
  for (const SpeedPoint& p : pr.points) worst = std::min(worst, SpeedExcess(pr, p, g));
  if (pr.targets.integral_min_ratio > 0.0)
    worst = std::min(worst, std::exp(x[2] - pr.start[2]) / pr.targets.integral_min_ratio - 1.0);
  double d2 = 0.0;
  for (int i = 0; i < 3; ++i) d2 += (x[i] - pr.start[i]) * (x[i] - pr.start[i]);
  return -std::min(worst, kExcessCap) + kStayNear * d2;
}

/// Coarse scan of factors around the start (the scenario's pole placement).
std::array<double, 3> CoarseScan(Problem& pr, std::array<double, 3> start) {
  std::array<double, 3> best = start;
  double best_cost = Cost(pr, start);
  const std::array<double, 5> f{-1.386, -0.693, 0.0, 0.693, 1.386};  // ×1/4 … ×4
  for (const double a : f) {
    for (const double b : f) {
      for (const double c : f) {
        const std::array<double, 3> x{start[0] + a, start[1] + b, start[2] + c};
        const double cost = Cost(pr, x);
        if (cost < best_cost) best_cost = cost, best = x;
      }
    }
  }
  return best;
}

/// Nelder–Mead (reflection 1, expansion 2, contraction ½, shrink ½) in three dimensions.
std::array<double, 3> NelderMead(Problem& pr, const std::array<double, 3>& start, int iterations) {
  using P = std::array<double, 3>;
  std::array<P, 4> s{start, start, start, start};
  for (int i = 0; i < 3; ++i) s[i + 1][i] += 0.3;
  std::array<double, 4> c{};
  for (int i = 0; i < 4; ++i) c[i] = Cost(pr, s[i]);
  auto along = [](const P& o, const P& w, double t) {
    P r{};
    for (int i = 0; i < 3; ++i) r[i] = o[i] + t * (w[i] - o[i]);
    return r;
  };
  for (int it = 0; it < iterations; ++it) {
    std::array<int, 4> idx{0, 1, 2, 3};
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return c[a] < c[b]; });
    const int worst = idx[3];
    if (c[worst] - c[idx[0]] < 1e-7) break;
    P o{};
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) o[i] += s[idx[k]][i] / 3.0;
    const P r = along(o, s[worst], -1.0);
    const double cr = Cost(pr, r);
    if (cr < c[idx[0]]) {
      const P e = along(o, s[worst], -2.0);
      const double ce = Cost(pr, e);
      s[worst] = ce < cr ? e : r, c[worst] = std::min(ce, cr);
    } else if (cr < c[idx[2]]) {
      s[worst] = r, c[worst] = cr;
    } else {
      const P k = along(o, s[worst], 0.5);
      const double ck = Cost(pr, k);
      if (ck < c[worst]) {
        s[worst] = k, c[worst] = ck;
      } else {
        for (int j = 1; j < 4; ++j) s[idx[j]] = along(s[idx[0]], s[idx[j]], 0.5), c[idx[j]] = Cost(pr, s[idx[j]]);
      }
    }
  }
  return s[std::min_element(c.begin(), c.end()) - c.begin()];
}

/// Margins before and after, and the unmet targets with their speed and best value.
void Judge(const Problem& pr, AxisTuneResult& r) {
  const TuneTargets& t = pr.targets;
  r.pm_met = r.gm_met = r.dm_met = r.stable_met = r.crossover_met = true;
  for (const SpeedPoint& p : pr.points) {
    SpeedPoint scenario = p;
    scenario.factor = p.factor_before;
    TunedSpeed s{.speed = p.speed,
                 .factor_before = p.factor_before,
                 .factor_after = p.factor,
                 .before = Evaluate(scenario, pr.axis, pr.base, pr.period),
                 .after = Evaluate(p, pr.axis, r.gains, pr.period)};
    const LoopMargins& m = s.after;
    auto fail = [&](bool& flag, const char* what, double value, double want) {
      flag = false;
      r.unmet.push_back(
          Printf("%s at %.6g m/s: %s %.4g, target %.4g (best found)", r.axis.c_str(), p.speed, what, value, want));
    };
    if (!m.closed_loop_stable) fail(r.stable_met, "closed loop unstable, largest |z|-1", 0.0, 0.0);
    if (!(m.phase_margin_deg >= t.pm_min_deg)) fail(r.pm_met, "phase margin [deg]", m.phase_margin_deg, t.pm_min_deg);
    if (!(m.gain_margin_db >= t.gm_min_db)) fail(r.gm_met, "gain margin [dB]", m.gain_margin_db, t.gm_min_db);
    if (!(m.delay_margin_samples >= t.dm_min_samples))
      fail(r.dm_met, "delay margin [samples]", m.delay_margin_samples, t.dm_min_samples);
    if (std::abs(p.speed - t.nominal_speed) < 1e-9 &&
        !(m.crossover_rad_s >= t.crossover_min && std::isfinite(m.crossover_rad_s)))
      fail(r.crossover_met, "crossover [rad/s]", m.crossover_rad_s, t.crossover_min);
    if (p.crossover_floor > 0.0 && !(m.crossover_rad_s >= p.crossover_floor && std::isfinite(m.crossover_rad_s)))
      fail(r.crossover_met, "crossover [rad/s] (bandwidth floor)", m.crossover_rad_s, p.crossover_floor);
    r.speeds.push_back(s);
  }
}

/// The bandwidth floor of each speed: crossover_keep times the crossover of the scenario's gains
/// with the scenario's cap (a loop without a crossover gets no floor).
void SetCrossoverFloors(Problem& pr) {
  for (SpeedPoint& p : pr.points) {
    SpeedPoint scenario = p;
    scenario.factor = p.factor_before;
    const double wc = Evaluate(scenario, pr.axis, pr.base, pr.period).crossover_rad_s;
    p.crossover_floor = std::isfinite(wc) ? pr.targets.crossover_keep * wc : 0.0;
  }
}

/// True when the scenario's gains, with the fitted schedule, meet every target on the full grid.
bool StartMeetsEveryTarget(Problem& pr) {
  pr.full_grid = true;
  const double cost = Cost(pr, pr.start);
  pr.full_grid = false;
  return -cost >= 0.0;  // the distance term is 0 at the start
}

AxisTuneResult TuneAxis(Problem pr) {
  AxisTuneResult r;
  r.axis = pr.axis == AttitudeAxis::kHeading ? "heading" : "pitch";
  pr.start = {std::log(pr.base.t1), std::log(pr.base.t2), std::log(pr.base.k_y)};
  SetCrossoverFloors(pr);
  // A block that already holds every target keeps its gains: the search would trade them for
  // margin nobody asked for, and the missions pay for it (docs/analysis.md §9.1).
  if (StartMeetsEveryTarget(pr)) {
    r.gains = pr.base;
    r.kept = true;
    r.evaluations = pr.evaluations;
    Judge(pr, r);
    return r;
  }
  const std::array<double, 3> scanned = CoarseScan(pr, pr.start);
  std::array<double, 3> x = scanned;
  for (int round = 0; round < 3; ++round) x = NelderMead(pr, x, 200);  // restarts refresh the simplex
  // The coarse grid can miss a pair of close crossings: the search's result, the scan's best and
  // the start are compared again on the default grid and the best of them is kept.
  pr.full_grid = true;
  double best = Cost(pr, x);
  for (const std::array<double, 3>& y : {scanned, pr.start}) {
    const double c = Cost(pr, y);
    if (c < best) best = c, x = y;
  }
  r.gains = GainsOf(pr, x);
  r.evaluations = pr.evaluations;
  Judge(pr, r);
  return r;
}

/// The cap that gives the slowest speed of the schedule the loop gain of the design thrust T_s:
/// T_s / T_trim(slowest), never below the scenario's cap (which would take compensation away
/// below the schedule's speeds) and within the key's range (math.md §12.6). With the schedule
/// off (T_s = 0) the cap does nothing and is kept.
double FittedScheduleMax(const AttitudeParams& a, const std::vector<SpeedPoint>& points) {
  if (!(a.schedule_thrust > 0.0)) return a.schedule_max;
  double slowest = std::abs(points.front().thrust);
  for (const SpeedPoint& p : points) slowest = std::min(slowest, std::abs(p.thrust));
  AttitudeParams copy = a;
  DeclaredBounds range("schedule_max");
  copy.Visit(range);
  const double fitted = std::max(a.schedule_max, a.schedule_thrust / std::max(slowest, 1e-9));
  return std::clamp(fitted, range.bounds().min, range.bounds().max);
}

}  // namespace

AttitudeTuneResult TuneAttitude(const ScenarioModel& model, const TuneTargets& targets,
                                const std::vector<double>& speeds) {
  AttitudeTuneResult out;
  out.targets = targets;
  out.tuned = model.params.controller.attitude;
  out.schedule_max_before = out.tuned.schedule_max;
  Problem pr;
  pr.targets = targets;
  pr.period = model.params.simulation.numerics.dt * static_cast<double>(model.vehicle_every);
  for (LevelPoint& point : LevelPoints(model.plant, speeds, out.refused)) {
    const double factor = AttitudeScheduleFactor(out.tuned, point.trim.thrust);
    pr.points.push_back({.speed = point.speed,
                         .thrust = point.trim.thrust,
                         .vehicle = std::move(point.vehicle),
                         .factor_before = factor,
                         .factor = factor});
  }
  if (!out.refused.empty() || pr.points.empty()) return out;
  if (targets.fit_schedule) {
    out.tuned.schedule_max = FittedScheduleMax(out.tuned, pr.points);
    for (SpeedPoint& p : pr.points) p.factor = AttitudeScheduleFactor(out.tuned, p.thrust);
  }
  pr.axis = AttitudeAxis::kHeading;
  pr.base = out.tuned.heading;
  out.heading = TuneAxis(pr);
  pr.axis = AttitudeAxis::kPitch;
  pr.base = out.tuned.pitch;
  out.pitch = TuneAxis(pr);
  out.tuned.heading = out.heading.gains;
  out.tuned.pitch = out.pitch.gains;
  return out;
}

namespace {

using analysis_internal::MarginsJson;

nlohmann::json AxisJson(const AxisTuneResult& r) {
  nlohmann::json speeds = nlohmann::json::array();
  for (const TunedSpeed& s : r.speeds)
    speeds.push_back({{"speed_m_s", s.speed},
                      {"schedule_factor_before", s.factor_before},
                      {"schedule_factor_after", s.factor_after},
                      {"before", MarginsJson(s.before)},
                      {"after", MarginsJson(s.after)}});
  return {{"gains", {{"t1", r.gains.t1}, {"t2", r.gains.t2}, {"k_y", r.gains.k_y}, {"t_f", r.gains.t_f}}},
          {"speeds", speeds},
          {"met",
           {{"phase_margin", r.pm_met},
            {"gain_margin", r.gm_met},
            {"delay_margin", r.dm_met},
            {"closed_loop_stable", r.stable_met},
            {"crossover", r.crossover_met}}},
          {"unmet", r.unmet},
          {"gains_kept", r.kept},
          {"evaluations", r.evaluations}};
}

const char* const kBlocks[2] = {"heading", "pitch"};

}  // namespace

std::string TunedGainsYaml(const AttitudeParams& a) {
  std::string out = "controller:\n  attitude:\n";
  for (const char* name : kBlocks) {
    const AttitudeBlockParams& g = std::string(name) == "heading" ? a.heading : a.pitch;
    out += Printf("    %s: {t1: %s, t2: %s, k_y: %s, t_f: %s}\n", name, FormatShortest(g.t1).c_str(),
                  FormatShortest(g.t2).c_str(), FormatShortest(g.k_y).c_str(), FormatShortest(g.t_f).c_str());
  }
  out += Printf("    schedule_max: %s\n", FormatShortest(a.schedule_max).c_str());
  return out;
}

std::vector<std::string> TunedGainsOverrides(const AttitudeParams& a) {
  std::vector<std::string> out;
  for (const char* name : kBlocks) {
    const AttitudeBlockParams& g = std::string(name) == "heading" ? a.heading : a.pitch;
    const std::array<std::pair<const char*, double>, 4> keys{
        {{"t1", g.t1}, {"t2", g.t2}, {"k_y", g.k_y}, {"t_f", g.t_f}}};
    for (const auto& [key, x] : keys)
      out.push_back(Printf("controller.attitude.%s.%s=%s", name, key, FormatShortest(x).c_str()));
  }
  out.push_back(Printf("controller.attitude.schedule_max=%s", FormatShortest(a.schedule_max).c_str()));
  return out;
}

std::string TuneJsonText(const AttitudeTuneResult& r) {
  const TuneTargets& t = r.targets;
  nlohmann::json j = {
      {"targets",
       {{"phase_margin_min_deg", t.pm_min_deg},
        {"gain_margin_min_db", t.gm_min_db},
        {"delay_margin_min_samples", t.dm_min_samples},
        {"crossover_min_rad_s", t.crossover_min},
        {"crossover_at_speed_m_s", t.nominal_speed},
        {"integral_gain_min_ratio", t.integral_min_ratio},
        {"fit_schedule", t.fit_schedule},
        {"crossover_keep_ratio", t.crossover_keep}}},
      {"schedule",
       {{"schedule_thrust_n", r.tuned.schedule_thrust},
        {"schedule_max_before", r.schedule_max_before},
        {"schedule_max", r.tuned.schedule_max}}},
      {"loop", "the attitude block's loop broken at its deflection command, one-sample delay (docs/analysis.md §8)"},
      {"met", r.met()},
      {"refused", r.refused},
      {"heading", AxisJson(r.heading)},
      {"pitch", AxisJson(r.pitch)},
      {"overrides", TunedGainsOverrides(r.tuned)}};
  return j.dump(2) + "\n";
}

}  // namespace swan
