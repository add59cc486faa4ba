// WristModel::Build (validation and workspace scans) and the thrust-direction parametrisations.
// math.md §1.4, §3.1–§3.3, §3.6.
#include "swan/wrist/wrist.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "swan/common/bounds_check.hpp"
#include "swan/common/error.hpp"
#include "swan/common/rotation.hpp"
#include "wrist/wrist_internal.hpp"

namespace swan {
namespace {

using wrist_internal::LegIk;
using wrist_internal::TiltMatrix;

std::string Deg(double rad) { return FormatNumber(RadToDeg(rad)); }

// cos/sin of the coarse tilt grid ε_k = min(k·step, eps_hi), k = 0..n, computed once per scan.
struct TiltGrid {
  static constexpr int kMax = 182;
  double step{};
  double eps_hi{};
  int n{};
  std::array<double, kMax> eps{}, c{}, s{};
  TiltGrid(double step_in, double eps_hi_in) : step(step_in), eps_hi(eps_hi_in) {
    n = std::min(static_cast<int>(std::ceil(eps_hi / step - 1e-12)), kMax - 1);
    for (int k = 0; k <= n; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      eps[uk] = std::min(k * step, eps_hi);
      c[uk] = std::cos(eps[uk]);
      s[uk] = std::sin(eps[uk]);
    }
  }
};

// Tilt along the relative azimuth b (given as cos b, sin b) at which `ok` first fails, scanning up
// from ε = 0 on the grid and bisecting the last bracket (math.md §3.6: by the common-mode lemma
// every torsion is covered by scanning the relative azimuth b = a − σ of Tilt(b, ε)). Returns
// eps_hi if ok holds up to eps_hi. *fail_step receives the first failing grid index (large if none).
template <class Ok>
double BoundaryTilt(double c_b, double s_b, const TiltGrid& g, Ok&& ok, int* fail_step, bool bisect) {
  int k = 1;
  for (; k <= g.n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    if (!ok(TiltMatrix(c_b, s_b, g.c[uk], g.s[uk]))) break;
  }
  if (k > g.n) {
    if (fail_step) *fail_step = 1 << 20;
    return g.eps_hi;
  }
  if (fail_step) *fail_step = k;
  double lo = g.eps[static_cast<std::size_t>(k - 1)], hi = g.eps[static_cast<std::size_t>(k)];
  if (!bisect) return hi;
  for (int it = 0; it < 36; ++it) {  // bracket ≤ 2° → 5e-13 rad
    const double mid = 0.5 * (lo + hi);
    if (ok(TiltMatrix(c_b, s_b, std::cos(mid), std::sin(mid))))
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

struct ScanResult {
  double min_tilt;  // over all relative azimuths
  double max_tilt;
  double argmin_b;
};

// Scans the relative azimuth over one 120° sector starting at η0 (the legs' 3-fold symmetry makes
// the other sectors identical), bisecting only the azimuths whose coarse boundary is the smallest
// (any other azimuth's boundary lies above their coarse bracket).
constexpr int kMaxAzSamples = 120;

template <class Ok>
ScanResult ScanBoundary(double eta0, double eps_hi, Ok&& ok, bool refine, int n_az, double step) {
  const TiltGrid grid(step, eps_hi);
  const double db = (2.0 * kPi / 3.0) / n_az;
  std::array<int, kMaxAzSamples> steps{};
  int min_step = 1 << 21;
  ScanResult r{eps_hi, 0.0, eta0};
  auto boundary = [&](double b, int* fail_step, bool bisect) {
    return BoundaryTilt(std::cos(b), std::sin(b), grid, ok, fail_step, bisect);
  };
  for (int j = 0; j < n_az; ++j) {
    const double coarse = boundary(eta0 + j * db, &steps[static_cast<std::size_t>(j)], false);
    r.max_tilt = std::max(r.max_tilt, coarse);
    min_step = std::min(min_step, steps[static_cast<std::size_t>(j)]);
  }
  if (min_step >= (1 << 20)) {
    r.min_tilt = eps_hi;
    return r;
  }
  for (int j = 0; j < n_az; ++j) {
    if (steps[static_cast<std::size_t>(j)] != min_step) continue;
    const double b = eta0 + j * db;
    const double fine = boundary(b, nullptr, true);
    if (fine < r.min_tilt) {
      r.min_tilt = fine;
      r.argmin_b = b;
    }
  }
  if (refine) {
    // Golden-section search of the boundary tilt over the neighbouring azimuths.
    const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = r.argmin_b - db, hi = r.argmin_b + db;
    auto f = [&](double b) { return boundary(b, nullptr, true); };
    double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    for (int it = 0; it < 24; ++it) {
      if (f1 < f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - gr * (hi - lo);
        f1 = f(x1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + gr * (hi - lo);
        f2 = f(x2);
      }
    }
    r.min_tilt = std::min({r.min_tilt, f1, f2});
  }
  return r;
}

}  // namespace

namespace wrist_internal {

double InverseCondition(const Mat3& J) {
  const double scale = J.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) return 0.0;
  const Mat3 Js = J / scale;
  const Mat3 M = Js.transpose() * Js;
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  // Closed-form 3×3 eigenvalues (≈ 5× faster than the iterative solver); at a double root, as at
  // home, they carry about half the digits (relative error ~1e-9), ample for a conditioning index.
  es.computeDirect(M, Eigen::EigenvaluesOnly);
  const Vec3 lam = es.eigenvalues();  // ascending
  if (!(lam(2) > 0.0)) return 0.0;
  return std::sqrt(std::max(lam(0), 0.0) / lam(2));
}

}  // namespace wrist_internal

namespace {

// The parameter checks of WristModel::Build: the Visit bounds, then the one value set no bound can
// state (a branch of 0 lies inside [-1, 1]).
void CheckWristParams(const WristParams& p, const std::string& prefix, std::vector<Violation>& bad) {
  CheckBounds(prefix.c_str(), p, bad);
  if (p.branch == 0) bad.push_back({prefix + ".branch", std::to_string(p.branch), "must be +1 or -1"});
}

// Leg geometry at home: platform axes, home joint angles and the signs FK's working-mode test
// compares with. Needs the arcs of m set and |cos α2| < sin α1 (checked before).
struct HomeGeometry {
  std::array<double, 3> eta{};
  std::array<Vec3, 3> v0{};
  Vec3 theta_home{Vec3::Zero()};
  double b_sign{0.0}, det_sign{0.0};
};
HomeGeometry CalcHomeGeometry(const WristModel& m, const WristParams& p) {
  HomeGeometry h;
  const double s = static_cast<double>(p.branch);
  const double gamma_home = std::acos(m.cos_a2() / m.sin_a1());
  for (int i = 0; i < 3; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    h.eta[ui] = p.eta0 + 2.0 * kPi * i / 3.0;
    h.v0[ui] = Vec3(std::cos(h.eta[ui]), std::sin(h.eta[ui]), 0.0);
    h.theta_home[i] = h.eta[ui] + s * gamma_home;
  }
  Vec3 rows[3];
  for (int i = 0; i < 3; ++i) {
    const Vec3 w = ProximalAxis(m, h.theta_home[i]);
    const Vec3& v = h.v0[static_cast<std::size_t>(i)];
    rows[i] = w.cross(v);
    h.b_sign = std::copysign(1.0, w.x() * v.y() - w.y() * v.x());  // (u × w)·v, equal for all legs
  }
  h.det_sign = std::copysign(1.0, rows[0].dot(rows[1].cross(rows[2])));
  return h;
}

// The singularity policy of math.md §3.6 at the orientation R: the cheap indices of the leg
// solution, then the conditioning of J = B⁻¹A built from it (the rows of CalcJacobian, without
// trigonometry).
bool MeetsPolicy(const WristModel& m, const Mat3& R) {
  LegIk leg;
  wrist_internal::SolveLegs(m, R, leg);
  if (!wrist_internal::PolicyOk(leg)) return false;
  Mat3 J;
  for (int i = 0; i < 3; ++i) {
    const Vec3 w(m.sin_a1() * leg.cos_theta[i], m.sin_a1() * leg.sin_theta[i], m.cos_a1());
    const Vec3& v = leg.v[static_cast<std::size_t>(i)];
    J.row(i) = w.cross(v).transpose() / (w.x() * v.y() - w.y() * v.x());
  }
  return wrist_internal::InverseCondition(J) >= kWristMinInvCond;
}

// "z1, z2 >= 0.2, 1/kappa >= 0.15" from the policy's constants.
std::string PolicyText() {
  return "z1, z2 >= " + FormatNumber(kWristMinIndex) + ", 1/kappa >= " + FormatNumber(kWristMinInvCond);
}

// The active tilt limit must lie in the usable workspace: one violation on the limit's key.
void CheckTiltLimit(const WristModel& m, const std::string& prefix, std::vector<Violation>& bad) {
  const WristParams& p = m.params();
  if (!(m.tilt_limit() > m.tilt_usable())) return;
  const std::string why = " deg: the full-torsion workspace of alpha1 = " + Deg(p.alpha1) +
                          " deg, alpha2 = " + Deg(p.alpha2) + " deg ends at " + Deg(m.tilt_workspace()) +
                          " deg and the singularity policy of math.md §3.6 (" + PolicyText() +
                          ") holds at every torsion only up to " + Deg(m.tilt_usable()) + " deg";
  if (p.limit == TiltLimitKind::kCone) {
    bad.push_back({prefix + ".tilt_max_deg", Deg(p.tilt_max), "must be <= " + Deg(m.tilt_usable()) + why});
  } else {
    bad.push_back({prefix + ".delta_d_max_deg", Deg(p.delta_d_max),
                   "with delta_r_max_deg = " + Deg(p.delta_r_max) + " the box corner tilts " + Deg(m.tilt_limit()) +
                       " deg; the corner tilt must be <= " + Deg(m.tilt_usable()) + why});
  }
}

}  // namespace

WristModel WristModel::Build(const WristParams& p, std::vector<Violation>& problems, const char* key_prefix) {
  const std::string prefix = key_prefix ? key_prefix : "wrist";
  const std::size_t before = problems.size();
  CheckWristParams(p, prefix, problems);
  WristModel m;
  if (problems.size() != before) return m;
  m.p_ = p;
  m.sin_a1_ = std::sin(p.alpha1);
  m.cos_a1_ = std::cos(p.alpha1);
  m.cos_a2_ = std::cos(p.alpha2);

  // Home pose R = I: ρ_i = sin α1, C_i = −cos α2, so every leg closes iff |cos α2| ≤ sin α1, and
  // strictly (not on the serial boundary) iff 90° − α1 < α2 < 90° + α1 (math.md §3.3).
  if (!(std::fabs(m.cos_a2_) < m.sin_a1_)) {
    problems.push_back({prefix + ".alpha2_deg", Deg(p.alpha2),
                        "legs cannot reach the home pose: need |cos alpha2| < sin alpha1, i.e. alpha2 in (" +
                            Deg(kPi / 2 - p.alpha1) + ", " + Deg(kPi / 2 + p.alpha1) +
                            ") deg for alpha1_deg = " + Deg(p.alpha1)});
    return m;
  }
  const HomeGeometry home = CalcHomeGeometry(m, p);
  m.eta_ = home.eta;
  m.v0_ = home.v0;
  m.theta_home_ = home.theta_home;
  m.home_b_sign_ = home.b_sign;
  m.home_det_sign_ = home.det_sign;
  m.tilt_limit_ =
      p.limit == TiltLimitKind::kCone ? p.tilt_max : std::acos(std::cos(p.delta_d_max) * std::cos(p.delta_r_max));

  // Full-torsion workspace: the smallest boundary tilt over all relative azimuths; also the
  // largest tilt reachable at some torsion (FK acceptance bound).
  auto reachable = [&m](const Mat3& R) { return wrist_internal::ReachMargin(m, R) >= 0.0; };
  const ScanResult reach = ScanBoundary(p.eta0, kPi / 2, reachable, true, 120, DegToRad(1.0));
  m.tilt_workspace_ = reach.min_tilt;
  m.tilt_reach_max_ = reach.max_tilt;
  m.fk_min_cos_tilt_ = std::cos(m.tilt_reach_max_ + DegToRad(1.0));

  // Usable tilt: the singularity policy of math.md §3.6 holds at every torsion.
  auto policy = [&m](const Mat3& R) { return MeetsPolicy(m, R); };
  if (!policy(Mat3::Identity())) {
    const SingularityMeasures h = CalcSingularity(m, m.theta_home_, Mat3::Identity());
    problems.push_back({prefix + ".alpha2_deg", Deg(p.alpha2),
                        "with alpha1_deg = " + Deg(p.alpha1) +
                            " the home pose breaks the singularity policy of math.md "
                            "§3.6 (z1 = " +
                            FormatNumber(h.serial) + ", z2 = " + FormatNumber(h.parallel) + ", 1/kappa = " +
                            FormatNumber(h.inv_cond) + "; need z1, z2 >= " + FormatNumber(kWristMinIndex) +
                            " and 1/kappa >= " + FormatNumber(kWristMinInvCond) + ")"});
    return m;
  }
  // The indices are smooth in (b, ε): a 2° × 2° coarse grid plus bisection resolves the policy
  // boundary to a few hundredths of a degree at a fraction of the cost.
  m.tilt_usable_ =
      std::min(ScanBoundary(p.eta0, m.tilt_workspace_, policy, false, 60, DegToRad(2.0)).min_tilt, m.tilt_workspace_);
  CheckTiltLimit(m, prefix, problems);
  return m;
}

WristModel WristModel::Build(const WristParams& p, const char* key_prefix) {
  std::vector<Violation> problems;
  WristModel m = Build(p, problems, key_prefix);
  if (!problems.empty()) throw ConfigError("", std::move(problems));
  return m;
}

// ---- parametrisations (math.md §1.4, §3.2) -------------------------------------------------

TiltAzimuth ToTiltAzimuth(const Deflection& d) {
  const double cd = std::cos(d.delta_d);
  const Vec3 t_s(std::sin(d.delta_d), cd * std::sin(d.delta_r), cd * std::cos(d.delta_r));
  const double h = std::sqrt(t_s.x() * t_s.x() + t_s.y() * t_s.y());
  return {std::atan2(h, t_s.z()), h > 0.0 ? std::atan2(t_s.y(), t_s.x()) : 0.0};
}

Deflection ToDeflection(const TiltAzimuth& ta) {
  // t_b = (t_sz, t_sx, t_sy) = (cos ε, sin ε cos a, sin ε sin a)
  const double se = std::sin(ta.tilt);
  return DeflectionFromAxisBody(Vec3(std::cos(ta.tilt), se * std::cos(ta.azimuth), se * std::sin(ta.azimuth)));
}

Vec3 ThrustAxisBody(const Deflection& d) {
  const double cd = std::cos(d.delta_d);
  return Vec3(cd * std::cos(d.delta_r), std::sin(d.delta_d), cd * std::sin(d.delta_r));
}

Deflection DeflectionFromAxisBody(const Vec3& t_b) {
  const double n = t_b.norm();
  if (!(n > 0.0)) return {};
  // atan2 form of δd = asin(t_by): accurate near ±90° as well.
  return {std::atan2(t_b.y(), std::sqrt(t_b.x() * t_b.x() + t_b.z() * t_b.z())), std::atan2(t_b.z(), t_b.x())};
}

Mat3 TiltTorsion(double azimuth, double tilt, double torsion) {
  return TiltMatrix(std::cos(azimuth), std::sin(azimuth), std::cos(tilt), std::sin(tilt)) * Rz(torsion);
}

TiltTorsionAngles ToTiltTorsion(const Mat3& R) {
  TiltTorsionAngles out;
  const double h = std::sqrt(R(0, 2) * R(0, 2) + R(1, 2) * R(1, 2));
  out.tilt = std::atan2(h, R(2, 2));
  out.azimuth = std::sin(out.tilt) < 1e-9 ? 0.0 : std::atan2(R(1, 2), R(0, 2));
  // σ = a + atan2(R32, −R31) of math.md §3.2 equals atan2(R21 − R12, R11 + R22) identically
  // (R21 − R12 = 2cos²(ε/2) sin σ, R11 + R22 = 2cos²(ε/2) cos σ), which stays exact as ε → 0.
  out.torsion = std::atan2(R(1, 0) - R(0, 1), R(0, 0) + R(1, 1));
  return out;
}

Deflection ApplyTiltLimit(const WristModel& m, const Deflection& request, LimitStatus* status) {
  const WristParams& p = m.params();
  LimitStatus st = LimitStatus::kInside;
  Deflection out = request;
  if (p.limit == TiltLimitKind::kCone) {
    TiltAzimuth ta = ToTiltAzimuth(request);
    if (ta.tilt > p.tilt_max) {
      ta.tilt = p.tilt_max;
      out = ToDeflection(ta);
      st = LimitStatus::kClamped;
    }
  } else {
    out.delta_d = std::clamp(request.delta_d, -p.delta_d_max, p.delta_d_max);
    out.delta_r = std::clamp(request.delta_r, -p.delta_r_max, p.delta_r_max);
    if (out.delta_d != request.delta_d || out.delta_r != request.delta_r) st = LimitStatus::kClamped;
  }
  if (status) *status = st;
  return out;
}

Vec3 ProximalAxis(const WristModel& m, double theta) {
  return Vec3(m.sin_a1() * std::cos(theta), m.sin_a1() * std::sin(theta), m.cos_a1());
}

Vec3 DistalAxis(const WristModel& m, int leg, const Mat3& R_sp) {
  return R_sp * m.v0()[static_cast<std::size_t>(std::clamp(leg, 0, 2))];
}

std::string_view ToString(IkStatus s) {
  switch (s) {
    case IkStatus::kOk: return "ok";
    case IkStatus::kScaledBack: return "scaled_back";
    case IkStatus::kUnreachable: return "unreachable";
  }
  return "unknown";
}

std::string_view ToString(FkStatus s) {
  switch (s) {
    case FkStatus::kOk: return "ok";
    case FkStatus::kRecovered: return "recovered";
    case FkStatus::kNotConverged: return "not_converged";
  }
  return "unknown";
}

}  // namespace swan
