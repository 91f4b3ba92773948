// End to end, in process: paper-deadzone with one surface fault at t = 8 s (stuck at the onset value,
// hard-over with latched direction, float, 50 % loss of effectiveness) on each of the five surfaces,
// with each allocator, reconfiguration on and off.
//
// Which cases can be flown at all is decided first, by analysis of the attainable moment set
// (AMS) Phi = { Z u : u in the box, the faulty surface as it is known to be }: for each signed axis
// e in {+-roll, +-pitch, +-yaw}, the margin max { t : t e in Phi } -- how much of that moment the
// remaining surfaces can produce while holding the other two axes at zero. A small LP, solved
// exactly by enumerating its bases, and checked against the AMS's support function (a box's image
// is a zonotope, whose support function is a closed-form sum). A case is recoverable when every
// margin is at least kRecoverableFraction of the healthy margin in that direction.
//
// The pinned model (SPEC A1) makes the AMTs the only yaw effectors without large roll, and they only
// deflect in [0, 60] deg. An AMT at 0 (stuck there, floating, or hard-over to its lower limit) leaves
// no moment of one yaw sign at zero roll; an AMT hard-over to 60 deg must be balanced by the other
// AMT at 60 deg, which then has no travel left; an elevon hard-over at -30 deg must be balanced by the
// other elevon at -30 deg (+ flap and AMTs in pitch), the same. These are flagged unrecoverable and
// the bounded / reconfiguration assertions are made over exactly the others.
//
// With allocators/wls_fault_tolerant.yaml (wls, yaw-priority W_v, AMTs pre-deflected) the issue's
// claims hold for every surface, the ones flagged unrecoverable included: the airframe holds them
// through the elevons' adverse yaw and sideslip, which the moment-set analysis does not count
// (FaultRunsFaultTolerantWls, at the end).
#include "fcs/components.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/loop/closed_loop.hpp"
#include "fcs/metrics.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace fcs {
namespace {

// ============================================================================ the analysis

constexpr double kRecoverableFraction = 0.10;  // of the healthy margin, in every signed axis direction
constexpr int kDirections = 6;                 // +roll, -roll, +pitch, -pitch, +yaw, -yaw
const char* const kDirectionNames[kDirections] = {"+roll", "-roll", "+pitch", "-pitch", "+yaw", "-yaw"};

AxisVector direction(int j) {
  AxisVector e = AxisVector::Zero();
  e[j / 2] = j % 2 == 0 ? 1.0 : -1.0;
  return e;
}

// The surfaces as the analysis sees them: a column scale (effectiveness) and a box per surface
// (lo == hi: fixed there).
struct SurfaceSet {
  EffectivenessMatrix Z;
  SurfaceVector lo, hi;
};

SurfaceSet healthy_set(const AircraftModel& m) {
  SurfaceSet s{m.effectiveness(), SurfaceVector::Zero(), SurfaceVector::Zero()};
  for (int i = 0; i < kSurfaces; ++i) {
    s.lo[i] = m.limits[static_cast<std::size_t>(i)].position_min_rad;
    s.hi[i] = m.limits[static_cast<std::size_t>(i)].position_max_rad;
  }
  return s;
}

// max t subject to Z u = t e, lo <= u <= hi (u = deflections). -inf when even t e for no t is attainable.
// LP in x = (u, t), A = [Z, -e] (3 x 6), A x = 0. Its optimum is at a basic solution: three basic
// columns (linearly independent), every other u at one of its bounds, t (free) basic or 0. There are
// at most C(6,3) * 2^4 = 320 of them: enumerate them all.
double max_along(const SurfaceSet& s, const AxisVector& e, SurfaceVector* argmax = nullptr) {
  constexpr int n = kSurfaces + 1;
  Eigen::Matrix<double, kAxes, n> A;
  A.leftCols<kSurfaces>() = s.Z;
  A.col(kSurfaces) = -e;
  double best = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      for (int c = b + 1; c < n; ++c) {
        const int basis[3] = {a, b, c};
        AxisMatrix AB;
        for (int k = 0; k < 3; ++k) AB.col(k) = A.col(basis[k]);
        Eigen::FullPivLU<AxisMatrix> lu(AB);
        if (lu.rank() < 3) continue;
        std::vector<int> nonbasic;
        for (int j = 0; j < n; ++j)
          if (j != a && j != b && j != c) nonbasic.push_back(j);
        const int combos = 1 << static_cast<int>(nonbasic.size());
        for (int mask = 0; mask < combos; ++mask) {
          Eigen::Matrix<double, n, 1> x = Eigen::Matrix<double, n, 1>::Zero();
          for (std::size_t q = 0; q < nonbasic.size(); ++q) {
            const int j = nonbasic[q];
            if (j == kSurfaces) {
              if (mask & (1 << q)) goto next_mask;  // t has no bounds: nonbasic only as t = 0
              x[j] = 0.0;
            } else {
              x[j] = (mask & (1 << q)) ? s.hi[j] : s.lo[j];
              if ((mask & (1 << q)) && s.hi[j] == s.lo[j]) goto next_mask;  // one choice for a fixed surface
            }
          }
          {
            AxisVector rhs = AxisVector::Zero();
            for (int j : nonbasic) rhs -= A.col(j) * x[j];
            const AxisVector xb = lu.solve(rhs);
            for (int k = 0; k < 3; ++k) x[basis[k]] = xb[k];
            bool feasible = true;
            for (int i = 0; i < kSurfaces; ++i) {
              const double tol = 1e-12 * (1.0 + std::abs(s.hi[i]) + std::abs(s.lo[i]));
              feasible = feasible && x[i] >= s.lo[i] - tol && x[i] <= s.hi[i] + tol;
            }
            if (feasible && x[kSurfaces] > best) {
              best = x[kSurfaces];
              if (argmax) *argmax = x.head<kSurfaces>().cwiseMax(s.lo).cwiseMin(s.hi);
            }
          }
        next_mask:;
        }
      }
    }
  }
  return best;
}

