// Profile::between and the look-ahead helpers: time-optimal 1-D profiles from (0, v0, a0) to (D, v1, a1) as
// a velocity change to a cruise speed v_p, a cruise, and a velocity change to the end state (profile.hpp).
#include "sim/rcs/profile.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "sim/rcs/messages.hpp"

namespace rds {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRelTol = 1e-12;  // a distance "fits" to this fraction of D; inputs may exceed limits by it

double sq(double x) {
  return x * x;
}

struct Segment {
  double duration = 0, jerk = 0, a0 = 0;  // constant jerk from acceleration a0
};

// A velocity change (v, a) → (v_target, 0), or its time reverse: up to 3 segments, its time and distance.
struct Change {
  std::array<Segment, 3> seg{};
  int n = 0;
  double time = 0, dist = 0;

  void push(double duration, double jerk, double a0) {
    if (duration > 0) seg[n++] = {duration, jerk, a0};
  }
  void integrate(double v) {
    time = dist = 0;
    for (int k = 0; k < n; ++k) {
      const double t = seg[k].duration, a = seg[k].a0, j = seg[k].jerk;
      dist += v * t + a * t * t / 2 + j * t * t * t / 6;
      v += a * t + j * t * t / 2;
      time += t;
    }
  }
};

// The speed at which a state's acceleration reaches 0 when brought there as fast as J allows. A change to a
// speed above it accelerates (jerk first towards +A), one below it brakes. Ramps have a = 0: the speed.
double natural_speed(ProfileKind kind, const BoundaryState& s, const ProfileLimits& lim) {
  return kind == ProfileKind::Ramp ? s.v : s.v + s.a * std::fabs(s.a) / (2 * lim.j);
}

// An end state seen backwards in time: the same speed, the acceleration negated.
BoundaryState reversed(const BoundaryState& s) {
  return {s.v, -s.a};
}

// Time-optimal change (v, a) → (vt, 0). Ramp: one constant-A segment. Smooth, in the direction s of the
// change: jerk a to the peak a_p, hold a_p, jerk a_p to 0, with the speed gain (a_p² − a²)/(2J) + a_p·t_hold
// + a_p²/(2J) = Δv: a_p = √(J·Δv + a²/2) without a hold, else a_p = A.
// The segments only (not integrated): change_from reverses them and integrates the result itself.
Change change_segments(ProfileKind kind, const BoundaryState& from, double vt, const ProfileLimits& lim) {
  Change c;
  const double A = lim.a, J = lim.j, v = from.v, a = from.a;
  if (kind == ProfileKind::Ramp) {
    c.push(std::fabs(vt - v) / A, 0, vt >= v ? A : -A);
  } else {
    const double s = vt >= natural_speed(kind, from, lim) ? 1.0 : -1.0;
    const double an = s * a, dv = s * (vt - v);
    double ap = std::sqrt(std::max(0.0, J * dv + an * an / 2)), hold = 0;
    if (ap > A) {
      ap = A;
      hold = (dv - (2 * A * A - an * an) / (2 * J)) / A;
    }
    c.push((ap - an) / J, s * J, a);
    c.push(hold, 0, s * ap);
    c.push(ap / J, -s * J, s * ap);
  }
  return c;
}

// The same change with its time and distance.
Change change_to(ProfileKind kind, const BoundaryState& from, double vt, const ProfileLimits& lim) {
  Change c = change_segments(kind, from, vt, lim);
  c.integrate(from.v);
  return c;
}

// The change (vt, 0) → end is the time reverse of reversed(end) → (vt, 0): its segments in reverse order,
// the same jerks, each starting at minus the acceleration the reversed one ends with.
Change change_from(ProfileKind kind, double vt, const BoundaryState& end, const ProfileLimits& lim) {
  const Change r = change_segments(kind, reversed(end), vt, lim);
  Change c;
  for (int k = r.n - 1; k >= 0; --k) {
    const Segment& g = r.seg[k];
    c.push(g.duration, g.jerk, -(g.a0 + g.jerk * g.duration));
  }
  c.integrate(vt);
  return c;
}

struct Problem {
  ProfileKind kind;
  double distance;
  BoundaryState start, end;
  ProfileLimits lim;
  double tol() const { return kRelTol * distance; }
};

// One candidate of between()'s structure: the two changes through the cruise speed vp.
struct Plan {
  Change start, end;
  double vp = 0, rest = 0;  // rest = distance left for the cruise (< 0: the changes alone are too long)
  double cruise_time() const { return vp > 0 ? std::max(rest, 0.0) / vp : 0; }
  double time() const { return start.time + cruise_time() + end.time; }
};

Plan plan_at(const Problem& pb, double vp) {
  Plan p;
  p.vp = vp;
  p.start = change_to(pb.kind, pb.start, vp, pb.lim);
  p.end = change_from(pb.kind, vp, pb.end, pb.lim);
  p.rest = pb.distance - p.start.dist - p.end.dist;
  return p;
}

// The two changes are not longer than the distance (+ tol) ...
bool changes_fit(const Plan& p, double tol) {
  return p.rest >= -tol;
}

// ... and what is left can be cruised (not at speed 0). Searches bisect with tol = 0, so that a found speed
// is not biased by the tolerance; the tolerance admits boundary states that fit only to rounding.
bool fits(const Plan& p, double tol) {
  return changes_fit(p, tol) && (p.vp > 0 || p.rest <= tol);
}

// Bisection to adjacent doubles between a and b, where ok(a) != ok(b); returns the side on which ok holds.
template <class Ok>
double boundary(double a, double b, const Ok& ok) {
  const bool ok_a = ok(a);
  for (int k = 0; k < 200; ++k) {
    const double m = 0.5 * (a + b);
    if (m <= std::min(a, b) || m >= std::max(a, b)) break;
    (ok(m) == ok_a ? a : b) = m;
  }
  return ok_a ? a : b;
}

// Minimum of f on [a, b] by golden section (f unimodal near the scanned best point), to ~1e-15 relative.
template <class F>
double golden_min(double a, double b, const F& f) {
  constexpr double r = 0.6180339887498949;
  double x1 = b - r * (b - a), x2 = a + r * (b - a), f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < 100 && b - a > 1e-15 * b; ++k) {
    if (f1 <= f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - r * (b - a), f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + r * (b - a), f2 = f(x2);
    }
  }
  return f1 <= f2 ? x1 : x2;
}

