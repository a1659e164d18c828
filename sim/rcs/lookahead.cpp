// Look-ahead, the 1-D junction-speed planner along a chain of path segments (lookahead.hpp).
//
// Breakpoints. A junction where the speed may have to be lower than on either side (a junction limit below
// the segments' v_max) or where v_max or the acceleration or jerk limit changes is a breakpoint; the segments
// between two breakpoints form a group planned as ONE profile over their summed length under the group's
// v_max, so a straight chain moves exactly like one motion (its acceleration does not pass 0 at interior
// junctions). Groups join with a = 0: at a binding junction limit the speed has a local minimum, where a C1
// speed has a = 0; at a binding v_max change the speed is at the lower side's limit, the end or start of a
// cruise there (accelerating through the step would mean leaving that limit before it: a = 0 is the natural
// join, not a proven optimum).
//
// Breakpoint speeds, the classic two passes over the breakpoints: each is capped by its limit (junction
// limit and both groups' v_max); backward from rest at the end, v_b ≤ max_entry_speed over the following
// group to the next breakpoint's speed; forward from v_start, v_b ≤ reachable_speed over the preceding
// group. After both passes every group's change fits its length: where the forward pass lowered v_b it is
// the speed a full acceleration reaches, elsewhere the backward bound holds, and a lower speed only shortens
// a braking. Profile::between then joins neighbouring breakpoints (rest_to_rest when both are at rest, the
// exact closed form of "one motion").
//
// Merging. A breakpoint whose speed ends below its own limit (limited by reachability, not binding) forces a
// needless a = 0: its two groups are merged into one profile and the chain re-planned (a merge raises no
// bound elsewhere: reachability over a longer group is at least that over its parts). The merged profile may
// pass the junction faster than the a = 0 plan did (it arrives still accelerating or already braking), so
// it is checked where it passes each junction limit and, where the v_max of its segments differ, over each
// slower segment; a merge that breaks a limit, or makes the whole chain slower, is undone and the breakpoint
// kept (at a = 0 below its limit: feasible, not time-optimal). Change to the brief: a group merged across a
// v_max change needs one profile limit, and neither choice is always right (the larger one is fast but may
// overrun the slower segment; the smaller one is safe but slows the faster segment), so both are tried and
// the faster feasible one is kept. A merged group keeps the lower acceleration and jerk limit of the two
// (safe on both; the merge is refused when that makes the chain slower). Every merge removes a breakpoint and
// every refusal marks one kept, so the loop ends after at most two plans per breakpoint.
//
// A v_start from which the chain cannot stop in time is an error: a profile from it would break a limit.
#include "sim/rcs/lookahead.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include "sim/rcs/messages.hpp"

namespace rds {
namespace {

constexpr double kTol = 1e-12;  // relative: a merged profile keeps a limit it exceeds by at most this much

struct Chain {
  ProfileKind kind;
  const std::vector<ChainSegment>& seg;
  const std::vector<double>& jl;  // junction limits
  double v_start;
  ProfileLimits lim;      // a, j of the path
  std::vector<double> s;  // (nseg + 1) where each segment starts along the chain; s.back() = length