// Support function of the AMS: h(w) = max over the box of w^T Z u = sum_i max(w^T Z_i lo_i, w^T Z_i hi_i).
double support(const SurfaceSet& s, const AxisVector& w) {
  double h = 0.0;
  for (int i = 0; i < kSurfaces; ++i) {
    const double g = w.dot(s.Z.col(i));
    h += std::max(g * s.lo[i], g * s.hi[i]);
  }
  return h;
}

using Margins = std::array<double, kDirections>;

Margins margins(const SurfaceSet& s) {
  Margins m{};
  for (int j = 0; j < kDirections; ++j) m[static_cast<std::size_t>(j)] = max_along(s, direction(j));
  return m;
}

enum class Fault { kStuck, kHardover, kFloat, kLoss50 };
const char* const kFaultNames[] = {"stuck", "hardover", "float", "loss_of_effectiveness"};
constexpr Fault kFaults[] = {Fault::kStuck, Fault::kHardover, Fault::kFloat, Fault::kLoss50};

// The faulty surface as it is known once the fault has struck: stuck / hard-over fixed at the
// position surface_health reports; float: no effect (the same as fixed at 0); loss: column * 0.5.
SurfaceSet faulty_set(const AircraftModel& m, int surface, Fault f, double fixed_position_rad) {
  SurfaceSet s = healthy_set(m);
  switch (f) {
    case Fault::kStuck:
    case Fault::kHardover:
      s.lo[surface] = s.hi[surface] = fixed_position_rad;
      break;
    case Fault::kFloat:
      s.Z.col(surface).setZero();
      break;
    case Fault::kLoss50:
      s.Z.col(surface) *= 0.5;
      break;
  }
  return s;
}

struct Verdict {
  bool recoverable = true;
  double worst_fraction = 1.0;  // min over directions of margin / healthy margin
  int worst_direction = 0;
  Margins margins{};
  std::string why() const {
    std::ostringstream os;
    os << (recoverable ? "recoverable" : "unrecoverable") << " (worst " << kDirectionNames[worst_direction] << ": "
       << 100.0 * worst_fraction << " % of the healthy authority)";
    return os.str();
  }
};

Verdict analyse(const AircraftModel& m, const SurfaceSet& faulty) {
  const Margins healthy = margins(healthy_set(m));
  Verdict v;
  v.margins = margins(faulty);
  v.worst_fraction = std::numeric_limits<double>::infinity();
  for (int j = 0; j < kDirections; ++j) {
    const auto sj = static_cast<std::size_t>(j);
    const double frac = std::isfinite(v.margins[sj]) ? v.margins[sj] / healthy[sj] : -1.0;
    if (frac < v.worst_fraction) {
      v.worst_fraction = frac;
      v.worst_direction = j;
    }
  }
  v.recoverable = v.worst_fraction >= kRecoverableFraction;
  return v;
}

const AircraftModel& ice101() {
  static const AircraftModel m = config::load_scenario(test::scenario_path("paper-deadzone")).aircraft;
  return m;
}

using test::kLeftAmt;
using test::kLeftElevon;
using test::kPitchFlap;
using test::kRightAmt;
using test::kRightElevon;

// ---------------------------------------------------------------------------- analysis tests