// Peak acceleration of the accelerating change (v, a) → (vp, 0), vp above its natural speed (change_to
// with s = +1; a² is the same for an end state and its reverse).
double peak_acc(const BoundaryState& s, double vp, const ProfileLimits& lim) {
  return std::min(lim.a, std::sqrt(std::max(0.0, lim.j * (vp - s.v) + s.a * s.a / 2)));
}

// d'(vp) of the two accelerating changes: each contributes vp/a_p + a_p/(2J) (the distance grows with the
// speed before the last jerk phase, vp − a_p²/(2J), over a_p, plus a_p/J for that phase); ∞ where a change
// vanishes (a_p = 0).
double no_cruise_slope(const Problem& pb, double vp) {
  double slope = 0;
  for (const BoundaryState* s : {&pb.start, &pb.end}) {
    const double ap = peak_acc(*s, vp, pb.lim);
    slope += vp / ap + ap / (2 * pb.lim.j);
  }
  return slope;
}

// Next guess for the root of rest(vp) = 0 from p. Where both changes hold A, d(vp) = vp²/A + A·vp/J + C
// exactly, so the quadratic gives the root of that piece at once; elsewhere a Newton step.
double next_guess(const Problem& pb, const Plan& p) {
  const double A = pb.lim.a, J = pb.lim.j, x = p.vp;
  if (peak_acc(pb.start, x, pb.lim) == A && peak_acc(pb.end, x, pb.lim) == A) {
    const double k = A / J, c = p.rest + x * x / A + k * x;  // D − C
    return A / 2 * (std::sqrt(k * k + 4 * c / A) - k);
  }
  return x + p.rest / no_cruise_slope(pb, x);
}