  double a(int k) const { return seg[k].a_max > 0 ? std::min(seg[k].a_max, lim.a) : lim.a; }
  double j(int k) const { return seg[k].j_max > 0 ? std::min(seg[k].j_max, lim.j) : lim.j; }
};

Chain make_chain(ProfileKind kind, const std::vector<ChainSegment>& seg, const std::vector<double>& jl,
                 double v_start, const ProfileLimits& lim) {
  Chain c{kind, seg, jl, v_start, lim, {0.0}};
  for (const ChainSegment& g : seg) c.s.push_back(c.s.back() + g.length);
  return c;
}

struct Group {
  int first = 0, last = 0;
  double v_max = 0, a = 0, j = 0;
  ProfileLimits limits() const { return {v_max, a, j}; }
};

double length(const Chain& c, const Group& g) {
  return c.s[g.last + 1] - c.s[g.first];
}

// Junction k (between segments k and k+1) where the speed may have to drop below both sides' limit, or the
// profile's limits change.
bool may_drop(const Chain& c, int k) {
  return c.seg[k].v_max != c.seg[k + 1].v_max || c.jl[k] < c.seg[k].v_max || c.a(k) != c.a(k + 1) ||
         c.j(k) != c.j(k + 1);
}

std::vector<Group> initial_groups(const Chain& c) {
  std::vector<Group> gs{{0, 0, c.seg[0].v_max, c.a(0), c.j(0)}};
  for (int k = 1; k < static_cast<int>(c.seg.size()); ++k) {
    if (may_drop(c, k - 1))
      gs.push_back({k, k, c.seg[k].v_max, c.a(k), c.j(k)});
    else
      gs.back().last = k;
  }
  return gs;
}

// Speeds at the group boundaries (ngroups + 1): the start, the breakpoints, the end.
struct Speeds {
  std::vector<double> v, cap;
};

Speeds caps(const Chain& c, const std::vector<Group>& gs) {
  const size_t m = gs.size();
  Speeds sp;
  sp.cap.assign(m + 1, 0.0);
  sp.cap[0] = c.v_start;
  for (size_t b = 1; b < m; ++b) sp.cap[b] = std::min({c.jl[gs[b - 1].last], gs[b - 1].v_max, gs[b].v_max});
  sp.v = sp.cap;
  return sp;
}

// Backward from rest: lowers every breakpoint to what can still slow down to the next one; returns the
// highest start speed from which the first group can.
double backward_pass(const Chain& c, const std::vector<Group>& gs, Speeds& sp) {
  const size_t m = gs.size();
  auto entry = [&](size_t g) {
    return Profile::max_entry_speed(c.kind, length(c, gs[g]), sp.v[g + 1], gs[g].limits());
  };
  for (size_t b = m - 1; b >= 1; --b) sp.v[b] = std::min(sp.v[b], entry(b));
  return entry(0);
}

// Forward from v_start: lowers every breakpoint to what the preceding group can accelerate to.
void forward_pass(const Chain& c, const std::vector<Group>& gs, Speeds& sp) {
  for (size_t b = 1; b < gs.size(); ++b) {
    const BoundaryState from{sp.v[b - 1], 0};
    const double reach = Profile::reachable_speed(c.kind, length(c, gs[b - 1]), from, gs[b - 1].limits());
    sp.v[b] = std::min(sp.v[b], reach);
  }
}

Expected<Profile> group_profile(const Chain& c, const Group& g, double v_in, double v_out) {
  if (v_in == 0 && v_out == 0) return Profile::rest_to_rest(c.kind, length(c, g), g.limits());
  return Profile::between(c.kind, length(c, g), {v_in, 0}, {v_out, 0}, g.limits());
}

// A merged group keeps the junction limits it passes and the v_max of its slower segments. Fills the speeds
// at its interior junctions.
bool keeps_limits(const Chain& c, const ChainGroup& g, std::vector<double>& junction_v) {
  const Profile& p = g.profile;
  for (int k = g.first; k < g.last; ++k) {
    junction_v[k] = p.sample(p.time_at_position(c.s[k + 1] - g.s0)).v;
    if (junction_v[k] > c.jl[k] * (1 + kTol)) return false;
  }
  for (int k = g.first; k <= g.last; ++k) {
    if (c.seg[k].v_max >= g.v_max) continue;  // the profile's own limit covers it
    const double ta = p.time_at_position(c.s[k] - g.s0), tb = p.time_at_position(c.s[k + 1] - g.s0);
    if (p.max_speed(ta, tb) > c.seg[k].v_max * (1 + kTol)) return false;
  }
  return true;
}

std::string too_fast(double v_start, double v_stop) {
  return "look-ahead: start speed " + format_text("%.6g", v_start) +
         " m/s is too fast to keep the chain's speed limits and " + "stop at its end (at most " +
         format_text("%.6g", v_stop) +
         " m/s); the best the robot can do is to brake as hard as the limits allow";
}

// One plan of the chain for a grouping; slack[b]: boundary b is a breakpoint below its own limit.
struct Attempt {
  ChainPlan plan;
  std::vector<bool> slack;
};

// The groups already planned in this plan_chain call, by group and boundary speeds: a merge changes a few
// groups and the speeds next to them, so a re-build finds most of its profiles (and their limit checks)
// here instead of planning them again — which made a re-plan cost ~2 ms of IPO time.
struct GroupPlan {
  std::optional<Profile> profile;  // nullopt: no profile (its error in `error`)
  std::string error;
  bool keeps = false;              // keeps_limits
  std::vector<double> junction_v;  // its interior junctions' speeds (first .. last − 1)
};
using GroupKey = std::tuple<int, int, double, double, double, double, double>;
using GroupCache = std::map<GroupKey, GroupPlan>;

const GroupPlan& plan_group(const Chain& c, const Group& g, double v_in, double v_out, GroupCache& cache) {
  const GroupKey key{g.first, g.last, g.v_max, g.a, g.j, v_in, v_out};
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  GroupPlan gp;
  Expected<Profile> p = group_profile(c, g, v_in, v_out);
  if (!p) {
    gp.error = p.error();
  } else {
    ChainGroup cg{g.first, g.last, g.v_max, g.a, g.j, c.s[g.first], 0, std::move(p).value()};
    std::vector<double> jv(c.seg.size() - 1, 0.0);
    gp.keeps = keeps_limits(c, cg, jv);
    gp.junction_v.assign(jv.begin() + g.first, jv.begin() + g.last);
    gp.profile = std::move(cg.profile);
  }
  return cache.emplace(key, std::move(gp)).first->second;
}

Expected<Attempt> build(const Chain& c, const std::vector<Group>& gs, GroupCache& cache) {
  Speeds sp = caps(c, gs);
  const double v_stop = std::min(gs[0].v_max, backward_pass(c, gs, sp));
  if (c.v_start > v_stop) return Error{too_fast(c.v_start, v_stop)};
  forward_pass(c, gs, sp);
  Attempt at;
  ChainPlan& plan = at.plan;
  plan.length = c.s.back();
  plan.junction_v.assign(c.seg.size() - 1, 0.0);
  double t0 = 0;
  for (size_t g = 0; g < gs.size(); ++g) {
    const GroupPlan& gp = plan_group(c, gs[g], sp.v[g], sp.v[g + 1], cache);
    if (!gp.profile)
      return Error{"look-ahead: segments " + std::to_string(gs[g].first) + ".." + std::to_string(gs[g].last) +
                   ": " + gp.error};
    if (!gp.keeps) return Error{"look-ahead: a merged profile breaks a limit"};
    ChainGroup cg{gs[g].first, gs[g].last, gs[g].v_max, gs[g].a, gs[g].j, c.s[gs[g].first], t0, *gp.profile};
    std::copy(gp.junction_v.begin(), gp.junction_v.end(), plan.junction_v.begin() + gs[g].first);
    if (g > 0) plan.junction_v[gs[g].first - 1] = sp.v[g];
    t0 += cg.profile.duration();
    plan.groups.push_back(std::move(cg));
  }
  at.slack.assign(gs.size() + 1, false);
  for (size_t b = 1; b < gs.size(); ++b) at.slack[b] = sp.v[b] < sp.cap[b];
  return at;
}

std::vector<Group> merged(const std::vector<Group>& gs, size_t b, double v_max) {
  std::vector<Group> out(gs.begin(), gs.begin() + static_cast<long>(b) - 1);
  out.push_back(
      {gs[b - 1].first, gs[b].last, v_max, std::min(gs[b - 1].a, gs[b].a), std::min(gs[b - 1].j, gs[b].j)});
  out.insert(out.end(), gs.begin() + static_cast<long>(b) + 1, gs.end());
  return out;
}

// Merges the groups at boundary b under the faster of the two v_max choices that keeps every limit and
// does not slow the chain down; false (nothing changed) if neither does.
bool try_merge(const Chain& c, std::vector<Group>& gs, Attempt& cur, size_t b, GroupCache& cache) {
  const double va = gs[b - 1].v_max, vb = gs[b].v_max;
  std::optional<std::pair<std::vector<Group>, Attempt>> best;
  std::vector<double> choices{std::max(va, vb)};
  if (va != vb) choices.push_back(std::min(va, vb));
  for (double v_max : choices) {
    std::vector<Group> candidate = merged(gs, b, v_max);
    Expected<Attempt> at = build(c, candidate, cache);
    if (!at) continue;
    const double t = at->plan.duration();
    if (t > cur.plan.duration() * (1 + kTol)) continue;
    if (!best || t < best->second.plan.duration()) best.emplace(std::move(candidate), std::move(at).value());
  }
  if (!best) return false;
  gs = std::move(best->first);
  cur = std::move(best->second);
  return true;
}

std::optional<std::string> validate(ProfileKind kind, const std::vector<ChainSegment>& seg,
                                    const std::vector<double>& jl, const ProfileLimits& lim) {
  if (seg.empty()) return "look-ahead: the chain has no segments";
  if (jl.size() != seg.size() - 1)
    return "look-ahead: expected " + std::to_string(seg.size() - 1) +
           " junction limits (one between each two segments), got " + std::to_string(jl.size());
  for (size_t k = 0; k < seg.size(); ++k) {
    const std::string name = "look-ahead: segment " + std::to_string(k) + ": ";
    if (!(seg[k].length > 0) || !std::isfinite(seg[k].length))
      return name + "length must be finite and > 0, got " + format_text("%.6g", seg[k].length);
    if (!(seg[k].v_max > 0) || !std::isfinite(seg[k].v_max))
      return name + "v_max must be finite and > 0, got " + format_text("%.6g", seg[k].v_max);
    if (!(seg[k].a_max >= 0) || !std::isfinite(seg[k].a_max) || !(seg[k].j_max >= 0) ||
        !std::isfinite(seg[k].j_max))
      return name + "a_max and j_max must be finite and >= 0 (0: the chain's), got " +
             format_text("%.6g", seg[k].a_max) + " and " + format_text("%.6g", seg[k].j_max);
  }
  for (size_t k = 0; k < jl.size(); ++k)
    if (!(jl[k] >= 0))
      return "look-ahead: junction " + std::to_string(k) + ": speed limit must be >= 0 (+inf: none), got " +
             format_text("%.6g", jl[k]);
  const bool smooth = kind == ProfileKind::Smooth;
  if (!(lim.a > 0) || !std::isfinite(lim.a) || (smooth && (!(lim.j > 0) || !std::isfinite(lim.j))))
    return "look-ahead: path limits must be positive and finite (A = " + format_text("%.6g", lim.a) +
           ", J = " + format_text("%.6g", lim.j) + ")";
  return std::nullopt;
}

}  // namespace

double ChainPlan::duration() const {
  return groups.empty() ? 0 : groups.back().t0 + groups.back().profile.duration();
}

MotionSample ChainPlan::sample(double t) const {
  if (groups.empty() || t >= duration()) return {length, 0, 0, 0};
  auto later = std::upper_bound(groups.begin() + 1, groups.end(), t,
                                [](double time, const ChainGroup& g) { return time < g.t0; });
  const ChainGroup& g = *(later - 1);
  MotionSample s = g.profile.sample(std::max(t, 0.0) - g.t0);
  s.p += g.s0;
  return s;
}

void ChainPlan::start_stops_on_grid(double t_origin, double cycle) {
  double shift = 0;
  for (size_t g = 0; g < groups.size(); ++g) {
    groups[g].t0 += shift;
    const bool from_rest = g == 0 ? groups[0].profile.sample(0).v == 0 : junction_v[groups[g].first - 1] == 0;
    if (!from_rest) continue;
    const double t = t_origin + groups[g].t0;
    const double wait = std::ceil(t / cycle - 1e-9) * cycle - t;
    groups[g].t0 += wait;
    shift += wait;
  }
}

double ChainPlan::next_zero_acceleration(double t) const {
  for (const ChainGroup& g : groups)
    if (t < g.t0 + g.profile.duration())
      return g.t0 + g.profile.next_zero_acceleration(std::max(0.0, t - g.t0));
  return std::max(t, duration());
}

Expected<ChainPlan> plan_chain(ProfileKind kind, const std::vector<ChainSegment>& segments,
                               const std::vector<double>& junction_limit, double v_start,
                               const ProfileLimits& path_limits) {
  if (auto bad = validate(kind, segments, junction_limit, path_limits)) return Error{*bad};
  if (!(v_start >= 0 && v_start <= segments[0].v_max))
    return Error{"look-ahead: start speed " + format_text("%.6g", v_start) +
                 " outside [0, v_max of segment 0 = " + format_text("%.6g", segments[0].v_max) + "]"};
  const Chain c = make_chain(kind, segments, junction_limit, v_start, path_limits);
  std::vector<Group> gs = initial_groups(c);
  GroupCache cache;
  Expected<Attempt> first = build(c, gs, cache);
  const std::string why = first ? std::string() : first.error();
  // A start too fast to brake with a = 0 at the first breakpoints can still be slowed by one profile over
  // the first groups (a plan in force, replaced at an instant with a = 0, brakes through them): merge
  // them from the start until it builds, as long as there is something to merge.
  while (!first && gs.size() > 1) {
    const double va = gs[0].v_max, vb = gs[1].v_max;
    std::vector<Group> wide = merged(gs, 1, std::max(va, vb));
    first = build(c, wide, cache);
    if (!first && va != vb && std::min(va, vb) >= v_start) {
      std::vector<Group> narrow = merged(gs, 1, std::min(va, vb));
      if (Expected<Attempt> at = build(c, narrow, cache)) first = std::move(at), wide = std::move(narrow);
    }
    gs = std::move(wide);
  }
  if (!first) return Error{why};
  Attempt cur = std::move(first).value();
  std::vector<bool> kept(segments.size() - 1, false);  // junctions whose merge was refused
  for (;;) {
    size_t b = 1;
    while (b < gs.size() && !(cur.slack[b] && !kept[gs[b - 1].last])) ++b;
    if (b >= gs.size()) break;
    if (!try_merge(c, gs, cur, b, cache)) kept[gs[b - 1].last] = true;
  }
  return std::move(cur.plan);
}

Expected<double> max_start_speed(ProfileKind kind, const std::vector<ChainSegment>& segments,
                                 const std::vector<double>& junction_limit,
                                 const ProfileLimits& path_limits) {
  if (auto bad = validate(kind, segments, junction_limit, path_limits)) return Error{*bad};
  const Chain c = make_chain(kind, segments, junction_limit, 0, path_limits);
  const std::vector<Group> gs = initial_groups(c);
  Speeds sp = caps(c, gs);
  return std::min(gs[0].v_max, backward_pass(c, gs, sp));
}

}  // namespace rds