TEST(FaultAuthorityAnalysis, ConfigIsTheSpecModel) {
  // The analysis runs on the loaded model; make sure it is SPEC §3's (A1 yaw row, eq. 46 limits).
  const AircraftModel& m = ice101();
  EXPECT_LT((m.Z_gamma - test::paper_Z_gamma()).cwiseAbs().maxCoeff(), 1e-12);
  const auto lim = test::paper_limits();
  for (int i = 0; i < kSurfaces; ++i) {
    EXPECT_NEAR(m.limits[static_cast<std::size_t>(i)].position_min_rad,
                lim[static_cast<std::size_t>(i)].position_min_rad, 1e-12);
    EXPECT_NEAR(m.limits[static_cast<std::size_t>(i)].position_max_rad,
                lim[static_cast<std::size_t>(i)].position_max_rad, 1e-12);
  }
}

// min over w with w.e = 1 of h(w): the dual of max_along, by random search refined by a shrinking
// random pattern search (h is convex and piecewise linear in the two free coordinates of w).
double min_support_ratio(const SurfaceSet& s, const AxisVector& e, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const int axis = 0 * (e[0] != 0) + 1 * (e[1] != 0) + 2 * (e[2] != 0);
  AxisVector f1 = AxisVector::Zero(), f2 = AxisVector::Zero();
  f1[(axis + 1) % 3] = 1.0;
  f2[(axis + 2) % 3] = 1.0;
  auto h = [&](double a, double b) { return support(s, e + a * f1 + b * f2); };
  double a = 0.0, b = 0.0, best = h(0.0, 0.0);
  for (int trial = 0; trial < 2000; ++trial) {  // global start: the optimum may be far from the axis
    const double ta = 3.0 * g(rng), tb = 3.0 * g(rng), v = h(ta, tb);
    if (v < best) std::tie(best, a, b) = std::make_tuple(v, ta, tb);
  }
  for (double step = 1.0; step > 1e-12;) {
    bool improved = false;
    for (int k = 0; k < 128; ++k) {
      const double da = step * g(rng), db = step * g(rng), v = h(a + da, b + db);
      if (v < best) {
        std::tie(best, a, b) = std::make_tuple(v, a + da, b + db);
        improved = true;
      }
    }
    if (!improved) step *= 0.5;
  }
  return best;
}

TEST(FaultAuthorityAnalysis, LpMatchesTheSupportFunction) {
  // Duality: max{t : t e in Phi} = min over w with w.e = 1 of h(w), h the AMS's support function
  // (closed form for the image of a box). Every w bounds the LP from above; the minimum found by an
  // independent search meets the LP's value; the LP's maximiser is feasible and lands on t e.
  std::mt19937 rng(4);
  std::vector<SurfaceSet> sets = {healthy_set(ice101())};
  for (int s = 0; s < kSurfaces; ++s) {
    const double hi = ice101().limits[static_cast<std::size_t>(s)].position_max_rad;
    sets.push_back(faulty_set(ice101(), s, Fault::kFloat, 0.0));
    sets.push_back(faulty_set(ice101(), s, Fault::kLoss50, 0.0));
    sets.push_back(faulty_set(ice101(), s, Fault::kStuck, 0.1 * hi));
  }
  for (std::size_t k = 0; k < sets.size(); ++k) {
    for (int j = 0; j < kDirections; ++j) {
      SCOPED_TRACE("set " + std::to_string(k) + " " + kDirectionNames[j]);
      const AxisVector e = direction(j);
      SurfaceVector u;
      const double t = max_along(sets[k], e, &u);
      ASSERT_TRUE(std::isfinite(t));
      EXPECT_LT((sets[k].Z * u - t * e).norm(), 1e-12);
      EXPECT_TRUE(((u - sets[k].lo).array() >= 0.0).all() && ((sets[k].hi - u).array() >= 0.0).all());
      const double dual = min_support_ratio(sets[k], e, rng);
      EXPECT_GE(dual, t - 1e-9) << "the LP exceeds a support bound: it accepted an infeasible point";
      EXPECT_LE(dual, t + 1e-3 * std::max(1.0, std::abs(t))) << "the LP is not tight: it missed a basis";
    }
  }
}

TEST(FaultAuthorityAnalysis, HealthyHasAuthorityInEveryDirection) {
  const Margins m = margins(healthy_set(ice101()));
  for (int j = 0; j < kDirections; ++j) EXPECT_GT(m[static_cast<std::size_t>(j)], 0.5) << kDirectionNames[j];
  EXPECT_NEAR(m[0], m[1], 1e-12);  // the layout is left-right symmetric: roll and yaw authority are too
  EXPECT_NEAR(m[4], m[5], 1e-12);
  // Yaw is the scarce axis: AMT differential (1 rad/s^2 per rad) against its roll (1.8255).
  EXPECT_LT(m[4], 0.3 * m[0]);
}