// Shrinks lo (fits) < hi (does not) to adjacent doubles by probing next to the side the search ended on
// (a converged iterate is within a few ulps of the boundary); bisection if that takes too long.
template <class Eval>
Plan adjacent_fit(Plan lo, Plan hi, bool from_lo, const Eval& eval) {
  for (int k = 0; k < 8; ++k) {
    const double probe = from_lo ? std::nextafter(lo.vp, hi.vp) : std::nextafter(hi.vp, lo.vp);
    if (probe >= hi.vp || probe <= lo.vp) return lo;
    const Plan p = eval(probe);
    if (changes_fit(p, 0) != from_lo) return changes_fit(p, 0) ? p : lo;  // the boundary is crossed
    (from_lo ? lo : hi) = p;
  }
  return eval(boundary(lo.vp, hi.vp, [&](double vp) { return changes_fit(eval(vp), 0); }));
}

// Largest vp ∈ [v_lo, V] whose two changes fit, given both plans (at_lo fits to the tolerance, at_v does
// not): above both natural speeds both changes accelerate towards vp, so their distance increases with vp
// and the time with a cruise decreases (d'(vp) ≥ vp·t'(vp)). Ramp: (2·vp² − v0² − v1²)/(2A) = D in closed
// form; Smooth: a bracketed Newton (quadratic steps where both changes reach A), falling back to bisection
// when a step leaves the bracket or does not halve the remaining distance. Both end at the same adjacent
// doubles the plain bisection found (about 60 plan evaluations, now typically 4–8).
Plan peak_plan(const Problem& pb, const Plan& at_lo, const Plan& at_v) {
  if (!changes_fit(at_lo, 0)) return at_lo;  // fits only to the tolerance
  auto eval = [&](double vp) { return plan_at(pb, vp); };
  Plan lo = at_lo, hi = at_v;
  if (pb.kind == ProfileKind::Ramp) {
    const double vp = std::sqrt(pb.lim.a * pb.distance + (sq(pb.start.v) + sq(pb.end.v)) / 2);
    if (!(vp > lo.vp && vp < hi.vp)) return adjacent_fit(lo, hi, true, eval);
    const Plan p = eval(vp);
    if (changes_fit(p, 0)) return p;  // as computed (it need not be the largest double that fits)
    return adjacent_fit(lo, p, false, eval);
  }
  Plan p = hi;
  bool bisect = false;  // the last step did not halve |rest|
  for (int k = 0; k < 100; ++k) {
    double x = next_guess(pb, p);
    if (!bisect && std::fabs(x - p.vp) <= 4e-16 * x) break;  // p is within a few ulps of the boundary
    const bool newton = !bisect && x > lo.vp && x < hi.vp;
    if (!newton) x = 0.5 * (lo.vp + hi.vp);
    if (x <= lo.vp || x >= hi.vp) return lo;  // adjacent doubles
    const double last_rest = p.rest;
    p = eval(x);
    (changes_fit(p, 0) ? lo : hi) = p;
    bisect = newton && std::fabs(p.rest) > 0.5 * std::fabs(last_rest);
  }
  return adjacent_fit(lo, hi, changes_fit(p, 0), eval);
}

