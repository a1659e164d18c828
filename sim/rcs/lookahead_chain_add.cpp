// Adding a motion to the look-ahead chain (lookahead_chain.hpp): its geometry, the blend from the motion
// before, their speed limits from the path and the axes, and the warnings where they slow it.
//
// Axis limits along a path (LIN/CIRC). When a motion is added its pieces are probed by IK at points every
// ~5 mm (16 to 48 per body and per blend): at each, dq/ds and d²q/ds² by the sampler's central differences
// over ±0.05 mm of path, and d³q/ds³ by the difference of d²q/ds² between neighbouring points; the largest
// |q_s|, |q_ss|, |q_sss| of each axis over the points bound the piece (Probe::speed, path_limits;
// plan_chain keeps each piece's own). The (up to 3) intervals where d²q/ds² is largest or changes most get
// three more points each, so that a peak between two points is seen. With a 5 % margin: the probes are
// points, and the sampled use between them is checked by the tests (tests/rcs/lookahead_random_test.cpp).
//
// Along a joint chain (PTP) the bounds are exact (a line, and JointBlend's closed forms per blend part) and
// use the motions' own axis limits (velocity, acceleration and jerk fractions, overrides) in full.
#include <algorithm>
#include <cmath>

#include "sim/rcs/lookahead_chain_detail.hpp"
#include "sim/rcs/planned_motion.hpp"