// The headline: an AMT at 0 deg removes one sign of yaw at zero roll. A Farkas certificate, checked
// over the box independently of the LP: w = (c, 0, 1) with c = 0.3 / 3.783 (the elevons' yaw/roll
// ratio) has w^T Z u <= 0 for every deflection when the right AMT gives nothing, so no moment with
// w.m > 0 is attainable: neither yaw > 0 at zero roll nor roll > 0 at zero yaw. Mirrored for the left AMT.
TEST(FaultAuthorityAnalysis, AmtAtZeroRemovesOneYawSignEntirely) {
  const AircraftModel& m = ice101();
  const EffectivenessMatrix Z = m.effectiveness();
  const double c = -Z(2, kLeftElevon) / Z(0, kLeftElevon);  // 0.3 / 3.783
  struct Case {
    int amt;
    AxisVector w;
    int lost_yaw, lost_roll;  // direction indices
  };
  const Case cases[] = {{kRightAmt, AxisVector(c, 0.0, 1.0), 4, 0}, {kLeftAmt, AxisVector(-c, 0.0, -1.0), 5, 1}};
  for (const Case& k : cases) {
    for (Fault f : {Fault::kFloat, Fault::kStuck, Fault::kHardover}) {  // stuck / hard-over at the 0 deg limit
      const SurfaceSet s = faulty_set(m, k.amt, f, 0.0);
      SCOPED_TRACE(std::string(kSurfaceNames[static_cast<std::size_t>(k.amt)]) + " " +
                   kFaultNames[static_cast<int>(f)]);
      EXPECT_LE(support(s, k.w), 1e-15) << "a deflection reaches w^T Z u > 0";
      EXPECT_GT(k.w.dot(direction(k.lost_yaw)), 0.0);
      EXPECT_GT(k.w.dot(direction(k.lost_roll)), 0.0);
      EXPECT_NEAR(max_along(s, direction(k.lost_yaw)), 0.0, 1e-12);
      EXPECT_NEAR(max_along(s, direction(k.lost_roll)), 0.0, 1e-12);
      const Verdict v = analyse(m, s);
      EXPECT_FALSE(v.recoverable) << v.why();
      EXPECT_NEAR(v.worst_fraction, 0.0, 1e-12) << v.why();
      // The other yaw sign is still there, and the pitch axis is untouched.
      EXPECT_GT(max_along(s, direction(k.lost_yaw ^ 1)), 0.5);
      EXPECT_GT(max_along(s, direction(2)), 1.0);
      EXPECT_GT(max_along(s, direction(3)), 1.0);
    }
  }
}

TEST(FaultAuthorityAnalysis, HardoverAtAStopThatNeedsItsTwinAtTheStopIsUnrecoverable) {
  const AircraftModel& m = ice101();
  const double lo_elevon = m.limits[kLeftElevon].position_min_rad, hi_amt = m.limits[kRightAmt].position_max_rad;
  // Elevon at -30: the other elevon must sit at -30 to cancel its roll: no +roll (left) / -roll (right) left.
  EXPECT_FALSE(analyse(m, faulty_set(m, kLeftElevon, Fault::kHardover, lo_elevon)).recoverable);
  EXPECT_FALSE(analyse(m, faulty_set(m, kRightElevon, Fault::kHardover, lo_elevon)).recoverable);
  EXPECT_NEAR(max_along(faulty_set(m, kLeftElevon, Fault::kHardover, lo_elevon), direction(0)), 0.0, 1e-9);
  EXPECT_NEAR(max_along(faulty_set(m, kRightElevon, Fault::kHardover, lo_elevon), direction(1)), 0.0, 1e-9);
  // Elevon at +30: its pitch-down moment cannot even be cancelled (no point with zero roll and pitch).
  EXPECT_FALSE(std::isfinite(max_along(faulty_set(m, kLeftElevon, Fault::kHardover, -lo_elevon), direction(4))));
  // AMT at 60: balanced only by the other AMT at 60.
  EXPECT_FALSE(analyse(m, faulty_set(m, kRightAmt, Fault::kHardover, hi_amt)).recoverable);
  EXPECT_FALSE(analyse(m, faulty_set(m, kLeftAmt, Fault::kHardover, hi_amt)).recoverable);
  // The pitch flap has no roll or yaw: any hard-over of it is recoverable.
  EXPECT_TRUE(analyse(m, faulty_set(m, kPitchFlap, Fault::kHardover, lo_elevon)).recoverable);
  EXPECT_TRUE(analyse(m, faulty_set(m, kPitchFlap, Fault::kHardover, -lo_elevon)).recoverable);
}