// Below the larger natural speed v_lo (Smooth only) the distance is not monotone in vp: it has a cusp (a
// local minimum, ~√δ on either side) at the smaller natural speed, where one change vanishes, and a dip also
// moves the jerk phases to a lower speed (from (0.3, −A) to (0.3, +A) with A = 2, J = 10 it covers 0.052
// at vp = 0 instead of 0.067 at vp = 0.1). So: sample 128 speeds plus both natural speeds, bisect each
// feasibility boundary between neighbours (no cruise there), refine the best sample by golden section.
std::optional<Plan> best_below(const Problem& pb, double v_lo) {
  constexpr int kScan = 128;
  std::array<double, kScan + 3> vs{};
  for (int k = 0; k <= kScan; ++k) vs[k] = v_lo * k / kScan;
  vs[kScan + 1] = std::clamp(natural_speed(pb.kind, pb.start, pb.lim), 0.0, v_lo);
  vs[kScan + 2] = std::clamp(natural_speed(pb.kind, reversed(pb.end), pb.lim), 0.0, v_lo);
  std::sort(vs.begin(), vs.end());
  auto time_at = [&](double vp) {
    const Plan p = plan_at(pb, vp);
    return fits(p, pb.tol()) ? p.time() : kInf;
  };
  auto exact = [&](double vp) { return fits(plan_at(pb, vp), 0); };
  double best = kInf, best_vp = 0;
  size_t best_k = vs.size();
  auto consider = [&](double vp, double t, size_t k) {  // t = time_at(vp), each speed planned once
    if (t < best) best = t, best_vp = vp, best_k = k;
  };
  bool prev_fit = false;
  for (size_t k = 0; k < vs.size(); ++k) {
    const double t = time_at(vs[k]);
    const bool f = t < kInf;
    if (f) consider(vs[k], t, k);
    if (k > 0 && f != prev_fit) {
      const double b = boundary(vs[k - 1], vs[k], exact);
      consider(b, time_at(b), vs.size());
    }
    prev_fit = f;
  }
  if (best == kInf) return std::nullopt;
  if (best_k < vs.size()) {  // a cruise may pay off between two samples
    const double lo = vs[best_k > 0 ? best_k - 1 : 0], hi = vs[std::min(best_k + 1, vs.size() - 1)];
    const double g = golden_min(lo, hi, time_at);
    consider(g, time_at(g), vs.size());
  }
  return plan_at(pb, best_vp);
}

std::optional<Plan> best_plan(const Problem& pb) {
  const double V = pb.lim.v;
  const Plan at_v = plan_at(pb, V);
  if (fits(at_v, pb.tol())) return at_v;  // V reached, with a cruise
  const double v_lo = std::clamp(
      std::max(natural_speed(pb.kind, pb.start, pb.lim), natural_speed(pb.kind, reversed(pb.end), pb.lim)),
      0.0, V);
  const Plan at_lo = plan_at(pb, v_lo);
  if (changes_fit(at_lo, pb.tol())) return peak_plan(pb, at_lo, at_v);  // peak below V
  if (pb.kind == ProfileKind::Smooth) return best_below(pb, v_lo);
  return std::nullopt;  // ramps: every vp below v_lo needs at least as much distance
}

std::optional<std::string> check_state(const char* name, const BoundaryState& s, const Problem& pb) {
  const ProfileLimits& L = pb.lim;
  // Formatted only on failure: two snprintf calls cost more than planning a whole profile at V.
  auto state = [&] {
    return std::string(name) + " state (v = " + format_text("%.6g", s.v) +
           ", a = " + format_text("%.6g", s.a) + ")";
  };
  if (!(s.v >= 0 && s.v <= L.v * (1 + kRelTol)))
    return "profile: " + state() + ": speed outside [0, V = " + format_text("%.6g", L.v) + "]";
  if (!(std::fabs(s.a) <= L.a * (1 + kRelTol)))
    return "profile: " + state() + ": acceleration outside [-A, A], A = " + format_text("%.6g", L.a);
  if (pb.kind == ProfileKind::Ramp && s.a != 0)
    return "profile: " + state() + ": ramp profiles need a = 0 at both ends (their acceleration jumps)";
  return std::nullopt;
}

