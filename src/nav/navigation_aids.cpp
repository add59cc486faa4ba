// The aids of the translational filter (docs/navigation.md): DVL and depth updates behind their
// gates and forcing rule, the position fix fused at its own time by replaying the steps since.
#include <algorithm>
#include <cmath>

#include "swan/nav/navigation_filter.hpp"

namespace swan {
namespace {

constexpr double kTimeEps = 1e-9;  // two times closer than this are the same instant [s]

/// Counts one aid sample by its gate's outcome; whether it was fused.
template <class G>
bool Tally(const G& g, long& accepted, long& forced, long& rejected) {
  if (!g.ok) {
    ++rejected;
    return false;
  }
  ++(g.forced ? forced : accepted);
  return true;
}

}  // namespace

// ---- aids: gate, forcing rule, health ---------------------------------------------------------

template <class Fuse>
NavigationFilter::GateOutcome NavigationFilter::GateOrForce(Fuse&& update, int& reject_run) const {
  GateOutcome g;
  g.ok = update(Gate::kTest, &g.nis);
  if (!g.ok && reject_run >= params_.max_rejections) {
    g.ok = update(Gate::kForce, nullptr);
    g.forced = true;
  }
  reject_run = g.ok ? 0 : reject_run + 1;
  return g;
}

void NavigationFilter::ProcessDvl(const DvlSample& d, Step& rec) {
  const GateOutcome g =
      GateOrForce([&](Gate gate, double* nis) { return UpdateDvl(xt_, Pt_, R_, d.v_b, gate, nis); }, dvl_reject_run_);
  nis_.dvl = g.nis;
  ++nis_.dvl_count;
  dvl_rejected_ = !g.ok;
  if (!Tally(g, counters_.dvl_accepted, counters_.dvl_forced, counters_.dvl_rejected)) return;
  t_dvl_ = rec.t;
  rec.dvl = true;
  rec.dvl_forced = g.forced;
  rec.dvl_v = d.v_b;
}

void NavigationFilter::ProcessDepth(const DepthSample& d, Step& rec) {
  const GateOutcome g =
      GateOrForce([&](Gate gate, double* nis) { return UpdateDepth(xt_, Pt_, d.depth, gate, nis); }, depth_reject_run_);
  nis_.depth = g.nis;
  ++nis_.depth_count;
  if (!Tally(g, counters_.depth_accepted, counters_.depth_forced, counters_.depth_rejected)) return;
  t_depth_ = rec.t;
  rec.depth = true;
  rec.depth_forced = g.forced;
  rec.depth_z = d.depth;
}

void NavigationFilter::ProcessFix(const FixSample& f, double now) {
  const double tf = std::min(f.t, now);
  // The step that contains tf: at its end (age a, |tf − t_a| ≤ eps) or strictly inside it.
  int age = -1;
  bool inside = false;
  for (int a = 0; a < count_; ++a) {
    const double ta = StepAt(a).t;
    if (std::abs(tf - ta) <= kTimeEps) {
      age = a;
      break;
    }
    if (tf > ta) {  // inside the step a − 1, which ends after tf (a ≥ 1 here)
      age = a - 1;
      inside = true;
      break;
    }
  }
  if (age < 0 || (inside && StepAt(age).fix)) {
    ++counters_.fix_dropped;
    return;
  }
  Step& s = StepAt(age);
  NavVec9 x;
  NavMat9 P;
  const Step* prev = inside ? &StepAt(age + 1) : nullptr;
  if (inside) {
    x = prev->x;
    P = prev->P;
    PredictTranslation(x, P, prev->R_post, s.w, s.force, tf - prev->t);
  } else {
    x = s.x;
    P = s.P;
  }
  const GateOutcome g =
      GateOrForce([&](Gate gate, double* nis) { return UpdateFix(x, P, f.p_0G, gate, nis); }, fix_reject_run_);
  nis_.fix = g.nis;
  ++nis_.fix_count;
  fix_rejected_ = !g.ok;
  if (!g.ok) {
    ++counters_.fix_rejected;
    return;  // the state is untouched
  }
  const bool forced = g.forced;
  t_fix_ = now;
  ++(forced ? counters_.fix_forced : counters_.fix_accepted);
  if (inside) {
    PredictTranslation(x, P, prev->R_post, s.w, s.force, s.t - tf);
    if (s.dvl) UpdateDvl(x, P, s.R_post, s.dvl_v, s.dvl_forced ? Gate::kForce : Gate::kNone, nullptr);
    if (s.depth) UpdateDepth(x, P, s.depth_z, s.depth_forced ? Gate::kForce : Gate::kNone, nullptr);
  }
  if (!s.fix) {  // a second fix at the same step end is fused but not kept for later replays
    s.fix = true;
    s.fix_forced = forced;
    s.fix_t = tf;
    s.fix_p = f.p_0G;
  }
  s.x = x;
  s.P = P;
  if (age > 0) {
    ++counters_.replays;
    Replay(age);
  }
  xt_ = StepAt(0).x;
  Pt_ = StepAt(0).P;
}

void NavigationFilter::Replay(int from_age) {
  for (int a = from_age - 1; a >= 0; --a) {
    const Step& prev = StepAt(a + 1);
    Step& s = StepAt(a);
    NavVec9 x = prev.x;
    NavMat9 P = prev.P;
    const bool fix_inside = s.fix && s.fix_t < s.t - kTimeEps;
    if (fix_inside) {
      PredictTranslation(x, P, prev.R_post, s.w, s.force, s.fix_t - prev.t);
      UpdateFix(x, P, s.fix_p, s.fix_forced ? Gate::kForce : Gate::kNone, nullptr);
      PredictTranslation(x, P, prev.R_post, s.w, s.force, s.t - s.fix_t);
    } else {
      PredictTranslation(x, P, prev.R_post, s.w, s.force, s.dt);
    }
    if (s.dvl) UpdateDvl(x, P, s.R_post, s.dvl_v, s.dvl_forced ? Gate::kForce : Gate::kNone, nullptr);
    if (s.depth) UpdateDepth(x, P, s.depth_z, s.depth_forced ? Gate::kForce : Gate::kNone, nullptr);
    if (s.fix && !fix_inside) UpdateFix(x, P, s.fix_p, s.fix_forced ? Gate::kForce : Gate::kNone, nullptr);
    s.x = x;
    s.P = P;
    ++counters_.replay_steps;
  }
}

void NavigationFilter::PushStep() {
  head_ = (head_ + 1) % cap_;
  count_ = std::min(count_ + 1, cap_);
  Step& s = ring_[static_cast<std::size_t>(head_)];
  s.dvl = s.dvl_forced = s.depth = s.depth_forced = s.fix = s.fix_forced = false;
}

}  // namespace swan