TEST(FaultAuthorityAnalysis, FloatAndLossOfAnElevonOrTheFlapAndLossOfAnAmtAreRecoverable) {
  const AircraftModel& m = ice101();
  for (int s : {kLeftElevon, kRightElevon, kPitchFlap}) {
    EXPECT_TRUE(analyse(m, faulty_set(m, s, Fault::kFloat, 0.0)).recoverable) << s;
    EXPECT_TRUE(analyse(m, faulty_set(m, s, Fault::kLoss50, 0.0)).recoverable) << s;
  }
  for (int s : {kLeftAmt, kRightAmt}) {
    const Verdict v = analyse(m, faulty_set(m, s, Fault::kLoss50, 0.0));
    EXPECT_TRUE(v.recoverable) << v.why();
    EXPECT_NEAR(v.worst_fraction, 0.5, 1e-9);  // half the yaw of that sign
  }
}

// ============================================================================ the runs

constexpr double kFaultTime = 8.0;
const char* const kAllocators[] = {"pseudo_inverse", "redistributed_pseudo_inverse", "wls"};

struct RunResult {
  double max_abs_alpha_deg = 0.0, max_abs_beta_deg = 0.0;
  RunMetrics metrics;
  bool bounded = false;        // |alpha| < 30 deg and |beta| < 10 deg over the run
  SurfaceHealth final_health;  // of the faulty surface
  // Reconfiguration-off runs only: the same v, allocated with reconfiguration on by a shadow
  // allocator driving its own (equally faulty) actuators. RMS ||Z gamma - v|| of both over the run.
  double shadow_error_off = 0.0, shadow_error_on = 0.0;
  // Sum of ||Z gamma - v||^2 over the steps before the fault (identical with reconfiguration on and
  // off: nothing differs before it strikes), and the RMS over the steps from the fault on.
  double pre_fault_sq_sum = 0.0, post_fault_error_rms = 0.0;
};

Scenario scenario(const std::string& allocator, bool reconfiguration, int surface, Fault fault) {
  Scenario s = config::load_scenario(test::scenario_path("paper-deadzone"));
  s.allocator = config::load_allocator((test::config_dir() / "allocators" / (allocator + ".yaml")).string());
  s.allocator.name = allocator;
  s.allocator.reconfiguration = reconfiguration ? Reconfiguration::kTruth : Reconfiguration::kNone;
  ScheduledFault f;
  f.surface = surface;
  f.spec.id = "test_fault_runs";
  f.spec.activation_s = kFaultTime;
  switch (fault) {
    case Fault::kStuck:
      f.spec.type = FaultType::kStuck;
      break;  // at the onset value
    case Fault::kHardover:
      f.spec.type = FaultType::kHardover;
      break;  // latched from the command sign
    case Fault::kFloat:
      f.spec.type = FaultType::kFloat;
      break;
    case Fault::kLoss50:
      f.spec.type = FaultType::kLossOfEffectiveness;
      f.spec.factor = 0.5;
      break;
  }
  s.faults = {f};
  return s;
}

RunResult run(const std::string& allocator, bool reconfiguration, int surface, Fault fault, bool with_shadow) {
  const Scenario s = scenario(allocator, reconfiguration, surface, fault);
  ClosedLoop loop(s, test::shipped_settings());
  const EffectivenessMatrix Z = s.aircraft.effectiveness();
  MetricsAccumulator metrics(Z, s.aircraft.limits);
  Scenario s_on = s;
  s_on.allocator.reconfiguration = Reconfiguration::kTruth;
  AllocationStage shadow_alloc = make_allocation_stage(s_on);
  ActuatorStage shadow_act = make_actuator_stage(s_on);
  double sum_off = 0.0, sum_on = 0.0, sum_post = 0.0;
  std::int64_t n_post = 0;
  RunResult r;
  TraceRow row;
  while (!loop.done()) {
    loop.step(row);
    metrics.add(row);
    const double e2 = (Z * row.gamma - row.v).squaredNorm();
    if (row.t_s < kFaultTime) {
      r.pre_fault_sq_sum += e2;
    } else {
      sum_post += e2;
      ++n_post;
    }
    r.max_abs_alpha_deg = std::max(r.max_abs_alpha_deg, std::abs(row.x[0]) * kDegPerRad);
    r.max_abs_beta_deg = std::max(r.max_abs_beta_deg, std::abs(row.x[1]) * kDegPerRad);
    if (with_shadow) {
      const SurfaceVector u = shadow_alloc.allocate(row.v, s.step_s).u;
      const SurfaceVector g = shadow_act.step(u, row.t_s, s.step_s);
      for (int i = 0; i < kSurfaces; ++i)
        shadow_alloc.set_health(i, allocation_health(shadow_act.health(i, row.t_s), s.actuator.slope));
      sum_off += (Z * row.gamma - row.v).squaredNorm();
      sum_on += (Z * g - row.v).squaredNorm();
    }
  }
  r.metrics = metrics.result();
  r.bounded = r.metrics.bounded && r.max_abs_alpha_deg < 30.0 && r.max_abs_beta_deg < 10.0;
  r.final_health = loop.actuators().health(surface, row.t_s);
  const double n = static_cast<double>(r.metrics.steps);
  r.shadow_error_off = std::sqrt(sum_off / n);
  r.shadow_error_on = std::sqrt(sum_on / n);
  r.post_fault_error_rms = n_post > 0 ? std::sqrt(sum_post / static_cast<double>(n_post)) : 0.0;
  return r;
}