// The inputs between() refuses; on success the states are clamped into the limits (they may exceed them by
// the relative tolerance).
std::optional<std::string> validate(Problem& pb) {
  const ProfileLimits& L = pb.lim;
  const bool smooth = pb.kind == ProfileKind::Smooth;
  if (!(L.v > 0 && L.a > 0 && (!smooth || L.j > 0)) || !std::isfinite(L.v) || !std::isfinite(L.a) ||
      (smooth && !std::isfinite(L.j)))
    return "profile: limits must be positive and finite (V = " + format_text("%.6g", L.v) +
           ", A = " + format_text("%.6g", L.a) + ", J = " + format_text("%.6g", L.j) + ")";
  if (!(pb.distance >= 0) || !std::isfinite(pb.distance))
    return "profile: distance must be finite and >= 0 (the path parameter moves forward), got " +
           format_text("%.6g", pb.distance);
  if (auto bad = check_state("start", pb.start, pb)) return bad;
  if (auto bad = check_state("end", pb.end, pb)) return bad;
  for (BoundaryState* s : {&pb.start, &pb.end})
    *s = {std::clamp(s->v, 0.0, L.v), std::clamp(s->a, -L.a, L.a)};
  // Bringing a to 0 passes through the natural speed; it must lie within 0 ≤ v ≤ V.
  const double ns = natural_speed(pb.kind, pb.start, L), ne = natural_speed(pb.kind, reversed(pb.end), L);
  const double lo = -kRelTol * L.v, hi = L.v * (1 + kRelTol);
  if (!(ns >= lo && ns <= hi))
    return "profile: start state (v = " + format_text("%.6g", pb.start.v) +
           ", a = " + format_text("%.6g", pb.start.a) +
           ") leaves 0 <= v <= V before its acceleration can reach 0 (at v = " + format_text("%.6g", ns) +
           ")";
  if (!(ne >= lo && ne <= hi))
    return "profile: end state (v = " + format_text("%.6g", pb.end.v) +
           ", a = " + format_text("%.6g", pb.end.a) +
           ") can only be entered from outside 0 <= v <= V (from v = " + format_text("%.6g", ne) +
           " at a = 0)";
  return std::nullopt;
}

// Lowest speed (a = 0) reached by braking from the start within the distance: ramp √(v0² − 2·A·D); smooth by
// bisection between 0 and the natural speed. The smooth braking distance is not monotone in the target
// below ~A²/(2J) (the jerk time is spent at a lower speed), so a lower speed may also fit; for messages only.
double lowest_braking_speed(const Problem& pb) {
  if (pb.kind == ProfileKind::Ramp)
    return std::sqrt(std::max(0.0, sq(pb.start.v) - 2 * pb.lim.a * pb.distance));
  auto fit = [&](double vt) { return change_to(pb.kind, pb.start, vt, pb.lim).dist <= pb.distance; };
  const double ns = std::clamp(natural_speed(pb.kind, pb.start, pb.lim), 0.0, pb.lim.v);
  if (fit(0)) return 0;
  if (!fit(ns)) return ns;
  return boundary(0.0, ns, fit);
}

// Why the end state is out of reach: accelerating (or braking) as hard as the limits allow ends short of
// its speed, or reaches the speed but not with its acceleration.
std::string unreachable(const Problem& pb) {
  std::string text = "profile: end state (v = " + format_text("%.6g", pb.end.v) +
                     ", a = " + format_text("%.6g", pb.end.a) + ") is not reachable within distance " +
                     format_text("%.6g", pb.distance) + " from (v = " + format_text("%.6g", pb.start.v) +
                     ", a = " + format_text("%.6g", pb.start.a) + "): ";
  const double ns = natural_speed(pb.kind, pb.start, pb.lim);
  const bool up = natural_speed(pb.kind, reversed(pb.end), pb.lim) >= ns;
  const double best =
      up ? Profile::reachable_speed(pb.kind, pb.distance, pb.start, pb.lim) : lowest_braking_speed(pb);
  if (up && best < pb.end.v)
    text += "too short to accelerate";
  else if (!up && best > pb.end.v)
    text += "too short to brake";
  else
    text += "too short to end with acceleration " + format_text("%.6g", pb.end.a);
  return text + "; the best reachable end speed is " + format_text("%.6g", best) + " (a = 0)";
}

// Smooth change v0 → vt (a = 0 at both ends) over D. With A reached (vt − v0 ≥ A²/J) its distance is
// (vt² − v0²)/(2A) + (A/(2J))·(vt + v0), a quadratic in vt. Without, each jerk phase lasts s = √((vt − v0)/J)
// and D = 2·v0·s + J·s³: Cardano, s = u − p/(3u), written as −q/(u² + p/3 + (p/(3u))²) against cancellation.
double smooth_reach_from_a0(double v0, double D, const ProfileLimits& lim) {
  const double A = lim.a, J = lim.j, k = A * A / J;
  const double vt = (-k + std::sqrt(sq(k - 2 * v0) + 8 * A * D)) / 2;
  if (vt - v0 >= k) return vt;
  const double p = 2 * v0 / J, q = -D / J;  // s³ + p·s + q = 0
  const double u = std::cbrt(-q / 2 + std::sqrt(q * q / 4 + p * p * p / 27));
  const double s = -q / (u * u + p / 3 + sq(p / (3 * u)));
  return v0 + J * s * s;
}