namespace rds {

using namespace lookahead_detail;

namespace {

// [m of path per probe "second"]: the sampler's ±1 ms is ±0.05 mm, or ±1/2000 of a piece shorter than
// 0.1 m, so that the differences stay well inside it (a 1 mm blend: ±0.5 µm; the IK's round-off then adds
// ~1 rad/m² to d²q/ds²).
constexpr double kProbeScale = 0.05;
constexpr double kSharpCorner = 0.5;  // a first blend slower than this × programmed: superposition instead
// … and any joint blend. Against the programmed speed, 0.9 of 0.3 … 1.0 gave the random PTP chains their
// shortest summed cycle time (600 cases: 1.7 % below the superposition's; 0.5: 0.7 % below, 0.3: 3.6 %
// above); against the speed the PTPs reach alone (v_geometry, now) 3000 cases: 1.65 % below.
constexpr double kSharpJointCorner = 0.9;

using PoseAt = std::function<Iso3(double s)>;

}  // namespace

Bound LookaheadChain::Probe::speed(const AxisCaps& caps, const std::vector<std::string>& names) const {
  Bound v;
  for (Eigen::Index k = 0; k < q_s.size(); ++k) {
    const std::string& axis = names[k];
    if (q_s[k] > 0) v.cap(caps.qd[k] / q_s[k], axis + "'s velocity limit");
    if (q_ss[k] > 0) v.cap(std::sqrt(0.5 * caps.qdd[k] / q_ss[k]), axis + "'s acceleration limit");
    if (q_sss[k] > 0) v.cap(std::cbrt(0.8 * caps.qddd[k] / q_sss[k]), axis + "'s jerk limit");
  }
  return v;
}

ProfileLimits LookaheadChain::Probe::path_limits(const AxisCaps& caps, double v) const {
  ProfileLimits lim{0, kInf, kInf};
  for (Eigen::Index k = 0; k < q_s.size(); ++k) {
    // Curved for this axis unless q_ss·v² is round-off (a straight joint line's q_ss is 0 only to the
    // rounding of its direction vectors): then all of the jerk budget goes to s⃛.
    const bool curved = q_ss[k] * v * v > 1e-9 * caps.qdd[k];
    const double acc = caps.qdd[k] - q_ss[k] * v * v;
    const double jerk = (curved ? 0.5 : 1.0) * (caps.qddd[k] - q_sss[k] * v * v * v);
    if (q_s[k] > 0) lim.a = std::min(lim.a, acc / q_s[k]);
    if (curved && v > 0) lim.a = std::min(lim.a, jerk / (3 * q_ss[k] * v));
    if (q_s[k] > 0) lim.j = std::min(lim.j, jerk / q_s[k]);
  }
  return lim;
}

LookaheadChain::Probe LookaheadChain::probe(const RobotModel& model, const InverseKinematics& ik,
                                            const PoseAt& pose, double length, const VecX& seed) {
  Probe p;
  p.q_s = p.q_ss = p.q_sss = VecX::Zero(model.nq);
  const double scale = std::min(kProbeScale, length / 2);
  const PoseFunction f = [&](double tau) { return pose(tau * scale); };
  const int n = std::clamp(static_cast<int>(std::ceil(length / 0.005)), 16, 48);
  const double h = length / n;
  struct Point {
    VecX q, q_ss;  // joints and signed d²q/ds² (for the differences)
  };
  // The differences at the piece's end reach past it (the pose holds there): its joints only.
  auto at = [&](CartesianSampler& sampler, double s, Point& pt) -> std::optional<SampleFault> {
    IpoSample out;
    if (auto fault = sampler.sample(f, s / scale, out)) return fault;
    pt = {out.q, out.qdd / (scale * scale)};
    if (s >= length) return std::nullopt;
    p.q_s = p.q_s.cwiseMax(out.qd.cwiseAbs() / scale);
    p.q_ss = p.q_ss.cwiseMax(pt.q_ss.cwiseAbs());
    return std::nullopt;
  };
  std::vector<Point> pts(n + 1);
  CartesianSampler sampler(model, ik, seed);
  for (int i = 0; i <= n; ++i) {
    const double s = i < n ? h * (i + 0.5) : length;  // interior points, then the end for its joints
    if (auto fault = at(sampler, s, pts[i])) {
      const size_t cut = fault->what.rfind(" at t = ");
      if (cut != std::string::npos) fault->what.resize(cut);
      fault->what += format_text(" %.4g mm along the path", s * 1e3);
      p.fault = fault;
      return p;
    }
    if (i > 0 && i < n) p.q_sss = p.q_sss.cwiseMax((pts[i].q_ss - pts[i - 1].q_ss).cwiseAbs() / h);
  }
  p.q_end = pts[n].q;
  // The pieces' ends, h/8 inside (q_s and q_ss peak there when the piece leaves or nears a singularity).
  for (const double s : {h / 8, length - h / 8}) {
    CartesianSampler local(model, ik, s < length / 2 ? seed : pts[n - 1].q);
    Point pt;
    if (at(local, s, pt)) break;  // a fault here shows again when the chain samples
  }
  // Near a singularity d²q/ds² can peak between two points and d³q/ds³ be missed by their difference (the
  // random chains found joint jerk up to 2× its limit that way): the intervals with the largest change or
  // size of d²q/ds² of any axis get three more points each, at h/4, and their differences.
  const VecX peak_d = p.q_sss * h, peak = p.q_ss;
  std::vector<std::pair<double, int>> score;  // (how close to an axis's largest, interval)
  for (int i = 0; i + 1 < n; ++i) {
    double x = 0;
    for (int k = 0; k < model.nq; ++k) {
      if (peak_d[k] > 0) x = std::max(x, std::fabs(pts[i + 1].q_ss[k] - pts[i].q_ss[k]) / peak_d[k]);
      if (peak[k] > 0)
        x = std::max(x, std::max(std::fabs(pts[i].q_ss[k]), std::fabs(pts[i + 1].q_ss[k])) / peak[k]);
    }
    if (x >= 0.5) score.emplace_back(-x, i);
  }
  std::sort(score.begin(), score.end());
  constexpr int kRefined = 3;
  for (size_t r = 0; r < score.size() && r < kRefined; ++r) {
    const int i = score[r].second;
    CartesianSampler local(model, ik, pts[i].q);
    Point before = pts[i], pt;
    bool ok = true;
    for (int j = 1; j <= 3 && ok; ++j) {
      ok = !at(local, h * (i + 0.5 + 0.25 * j), pt);  // a fault here shows again when the chain samples
      if (ok) p.q_sss = p.q_sss.cwiseMax((pt.q_ss - before.q_ss).cwiseAbs() / (h / 4)), before = pt;
    }
    if (ok) p.q_sss = p.q_sss.cwiseMax((pts[i + 1].q_ss - before.q_ss).cwiseAbs() / (h / 4));
  }
  return p;
}

std::string LookaheadChain::speed_text(double v, double programmed) const {
  if (space_ == Space::Joints)
    return format_text("%.3g %% of the programmed axis speeds", 100 * v / programmed);
  return format_text("%.4g m/s (programmed %.4g m/s)", v, programmed);
}

LookaheadChain::Added LookaheadChain::add(const MotionSpec& spec, int index,
                                          std::vector<RcsMessage>& messages,
                                          std::vector<MotionTiming>& timing) {
  Candidate c;
  c.m.spec = spec;
  c.m.index = index;
  const Added prepared = space_ == Space::Path ? prepare_path(spec, index, messages, c)
                                               : prepare_joints(spec, index, messages, c);
  if (prepared != Added::Yes) return prepared;
  // A sharp corner as the first junction, the chain not begun: the superposition fly-by of two whole
  // motions is faster there (it lets the Cartesian acceleration and jerk add up over the blend, 2.44 m/s²
  // against acc_cp 2 at a 90° corner; the contour keeps both), so the interpolator plans it that way, as
  // before the look-ahead. Inside a chain the contour stays: it is faster than stopping (90° at C_DIS 20 mm
  // and 0.3 m/s: 1.86 s against 1.93 s) and keeps the limits. Sharp is against what the motions themselves
  // allow: programmed, orientation speed, an arc's radius (not the axes: those are probed on the contour
  // too).
  // A joint chain hands over to the superposition at every sharp corner, not only the first: there the
  // axes are free to take their own profiles (a PTP has no path to keep) and the joint blend, which keeps
  // one, is slower (measured by the random PTP chains of tests/rcs/lookahead_random_test.cpp).
  const double v_both = motions_.empty() ? 0.0 : std::min(motions_.back().v_geometry, c.m.v_geometry);
  const bool sharp =
      c.has_blend() && c.slowest.v < (space_ == Space::Joints ? kSharpJointCorner : kSharpCorner) * v_both;
  if (sharp && (dissolvable() || space_ == Space::Joints)) return Added::NotHere;

  // Where the look-ahead must run slower than programmed: a warning, or in strict mode an error.
  auto slowed = [&](const Bound& b, double programmed, const std::string& where) -> bool {
    if (b.why.empty() || b.v >= programmed * (1 - 1e-9)) return true;
    const std::string text =
        where + " limits the path speed to " + speed_text(b.v, programmed) + ": " + b.why;
    if (settings_.strict) {
      messages.push_back({Severity::Error, RcsCode::LookaheadSlowedStrict, text, index});
      return false;
    }
    c.note(RcsCode::LookaheadSlowed, text, index);
    return true;
  };
  const std::string name = motion_name(spec, index);
  if (c.has_blend() &&
      !slowed(c.slowest, std::min(motions_.back().v_max, c.m.v_max),
              motion_name(motions_.back().spec, motions_.back().index) + ": the blend into " + name))
    return Added::Refused;
  if (!slowed(c.body, c.m.v_max, name)) return Added::Refused;
  join(c, messages, timing);
  return Added::Yes;
}

// Taken: the motion and its blend join the chain.
void LookaheadChain::join(Candidate& c, std::vector<RcsMessage>& messages,
                          std::vector<MotionTiming>& timing) {
  messages.insert(messages.end(), c.notes.begin(), c.notes.end());
  if (!motions_.empty()) {
    Motion& A = motions_.back();
    A.zone = c.d;
    Piece& a_body = pieces_.back();
    a_body.length = A.length - c.d - A.zone_in;
    a_body.a = A.path.a, a_body.j = A.path.j;  // no longer the open end
    timing[A.slot].flyby = c.d > 0;
    if (c.has_blend()) {
      double length = 0;
      int blend = 0;
      if (c.blend) {
        blends_.push_back(std::move(*c.blend));
        length = blends_.back().length(), blend = static_cast<int>(blends_.size()) - 1;
      } else {
        joint_blends_.push_back(std::move(*c.joint_blend));
        length = joint_blends_.back().length(), blend = static_cast<int>(joint_blends_.size()) - 1;
      }
      const double part = length / kBlendParts, s_blend = a_body.s0 + a_body.length;
      for (int i = 0; i < kBlendParts; ++i)
        pieces_.push_back({static_cast<int>(motions_.size()) - 1, blend, s_blend + i * part, part,
                           c.parts[i].v, c.part_path[i].a, c.part_path[i].j, i * part});
    }
  }
  c.m.zone_in = c.d;
  c.m.slot = static_cast<int>(timing.size());
  timing.push_back({c.m.index, c0_ * settings_.ipo_cycle, 0, false});
  const double s0 = pieces_.empty() ? 0.0 : pieces_.back().s0 + pieces_.back().length;
  const bool closes = !c.m.spec.approx.any();
  motions_.push_back(std::move(c.m));
  const Motion& added = motions_.back();
  const ProfileLimits& body = closes ? added.path : added.path_open;
  pieces_.push_back({static_cast<int>(motions_.size()) - 1, -1, s0, 0, c.body.v, body.a, body.j});
  q_end_ = c.q_end;
  if (closes)
    close();
  else
    fit_last_body();
}

LookaheadChain::Added LookaheadChain::prepare_path(const MotionSpec& spec, int index,
                                                   std::vector<RcsMessage>& messages, Candidate& c) {
  const auto geometry = PlannedMotion::geometry(model_, ik_, spec, index, q_end_, settings_, messages);
  if (!geometry) return Added::Refused;
  Motion& m = c.m;
  m.curve = geometry->curve();
  m.length = m.curve.length();
  if (m.length < 1e-9) return Added::NotHere;  // a pure rotation has no path to blend along
  const std::string name = motion_name(spec, index);
  const MotionSpeeds& sp = spec.speeds;
  const double ov = settings_.override_speed, oa = settings_.override_acc;
  const double a_cp = sp.acc_cp * oa * ov * ov;  // the override scales time: v·ov, a·ov², j·ov³
  m.v_max = sp.vel_cp * ov;
  m.path = {0, a_cp, sp.jerk_cp * oa * ov * ov * ov};
  const double rho = m.curve.rotation_angle() / m.length;  // orientation per path [rad/m]
  Bound& body = c.body;
  body.cap(m.v_max, "");
  if (rho > 0) {
    body.cap(sp.vel_ori * ov / rho, "the orientation speed vel_ori");
    m.path.a = std::min(m.path.a, sp.acc_ori * oa * ov * ov / rho);
    m.path.j = std::min(m.path.j, sp.jerk_ori * oa * ov * ov * ov / rho);
  }
  if (m.curve.is_arc())
    body.cap(std::sqrt(a_cp * m.curve.radius()),
             format_text("the arc's radius of %.4g mm (v²/R ≤ acc_cp)", m.curve.radius() * 1e3));
  m.cartesian = m.path;
  m.v_geometry = body.v;

  // The junction with the motion before: a blend contour, or a stop where the path reverses.
  VecX seed = q_end_;
  if (!motions_.empty()) {
    const Motion& A = motions_.back();
    const std::string a_name = motion_name(A.spec, A.index);
    const double c_dis = *A.spec.approx.dis_m;
    c.d = std::min({c_dis, A.length / 2, m.length / 2});
    BlendCurve b(A.curve, m.curve, c.d);
    if (!b.valid()) {
      c.d = 0;
      c.note(RcsCode::FlybyNotPossible,
             a_name + ": fly-by not possible, exact stop instead: the path reverses", A.index);
    } else {
      if (c.d < c_dis - kTiny)
        c.note(RcsCode::FlybyZoneReduced,
               a_name + format_text(": the zone C_DIS is reduced from %.4g mm to %.4g mm, half of the "
                                    "shorter motion",
                                    c_dis * 1e3, c.d * 1e3),
               A.index);
      Bound through;  // the blend's speed limit from the programmed speeds, the orientation and the axes
      through.cap(std::min(A.v_max, m.v_max), "");
      const double rho_a = A.curve.rotation_angle() / A.length;
      if (std::max(rho, rho_a) > 0)
        through.cap(std::min(A.spec.speeds.vel_ori, sp.vel_ori) * ov / std::max(rho, rho_a),
                    "the orientation speed vel_ori");
      const Probe pb = probe(
          model_, ik_, [&b](double s) { return pose_of(b.at(s).x, b.orientation(s)); }, b.length(), seed);
      if (pb.fault) {
        messages.push_back({Severity::Error, pb.fault->code,
                            a_name + ": the blend into " + name + " " + pb.fault->what, index});
        return Added::Refused;
      }
      const Bound axes = pb.speed(model_caps_, model_.joint_names);
      through.cap(axes.v, axes.why);
      // The blend's path limits: both motions' (the axes on the contour: per part, at its speed).
      const double a = std::min(A.cartesian.a, m.path.a), j = std::min(A.cartesian.j, m.path.j);
      // The curvature is low near the contour's ends and peaks inside: each part gets its own limit.
      for (int i = 0; i < kBlendParts; ++i) {
        Bound& part = c.parts[i];
        part = through;
        const double lo = b.length() * i / kBlendParts, hi = b.length() * (i + 1) / kBlendParts;
        const double kappa = b.curvature_max(lo, hi), rate = b.curvature_rate_max(lo, hi);
        if (kappa > 0)
          part.cap(std::sqrt(a / kappa),
                   format_text("its curvature (radius %.4g mm; v²·κ ≤ acc_cp)", 1e3 / kappa));
        if (rate > 0) part.cap(std::cbrt(j / rate), "its change of curvature (v³·|dκ/ds| ≤ jerk_cp)");
        if (part.v < c.slowest.v) c.slowest = part;
        const ProfileLimits on_axes = pb.path_limits(model_caps_, part.v);
        c.part_path[i] = {0, std::min(a, on_axes.a), std::min(j, on_axes.j)};
      }
      seed = pb.q_end;
      c.blend = std::move(b);
    }
  }
  const double zone_in = c.d;
  const Probe pr = probe(
      model_, ik_,
      [&m, zone_in](double s) {
        const double at = zone_in + s;
        return pose_of(m.curve.at(at).x, m.curve.orientation(at));
      },
      m.length - zone_in, seed);
  if (pr.fault) {
    messages.push_back({Severity::Error, pr.fault->code, name + ": " + pr.fault->what, index});
    return Added::Refused;
  }
  const Bound axes = pr.speed(model_caps_, model_.joint_names);
  body.cap(axes.v, axes.why);
  const ProfileLimits on_axes = pr.path_limits(model_caps_, body.v);
  m.path.a = std::min(m.path.a, on_axes.a), m.path.j = std::min(m.path.j, on_axes.j);
  m.path_open = m.path;
  c.q_end = pr.q_end;
  return Added::Yes;
}

LookaheadChain::Added LookaheadChain::prepare_joints(const MotionSpec& spec, int index,
                                                     std::vector<RcsMessage>& messages, Candidate& c) {
  const auto q_target = PlannedMotion::ptp_joints(model_, ik_, spec, index, q_end_, settings_, messages);
  if (!q_target) return Added::Refused;
  Motion& m = c.m;
  m.q_a = q_end_;
  const VecX delta = *q_target - q_end_;
  m.length = delta.norm();
  if (m.length < 1e-9) return Added::NotHere;  // no joint travel to blend along
  m.u = delta / m.length;
  // Its axes' limits as its PTP has them (ptp.hpp): fractions per axis, the acceleration fraction on the
  // jerk too; the overrides scale time (v·ov, a·ov², j·ov³) and acceleration.
  const MotionSpeeds& sp = spec.speeds;
  const double ov = settings_.override_speed, oa = settings_.override_acc;
  const int n = model_.nq;
  m.axes = {VecX(n), VecX(n), VecX(n)};
  for (int k = 0; k < n; ++k) {
    const JointLimits& l = model_.limits[k];
    const double fv = sp.vel_axis_each.size() ? sp.vel_axis_each[k] : sp.vel_axis;
    const double fa = (sp.acc_axis_each.size() ? sp.acc_axis_each[k] : sp.acc_axis) * oa;
    const double fj = sp.jerk_axis_each.size() ? sp.jerk_axis_each[k] : sp.jerk_axis;
    m.axes.qd[k] = l.qd_max * fv * ov;
    m.axes.qdd[k] = l.qdd_max * fa * ov * ov;
    m.axes.qddd[k] = l.qddd_max * fa * fj * ov * ov * ov;
  }
  // The line: each axis at |u_k| of the path speed, acceleration and jerk.
  Probe line{m.u.cwiseAbs(), VecX::Zero(n), VecX::Zero(n), *q_target, {}};
  m.v_max = line.speed(m.axes, model_.joint_names).v;
  m.path = line.path_limits(m.axes, m.v_max);
  m.path_open = {0, m.path.a, m.path.j / 2};
  // What a corner is sharp against: the speed this PTP reaches on its own, planned whole for a fly-by
  // (rest to rest, half its jerk) — the superposition's pace. A short PTP never reaches v_max.
  m.v_geometry = Profile::reachable_speed(ProfileKind::Smooth, m.length / 2, {0, 0},
                                          {m.v_max, m.path_open.a, m.path_open.j});
  c.body.cap(m.v_max, "");
  c.q_end = *q_target;
  if (motions_.empty()) return Added::Yes;

  // The blend from the motion before: zone C_PTP/2 of the shorter motion, limits per part from the
  // closed-form bounds. The programmed speeds hand over from A's to B's along the blend as its weight W
  // does (a part gets the higher mix at its two ends), so that A slows down to a slower B inside the
  // blend, as in the superposition fly-by, not before it; every mix is within the machine's limits.
  const Motion& A = motions_.back();
  c.d = *A.spec.approx.ptp_fraction / 2 * std::min(A.length, m.length);
  JointBlend b(q_end_, A.u, m.u, c.d);
  auto mix = [](double W, const VecX& from, const VecX& to) -> VecX { return (1 - W) * from + W * to; };
  for (int i = 0; i < kBlendParts; ++i) {
    const double lo = b.length() * i / kBlendParts, hi = b.length() * (i + 1) / kBlendParts;
    const double W0 = clothoid_turned(static_cast<double>(i) / kBlendParts);
    const double W1 = clothoid_turned(static_cast<double>(i + 1) / kBlendParts);
    const AxisCaps caps{mix(W0, A.axes.qd, m.axes.qd).cwiseMax(mix(W1, A.axes.qd, m.axes.qd)),
                        mix(W0, A.axes.qdd, m.axes.qdd).cwiseMax(mix(W1, A.axes.qdd, m.axes.qdd)),
                        mix(W0, A.axes.qddd, m.axes.qddd).cwiseMax(mix(W1, A.axes.qddd, m.axes.qddd))};
    Probe part{VecX(n), VecX(n), VecX(n), *q_target, {}};
    b.bounds(lo, hi, part.q_s, part.q_ss, part.q_sss);
    Bound& v = c.parts[i];
    v.cap(std::max((1 - W0) * A.v_max + W0 * m.v_max, (1 - W1) * A.v_max + W1 * m.v_max), "");
    const Bound axes = part.speed(caps, model_.joint_names);
    v.cap(axes.v, axes.why);
    if (v.v < c.slowest.v) c.slowest = v;
    c.part_path[i] = part.path_limits(caps, v.v);
  }
  c.joint_blend = std::move(b);
  return Added::Yes;
}

}  // namespace rds