struct Case {
  int surface;
  Fault fault;
  int allocator;
  bool fixed() const { return fault == Fault::kStuck || fault == Fault::kHardover; }
  std::string name() const {
    return std::string(kSurfaceNames[static_cast<std::size_t>(surface)]) + " " + kFaultNames[static_cast<int>(fault)] +
           " " + kAllocators[allocator];
  }
};

struct CaseResult {
  Case c;
  RunResult off, on;
  Verdict verdict;
};

// Every case, run once per test binary (the matrix is about 120 runs of 20 s sim).
const std::vector<CaseResult>& matrix() {
  static const std::vector<CaseResult> results = [] {
    std::vector<CaseResult> out;
    for (int s = 0; s < kSurfaces; ++s) {
      for (Fault f : kFaults) {
        for (int a = 0; a < 3; ++a) {
          CaseResult cr;
          cr.c = {s, f, a};
          cr.off = run(kAllocators[a], false, s, f, cr.c.fixed());
          cr.on = run(kAllocators[a], true, s, f, false);
          // The analysis of the fault as it struck (the same in both runs: nothing differs before 8 s).
          cr.verdict = analyse(ice101(), faulty_set(ice101(), s, f, cr.off.final_health.fixed_position_rad));
          out.push_back(cr);
        }
      }
    }
    std::printf("%-48s %-14s | %9s %9s %8s | %9s %9s %8s | shadow off/on\n", "case", "verdict", "off:|a|max", "|b|max",
                "alloc", "on:|a|max", "|b|max", "alloc");
    for (const CaseResult& r : out) {
      std::printf("%-48s %-14s | %9.2f %9.2f %8.3f | %9.2f %9.2f %8.3f | %.3f/%.3f\n", r.c.name().c_str(),
                  r.verdict.recoverable ? "recoverable" : "unrecoverable", r.off.max_abs_alpha_deg,
                  r.off.max_abs_beta_deg, r.off.metrics.allocation_error_rms, r.on.max_abs_alpha_deg,
                  r.on.max_abs_beta_deg, r.on.metrics.allocation_error_rms, r.off.shadow_error_off,
                  r.off.shadow_error_on);
    }
    return out;
  }();
  return results;
}

// What the analysis must say (and does, see FaultAuthorityAnalysis): the hard-overs of either
// elevon (both latch to -30 deg: their command is negative at 8 s) and every AMT fault that
// leaves it at 0 or 60 deg; the right AMT stuck at its onset value (about 1.2 deg) keeps 2 % of
// the +yaw authority.
bool expected_unrecoverable(int surface, Fault f) {
  if (f == Fault::kLoss50) return false;
  if (surface == kLeftAmt || surface == kRightAmt) return true;
  if (surface == kLeftElevon || surface == kRightElevon) return f == Fault::kHardover;
  return false;
}