Problem make_problem(ProfileKind kind, double distance, const BoundaryState& start, const BoundaryState& end,
                     const ProfileLimits& limits) {
  return {kind, distance, start, end, limits};
}

}  // namespace

struct Profile::Builder {
  static Profile build(const Problem& pb, const Plan& plan) {
    Profile pr;
    pr.length_ = pb.distance;
    pr.v_start_ = pb.start.v, pr.a_start_ = pb.start.a;
    pr.v_end_ = pb.end.v, pr.a_end_ = pb.end.a;
    for (int k = 0; k < plan.start.n; ++k)
      pr.add(plan.start.seg[k].duration, plan.start.seg[k].jerk, plan.start.seg[k].a0);
    pr.add(plan.cruise_time(), 0, 0);
    for (int k = 0; k < plan.end.n; ++k)
      pr.add(plan.end.seg[k].duration, plan.end.seg[k].jerk, plan.end.seg[k].a0);
    return pr;
  }
};

Expected<Profile> Profile::between(ProfileKind kind, double distance, const BoundaryState& start,
                                   const BoundaryState& end, const ProfileLimits& limits) {
  Problem pb = make_problem(kind, distance, start, end, limits);
  if (auto bad = validate(pb)) return Error{*bad};
  const std::optional<Plan> plan = best_plan(pb);
  if (!plan) return Error{unreachable(pb)};
  return Builder::build(pb, *plan);
}

Expected<Profile> Profile::with_cruise_speed(ProfileKind kind, double distance, const BoundaryState& start,
                                             const BoundaryState& end, double v_cruise,
                                             const ProfileLimits& limits) {
  Problem pb = make_problem(kind, distance, start, end, limits);
  if (auto bad = validate(pb)) return Error{*bad};
  if (!(v_cruise >= 0 && v_cruise <= limits.v))
    return Error{"profile: cruise speed " + format_text("%.6g", v_cruise) +
                 " outside [0, V = " + format_text("%.6g", limits.v) + "]"};
  const Plan plan = plan_at(pb, v_cruise);
  if (!fits(plan, pb.tol()))
    return Error{"profile: the velocity changes through cruise speed " + format_text("%.6g", v_cruise) +
                 " need distance " + format_text("%.6g", distance - plan.rest) + ", not " +
                 format_text("%.6g", distance)};
  return Builder::build(pb, plan);
}

double Profile::reachable_speed(ProfileKind kind, double distance, const BoundaryState& from,
                                const ProfileLimits& limits) {
  const double V = limits.v;
  auto fit = [&](double vt) { return change_to(kind, from, vt, limits).dist <= distance; };
  const double ns = std::min(natural_speed(kind, from, limits), V);
  if (fit(V)) return V;
  if (!fit(ns)) return ns;
  if (kind == ProfileKind::Smooth && from.a != 0) return boundary(ns, V, fit);
  double vt = std::min(V, kind == ProfileKind::Ramp ? std::sqrt(sq(from.v) + 2 * limits.a * distance)
                                                    : smooth_reach_from_a0(from.v, distance, limits));
  // Rounding vt to a double moves the distance of a short change by far more than an ulp (d ∝ √Δv for
  // Smooth, ∝ Δv for ramps): step down to a speed whose change fits, else bisect.
  for (int k = 0; k < 8 && !fit(vt); ++k) vt = std::nextafter(vt, 0.0);
  return fit(vt) ? vt : boundary(ns, vt, fit);
}

double Profile::max_entry_speed(ProfileKind kind, double distance, double v_end,
                                const ProfileLimits& limits) {
  return reachable_speed(kind, distance, {v_end, 0}, limits);
}

}  // namespace rds