// One test over the whole matrix (each ctest test is its own process: the matrix runs once).
TEST(FaultRuns, PaperDeadzoneWithAFaultAtEightSeconds) {
  const std::vector<CaseResult>& results = matrix();
  ASSERT_EQ(results.size(), static_cast<std::size_t>(kSurfaces * 4 * 3));

  {
    SCOPED_TRACE("the analysis flags exactly the unrecoverable cases");
    int unrecoverable = 0;
    for (const CaseResult& r : results) {
      EXPECT_EQ(!r.verdict.recoverable, expected_unrecoverable(r.c.surface, r.c.fault))
          << r.c.name() << ": " << r.verdict.why();
      // The verdict does not hinge on the threshold: recoverable cases keep a quarter of the healthy
      // authority in every direction or more (the least: +pitch without an elevon), unrecoverable ones 5 % or less.
      if (r.verdict.recoverable) {
        EXPECT_GE(r.verdict.worst_fraction, 0.25) << r.c.name() << ": " << r.verdict.why();
      } else {
        EXPECT_LE(r.verdict.worst_fraction, 0.05) << r.c.name() << ": " << r.verdict.why();
        ++unrecoverable;
      }
      // Reconfiguration on and off saw the same fault: the same position held.
      EXPECT_TRUE(r.off.final_health.fault_active) << r.c.name();
      EXPECT_EQ(r.off.final_health.fixed_position_rad, r.on.final_health.fixed_position_rad) << r.c.name();
    }
    EXPECT_EQ(unrecoverable, 8 * 3);  // 2 elevon hard-overs + 6 AMT faults, for each allocator
  }
  {
    SCOPED_TRACE("recoverable cases stay bounded: |alpha| < 30 deg, |beta| < 10 deg");
    int checked = 0;
    for (const CaseResult& r : results) {
      if (!r.verdict.recoverable) continue;
      for (const RunResult* rr : {&r.off, &r.on}) {
        EXPECT_TRUE(rr->bounded) << r.c.name() << (rr == &r.off ? ", reconfiguration off" : ", reconfiguration on")
                                 << ": |alpha|max " << rr->max_abs_alpha_deg << " deg, |beta|max "
                                 << rr->max_abs_beta_deg << " deg";
        ++checked;
      }
    }
    EXPECT_EQ(checked, 12 * 3 * 2);
  }
  {
    // The verdict is not merely conservative: with one yaw sign gone, beta runs away whatever the allocator.
    SCOPED_TRACE("AMT cases flagged unrecoverable do diverge");
    for (const CaseResult& r : results) {
      if (r.verdict.recoverable || (r.c.surface != kLeftAmt && r.c.surface != kRightAmt)) continue;
      EXPECT_GT(r.off.max_abs_beta_deg, 10.0) << r.c.name() << ", reconfiguration off";
      EXPECT_GT(r.on.max_abs_beta_deg, 10.0) << r.c.name() << ", reconfiguration on";
    }
  }
  {
    // Stuck and hard-over, recoverable: the same v sequence allocated with reconfiguration on leaves a
    // smaller ||Z gamma - v|| than with it off (the allocator's own part, the controller held fixed).
    SCOPED_TRACE("reconfiguration lowers the allocation error for the same demand");
    int checked = 0;
    for (const CaseResult& r : results) {
      if (!r.verdict.recoverable || !r.c.fixed()) continue;
      EXPECT_LT(r.off.shadow_error_on, r.off.shadow_error_off) << r.c.name();
      EXPECT_NEAR(r.off.shadow_error_off, r.off.metrics.allocation_error_rms, 1e-9) << r.c.name();  // same measure
      ++checked;
    }
    EXPECT_EQ(checked, 4 * 3);  // stuck: both elevons and the flap; hard-over: the flap
  }
  {
    // The criterion on the runs' own metrics, for the recoverable hard-overs (the pitch flap):
    // the fixed surface's large contribution moved to the right-hand side.
    SCOPED_TRACE("reconfiguration lowers the closed-loop allocation_error_rms for hard-overs");
    int checked = 0;
    for (const CaseResult& r : results) {
      if (!r.verdict.recoverable || r.c.fault != Fault::kHardover) continue;
      EXPECT_LT(r.on.metrics.allocation_error_rms, r.off.metrics.allocation_error_rms) << r.c.name();
      ++checked;
    }
    EXPECT_EQ(checked, 3);
  }
}

// ============================================================================ the fault-tolerant preset
//
// The end-to-end fault claims (docs/FAULTS.md), for every surface (not only the cases the analysis calls recoverable),
// hold with config/allocators/wls_fault_tolerant.yaml: wls with W_v = [1, 1, 5.5] (yaw priority) and
// both AMTs pre-deflected to u_d = 3.5 deg (just outside the dead band). With the three presets above
// they do not: every AMT stuck / float / hard-over diverges (checked above), and for surfaces stuck
// near neutral the closed-loop allocation error is higher with reconfiguration on (docs/FAULTS.md).

const char* const kFaultTolerant = "wls_fault_tolerant";

struct FaultTolerantResult {
  Case c;  // c.allocator unused: always kFaultTolerant
  RunResult off, on;
  std::string name() const {
    return std::string(kSurfaceNames[static_cast<std::size_t>(c.surface)]) + " " +
           kFaultNames[static_cast<int>(c.fault)] + " " + kFaultTolerant;
  }
};

// 20 surface x fault cases, reconfiguration off and on: 40 runs, once per test binary.
const std::vector<FaultTolerantResult>& fault_tolerant_matrix() {
  static const std::vector<FaultTolerantResult> results = [] {
    std::vector<FaultTolerantResult> out;
    for (int s = 0; s < kSurfaces; ++s) {
      for (Fault f : kFaults) {
        FaultTolerantResult r;
        r.c = {s, f, -1};
        r.off = run(kFaultTolerant, false, s, f, false);
        r.on = run(kFaultTolerant, true, s, f, false);
        out.push_back(r);
      }
    }
    std::printf("%-48s | %9s %9s %8s %8s | %9s %9s %8s %8s\n", "case", "off:|a|max", "|b|max", "alloc", "post",
                "on:|a|max", "|b|max", "alloc", "post");
    for (const FaultTolerantResult& r : out) {
      std::printf("%-48s | %9.2f %9.2f %8.4f %8.4f | %9.2f %9.2f %8.4f %8.4f\n", r.name().c_str(),
                  r.off.max_abs_alpha_deg, r.off.max_abs_beta_deg, r.off.metrics.allocation_error_rms,
                  r.off.post_fault_error_rms, r.on.max_abs_alpha_deg, r.on.max_abs_beta_deg,
                  r.on.metrics.allocation_error_rms, r.on.post_fault_error_rms);
    }
    return out;
  }();
  return results;
}

TEST(FaultRunsFaultTolerantWls, PresetIsWlsWithYawPriorityAndSplitAmtBias) {
  // What the claims below are made with (so a retuned preset shows here, not as a mystery failure).
  const AllocatorConfig a =
      config::load_allocator((test::config_dir() / "allocators" / "wls_fault_tolerant.yaml").string());
  EXPECT_EQ(a.kind, AllocatorKind::kWls);
  EXPECT_GT(a.wls.W_v_diagonal[2], a.wls.W_v_diagonal[0]);  // yaw weighted above roll
  EXPECT_GT(a.wls.u_desired[kLeftAmt], 0.0);                // both AMTs pre-deflected, the same
  EXPECT_EQ(a.wls.u_desired[kLeftAmt], a.wls.u_desired[kRightAmt]);
  EXPECT_TRUE(a.wls.u_desired.head<3>().isZero(0.0));  // elevons and flap: no bias
  // The paper scenarios keep their allocator (their numbers are the paper's).
  EXPECT_EQ(config::load_scenario(test::scenario_path("paper-deadzone")).allocator.name, "pseudo_inverse");
}

TEST(FaultRunsFaultTolerantWls, EverySurfaceAndFaultStaysBounded) {
  const auto& results = fault_tolerant_matrix();
  ASSERT_EQ(results.size(), static_cast<std::size_t>(kSurfaces * 4));
  for (const FaultTolerantResult& r : results) {
    for (const RunResult* rr : {&r.off, &r.on}) {
      EXPECT_TRUE(rr->bounded) << r.name() << (rr == &r.off ? ", reconfiguration off" : ", reconfiguration on")
                               << ": |alpha|max " << rr->max_abs_alpha_deg << " deg, |beta|max " << rr->max_abs_beta_deg
                               << " deg";
    }
    EXPECT_TRUE(r.off.final_health.fault_active) << r.name();
  }
}

TEST(FaultRunsFaultTolerantWls, ReconfigurationLowersTheClosedLoopAllocationErrorForEveryStuckAndHardover) {
  int checked = 0;
  for (const FaultTolerantResult& r : fault_tolerant_matrix()) {
    // The runs are identical up to the fault, so comparing the run's allocation_error_rms (metrics.json)
    // compares the post-fault windows: check that, and that both measures agree on the verdict.
    EXPECT_EQ(r.off.pre_fault_sq_sum, r.on.pre_fault_sq_sum) << r.name();
    if (r.c.fault != Fault::kStuck && r.c.fault != Fault::kHardover) continue;
    EXPECT_LT(r.on.metrics.allocation_error_rms, r.off.metrics.allocation_error_rms) << r.name();
    EXPECT_LT(r.on.post_fault_error_rms, r.off.post_fault_error_rms) << r.name();
    EXPECT_EQ(r.off.final_health.fixed_position_rad, r.on.final_health.fixed_position_rad) << r.name();
    ++checked;
  }
  EXPECT_EQ(checked, 2 * kSurfaces);
}

}  // namespace
}  // namespace fcs
