// The look-ahead chain (lookahead_chain.hpp).
//
// Axis limits along the path. When a motion is added its pieces are probed by IK at points every ~5 mm
// (8 to 48 per body, 8 per blend): at each, dq/ds and d²q/ds² by the sampler's central differences over
// ±0.05 mm of path, and d³q/ds³ by the difference of d²q/ds² between neighbouring points. Joint velocity is
// q_s·v, acceleration q_s·a + q_ss·v², jerk q_s·j + 3·q_ss·v·a + q_sss·v³. A piece's speed limit keeps
// q_s·v within qd_max, q_ss·v² within half of qdd_max and q_sss·v³ within 80 % of qddd_max (the largest
// |q_s|, |q_ss|, |q_sss| of each axis over the points); its path acceleration and jerk get what is left at
// that speed (Probe::path_limits; plan_chain keeps each piece's own). All with a 5 % margin: the probes are
// points, and the sampled use between them is checked by the tests (tests/rcs/lookahead_random_test.cpp).
#include "sim/rcs/lookahead_chain.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>

#include "sim/rcs/planned_motion.hpp"

namespace rds {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMargin = 0.95;      // share of each axis limit the probed bounds may use
constexpr double kProbeScale = 0.05;  // [m of path per probe "second"]: the sampler's ±1 ms is ±0.05 mm
constexpr double kTiny = 1e-12;       // [m], [s]
constexpr double kSharpCorner = 0.5;  // a first blend slower than this × programmed: superposition instead
constexpr int kBlendParts = 8;        // a blend contour is planned as this many parts, each with its limit

struct Bound {
  double v = kInf;
  std::string why;  // empty: the programmed speed
  void cap(double value, const std::string& reason) {
    if (value < v) v = value, why = reason;
  }
};

using PoseAt = std::function<Iso3(double s)>;

Iso3 pose_of(const Vec3& x, const Quat& r) {
  Iso3 X = Iso3::Identity();
  X.translation() = x;
  X.linear() = r.toRotationMatrix();
  return X;
}

}  // namespace

struct LookaheadChain::Probe {
  Bound v;  // the piece's speed limit from the axes
  // Per axis, the largest |dq/ds|, |d²q/ds²| and |d³q/ds³| over the points (the third by the difference
  // of the second between neighbouring points) [rad/m, rad/m², rad/m³].
  VecX q_s, q_ss, q_sss;
  VecX q_end;  // the joints at the piece's end
  std::optional<SampleFault> fault;

  // The path acceleration and jerk the axes leave at path speed v (the piece's limit, the highest speed
  // it is run at). q̈ = q_s·s̈ + q_ss·ṡ²: s̈ gets what q_ss·v² leaves. q⃛ = q_s·s⃛ + 3·q_ss·ṡ·s̈ + q_sss·ṡ³:
  // of what q_sss·v³ leaves, half to 3·q_ss·v·s̈ and half to s⃛.
  ProfileLimits path_limits(const RobotModel& model, double v) const {
    ProfileLimits lim{0, kInf, kInf};
    for (int k = 0; k < model.nq; ++k) {
      const JointLimits& l = model.limits[k];
      const double acc = kMargin * l.qdd_max - q_ss[k] * v * v;
      const double jerk = 0.5 * (kMargin * l.qddd_max - q_sss[k] * v * v * v);
      if (q_s[k] > 0) lim.a = std::min(lim.a, acc / q_s[k]);
      if (q_ss[k] > 0 && v > 0) lim.a = std::min(lim.a, jerk / (3 * q_ss[k] * v));
      if (q_s[k] > 0) lim.j = std::min(lim.j, jerk / q_s[k]);
    }
    return lim;
  }
};

LookaheadChain::LookaheadChain(const RobotModel& model, const InverseKinematics& ik,
                               const PlannerSettings& settings, const VecX& q_start, long c0)
    : model_(model),
      ik_(ik),
      settings_(settings),
      sampler_(model, ik, q_start),
      q_start_(q_start),
      q_end_(q_start),
      c0_(c0),
      cycle_(c0) {}

bool LookaheadChain::continues(const MotionSpec& spec) {
  // C_VEL and C_ORI fly-bys are the superposition's (a chain joins by distance): such a motion is planned
  // whole, and the chain hands over to it.
  return (spec.type == MotionType::Lin || spec.type == MotionType::Circ) &&
         spec.speeds.planner == ProfileKind::Smooth && spec.speeds.ori != OriMode::Joint &&
         !spec.approx.vel_fraction && !spec.approx.ori_rad;
}

bool LookaheadChain::starts(const MotionSpec& spec, const PlannerSettings& settings) {
  return settings.lookahead_depth > 0 && continues(spec) && spec.approx.dis_m.has_value();
}

LookaheadChain::Added LookaheadChain::add(const MotionSpec& spec, int index,
                                          std::vector<RcsMessage>& messages,
                                          std::vector<MotionTiming>& timing) {
  const auto geometry = PlannedMotion::geometry(model_, ik_, spec, index, q_end_, settings_, messages);
  if (!geometry) return Added::Refused;
  Motion m;
  m.spec = spec;
  m.index = index;
  m.curve = geometry->curve();
  if (m.curve.length() < 1e-9) return Added::NotHere;  // a pure rotation has no path to blend along
  const std::string name = motion_name(spec, index);
  const MotionSpeeds& sp = spec.speeds;
  const double ov = settings_.override_speed, oa = settings_.override_acc;
  const double a_cp = sp.acc_cp * oa * ov * ov;  // the override scales time: v·ov, a·ov², j·ov³
  m.v_max = sp.vel_cp * ov;
  m.path = {0, a_cp, sp.jerk_cp * oa * ov * ov * ov};
  const double rho = m.curve.rotation_angle() / m.curve.length();  // orientation per path [rad/m]
  Bound body;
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
  // The junction with the motion before: a blend contour, or a stop where the path reverses.
  std::optional<BlendCurve> blend;
  ProfileLimits blend_path;  // the path's a and j on the blend (v unused)
  Bound through;  // the blend's speed limit from the programmed speeds, the orientation and the axes
  std::array<Bound, kBlendParts> parts;              // … and each part's from the curvature
  std::array<ProfileLimits, kBlendParts> part_path;  // each part's path acceleration and jerk limit
  Bound slowest;
  double d = 0;
  VecX seed = q_end_;
  std::vector<RcsMessage> notes;  // warnings, kept only if the motion is taken
  auto note = [&](RcsCode code, const std::string& text, int about) {
    notes.push_back({Severity::Warning, code, text, about});
  };
  if (!motions_.empty()) {
    const Motion& A = motions_.back();
    const std::string a_name = motion_name(A.spec, A.index);
    const double c_dis = *A.spec.approx.dis_m;
    d = std::min({c_dis, A.curve.length() / 2, m.curve.length() / 2});
    BlendCurve b(A.curve, m.curve, d);
    if (!b.valid()) {
      d = 0;
      note(RcsCode::FlybyNotPossible, a_name + ": fly-by not possible, exact stop instead: the path reverses",
           A.index);
    } else {
      if (d < c_dis - kTiny)
        note(RcsCode::FlybyZoneReduced,
             a_name + format_text(": the zone C_DIS is reduced from %.4g mm to %.4g mm, half of the shorter "
                                  "motion",
                                  c_dis * 1e3, d * 1e3),
             A.index);
      through.cap(std::min(A.v_max, m.v_max), "");
      const double rho_a = A.curve.rotation_angle() / A.curve.length();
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
      through.cap(pb.v.v, pb.v.why);
      // The blend's path limits: both motions' (the axes on the contour: per part, at its speed).
      blend_path = {0, std::min(A.cartesian.a, m.path.a), std::min(A.cartesian.j, m.path.j)};
      // The curvature is low near the contour's ends and peaks inside: each part gets its own limit.
      const double a = blend_path.a, j = blend_path.j;
      for (int i = 0; i < kBlendParts; ++i) {
        Bound& part = parts[i];
        part = through;
        const double lo = b.length() * i / kBlendParts, hi = b.length() * (i + 1) / kBlendParts;
        const double kappa = b.curvature_max(lo, hi), rate = b.curvature_rate_max(lo, hi);
        if (kappa > 0)
          part.cap(std::sqrt(a / kappa),
                   format_text("its curvature (radius %.4g mm; v²·κ ≤ acc_cp)", 1e3 / kappa));
        if (rate > 0) part.cap(std::cbrt(j / rate), "its change of curvature (v³·|dκ/ds| ≤ jerk_cp)");
        if (part.v < slowest.v) slowest = part;
        const ProfileLimits axes = pb.path_limits(model_, part.v);
        part_path[i] = {0, std::min(a, axes.a), std::min(j, axes.j)};
      }
      seed = pb.q_end;
      blend = std::move(b);
    }
  }
  // A sharp corner as the first junction, the chain not begun: the superposition fly-by of two whole
  // motions is faster there (it lets the Cartesian acceleration and jerk add up over the blend, 2.44 m/s²
  // against acc_cp 2 at a 90° corner; the contour keeps both), so the interpolator plans it that way, as
  // before the look-ahead. Inside a chain the contour stays: it is faster than stopping (90° at C_DIS 20 mm
  // and 0.3 m/s: 1.86 s against 1.93 s) and keeps the limits. Sharp is against what the motions themselves
  // allow: programmed, orientation speed, an arc's radius (not the axes: those are probed on the contour
  // too).
  const double v_both = motions_.empty() ? 0.0 : std::min(motions_.back().v_geometry, body.v);
  if (blend && slowest.v < kSharpCorner * v_both && dissolvable()) return Added::NotHere;
  const double zone_in = d;
  const Probe pr = probe(
      model_, ik_,
      [&m, zone_in](double s) {
        const double at = zone_in + s;
        return pose_of(m.curve.at(at).x, m.curve.orientation(at));
      },
      m.curve.length() - zone_in, seed);
  if (pr.fault) {
    messages.push_back({Severity::Error, pr.fault->code, name + ": " + pr.fault->what, index});
    return Added::Refused;
  }
  m.v_geometry = body.v;
  body.cap(pr.v.v, pr.v.why);
  const ProfileLimits axes = pr.path_limits(model_, body.v);
  m.path.a = std::min(m.path.a, axes.a), m.path.j = std::min(m.path.j, axes.j);

  // Where the look-ahead must run slower than programmed: a warning, or in strict mode an error.
  auto slowed = [&](const Bound& b, double programmed, const std::string& where) -> bool {
    if (b.why.empty() || b.v >= programmed * (1 - 1e-9)) return true;
    const std::string text =
        where + format_text(" limits the path speed to %.4g m/s (programmed %.4g m/s): ", b.v, programmed) +
        b.why;
    if (settings_.strict) {
      messages.push_back({Severity::Error, RcsCode::LookaheadSlowedStrict, text, index});
      return false;
    }
    note(RcsCode::LookaheadSlowed, text, index);
    return true;
  };
  if (blend && !slowed(slowest, std::min(motions_.back().v_max, m.v_max),
                       motion_name(motions_.back().spec, motions_.back().index) + ": the blend into " + name))
    return Added::Refused;
  if (!slowed(body, m.v_max, name)) return Added::Refused;

  // Taken: join it to the chain.
  messages.insert(messages.end(), notes.begin(), notes.end());
  if (!motions_.empty()) {
    Motion& A = motions_.back();
    A.zone = d;
    Piece& a_body = pieces_.back();
    a_body.length = A.curve.length() - d - A.zone_in;
    timing[A.slot].flyby = d > 0;
    if (blend) {
      blends_.push_back(std::move(*blend));
      const double part = blends_.back().length() / kBlendParts, s_blend = a_body.s0 + a_body.length;
      for (int i = 0; i < kBlendParts; ++i)
        pieces_.push_back({static_cast<int>(motions_.size()) - 1, static_cast<int>(blends_.size()) - 1,
                           s_blend + i * part, part, parts[i].v, part_path[i].a, part_path[i].j, i * part});
    }
  }
  m.zone_in = zone_in;
  m.slot = static_cast<int>(timing.size());
  timing.push_back({index, c0_ * settings_.ipo_cycle, 0, false});
  const double s0 = pieces_.empty() ? 0.0 : pieces_.back().s0 + pieces_.back().length;
  motions_.push_back(std::move(m));
  const Motion& added = motions_.back();
  pieces_.push_back({static_cast<int>(motions_.size()) - 1, -1, s0, 0, body.v, added.path.a, added.path.j});
  q_end_ = pr.q_end;
  if (!spec.approx.dis_m)
    close();
  else
    fit_last_body();
  return Added::Yes;
}

void LookaheadChain::close() {
  closed_ = true;
  fit_last_body();
}

void LookaheadChain::fit_last_body() {
  dirty_ = true;
  if (!motions_.empty())
    pieces_.back().length = body_end(static_cast<int>(motions_.size()) - 1) - motions_.back().zone_in;
}

LookaheadChain::Probe LookaheadChain::probe(const RobotModel& model, const InverseKinematics& ik,
                                            const PoseAt& pose, double length, const VecX& seed) {
  Probe p;
  p.q_s = p.q_ss = p.q_sss = VecX::Zero(model.nq);
  CartesianSampler sampler(model, ik, seed);
  const PoseFunction f = [&](double tau) { return pose(tau * kProbeScale); };
  const int n = std::clamp(static_cast<int>(std::ceil(length / 0.005)), 16, 48);
  IpoSample out;
  VecX q_ss_before;
  for (int i = 0; i <= n; ++i) {
    const double s = i < n ? length * (i + 0.5) / n : length;  // interior points, then the end for its joints
    if (auto fault = sampler.sample(f, s / kProbeScale, out)) {
      const size_t cut = fault->what.rfind(" at t = ");
      if (cut != std::string::npos) fault->what.resize(cut);
      fault->what += format_text(" %.4g mm along the path", s * 1e3);
      p.fault = fault;
      return p;
    }
    if (i == n) break;
    const VecX q_ss = out.qdd / (kProbeScale * kProbeScale);  // signed, for the difference
    p.q_s = p.q_s.cwiseMax(out.qd.cwiseAbs() / kProbeScale);
    p.q_ss = p.q_ss.cwiseMax(q_ss.cwiseAbs());
    if (i > 0) p.q_sss = p.q_sss.cwiseMax((q_ss - q_ss_before).cwiseAbs() / (length / n));
    q_ss_before = q_ss;
  }
  // The speed: q̇ = q_s·ṡ within the velocity limit; q_ss·ṡ² within half the acceleration limit and q_sss·ṡ³
  // within 80 % of the jerk limit (the rest is the path's: path_limits).
  for (int k = 0; k < model.nq; ++k) {
    const JointLimits& l = model.limits[k];
    const std::string& axis = model.joint_names[k];
    if (p.q_s[k] > 0) p.v.cap(kMargin * l.qd_max / p.q_s[k], axis + "'s velocity limit");
    if (p.q_ss[k] > 0)
      p.v.cap(std::sqrt(kMargin * 0.5 * l.qdd_max / p.q_ss[k]), axis + "'s acceleration limit");
    if (p.q_sss[k] > 0) p.v.cap(std::cbrt(kMargin * 0.8 * l.qddd_max / p.q_sss[k]), axis + "'s jerk limit");
  }
  p.q_end = out.q;
  return p;
}

std::string LookaheadChain::last_name() const {
  return motions_.empty() ? std::string() : motion_name(motions_.back().spec, motions_.back().index);
}

double LookaheadChain::body_end(int k) const {
  const Motion& m = motions_[k];
  const bool last = k + 1 == static_cast<int>(motions_.size());
  if (!last) return m.curve.length() - m.zone;
  if (closed_) return m.curve.length();
  // Open: the next motion is not known, so neither is the zone; stop before the largest it can be.
  return m.curve.length() - std::min(*m.spec.approx.dis_m, m.curve.length() / 2);
}

double LookaheadChain::window_end() const {
  const int last = std::min(cur_ + settings_.lookahead_depth, static_cast<int>(motions_.size()) - 1);
  for (const Piece& p : pieces_)
    if (p.blend < 0 && p.motion == last) return p.s0 + (body_end(last) - motions_[last].zone_in);
  return 0;
}

const LookaheadChain::Piece& LookaheadChain::piece_at(double s) const {
  auto after =
      std::upper_bound(pieces_.begin(), pieces_.end(), s, [](double x, const Piece& p) { return x < p.s0; });
  return after == pieces_.begin() ? pieces_.front() : *(after - 1);
}

Iso3 LookaheadChain::pose_at(double s) const {
  const Piece& p = piece_at(s);
  if (p.blend >= 0) {
    const BlendCurve& b = blends_[p.blend];
    const double at = p.offset + std::min(s - p.s0, p.length);
    return pose_of(b.at(at).x, b.orientation(at));
  }
  const Motion& m = motions_[p.motion];
  const double at = m.zone_in + std::min(s - p.s0, p.length);
  return pose_of(m.curve.at(at).x, m.curve.orientation(at));
}

double LookaheadChain::path_left() const {
  if (pieces_.empty()) return 0;
  return std::max(0.0, pieces_.back().s0 + pieces_.back().length - path_at(cycle_ * settings_.ipo_cycle).p);
}

int LookaheadChain::motion_at(double s) const {
  // kTiny: the plan's positions are sums of trimmed lengths, the pieces' starts sums of whole ones; at a
  // stop on a corner both name the same point and the sample at rest there belongs to the next motion.
  const Piece& p = piece_at(s + kTiny);
  return p.blend >= 0 ? p.motion + 1 : p.motion;
}

MotionSample LookaheadChain::path_at(double t) const {
  if (spans_.empty()) return {};
  const Span* in_force = &spans_.front();
  for (const Span& sp : spans_)
    if (t >= sp.t0) in_force = &sp;
  MotionSample m = in_force->plan.sample(t - in_force->t0);
  m.p += in_force->s0;
  return m;
}

bool LookaheadChain::replan(double t_star) {
  const MotionSample now = path_at(t_star);
  const double end = window_end();
  ProfileLimits lim{0, 0, 0};  // the highest of the window; each segment has its own
  for (const Piece& p : pieces_) lim.a = std::max(lim.a, p.a), lim.j = std::max(lim.j, p.j);
  std::vector<ChainSegment> segments;
  std::vector<double> junction;
  const Piece* before = nullptr;
  for (const Piece& p : pieces_) {
    const double lo = std::max(p.s0, now.p), hi = std::min(p.s0 + p.length, end);
    if (hi - lo <= kTiny) continue;
    if (!segments.empty()) junction.push_back(before->blend < 0 && p.blend < 0 ? 0.0 : kInf);
    segments.push_back({hi - lo, p.v_max, p.a, p.j});
    before = &p;
  }
  Span span{ChainPlan{}, t_star, now.p};
  if (!segments.empty()) {
    auto plan =
        plan_chain(ProfileKind::Smooth, segments, junction, std::min(now.v, segments.front().v_max), lim);
    // Not from this state (plan_chain joins its groups at a = 0, which can need more room to brake than the
    // plan in force takes): that plan still holds, it keeps every limit and stops within its own window,
    // which is still part of the chain; the next instant with a = 0 tries again.
    if (!plan) return false;
    span.plan = std::move(plan).value();
    span.plan.start_stops_on_grid(t_star, settings_.ipo_cycle);
  }
  spans_.push_back(std::move(span));
  if (spans_.size() > 2) spans_.erase(spans_.begin());
  return true;
}

void LookaheadChain::finish_motion(int k, std::vector<RcsMessage>& messages,
                                   std::vector<MotionTiming>& timing, double t) {
  const Motion& m = motions_[k];
  timing[m.slot].end_s = t;
  const Piece* body = nullptr;
  for (const Piece& p : pieces_)
    if (p.blend < 0 && p.motion == k) body = &p;
  // The first and the last motion of a chain start or end at rest, as any motion does: only the ones in
  // between are slowed by the look-ahead when they do not reach their speed.
  const bool interior = k > 0 && k + 1 < static_cast<int>(motions_.size());
  if (!body || !interior || m.peak >= 0.98 * body->v_max) return;
  messages.push_back(
      {Severity::Warning, RcsCode::LookaheadSlowed,
       motion_name(m.spec, m.index) +
           format_text(
               ": the path speed peaked at %.4g m/s of the %.4g m/s it may run: the motion is too short "
               "to reach it between its neighbours' speeds and the stop the look-ahead keeps within "
               "reach (the next %.0f motions)",
               m.peak, body->v_max, settings_.lookahead_depth),
       m.index});
}

IpoStatus LookaheadChain::next(IpoSample& out, std::vector<RcsMessage>& messages,
                               std::vector<MotionTiming>& timing) {
  if (done_ || motions_.empty()) return IpoStatus::Idle;
  if (!closed_ && static_cast<int>(motions_.size()) - 1 - cur_ < settings_.lookahead_depth)
    return IpoStatus::NeedMoreData;
  const double ipo = settings_.ipo_cycle;
  const double t = (cycle_ + 1) * ipo;
  if (dirty_) {
    const double t_star =
        spans_.empty()
            ? c0_ * ipo
            : spans_.back().t0 + spans_.back().plan.next_zero_acceleration(cycle_ * ipo - spans_.back().t0);
    if (t_star <= t + kTiny) {
      dirty_ = !replan(t_star);
      if (dirty_ && spans_.empty()) {  // from rest plan_chain only fails on input it was not given
        messages.push_back({Severity::Error, RcsCode::InvalidRequest,
                            motion_name(motions_[cur_].spec, motions_[cur_].index) +
                                ": the look-ahead found no path-speed plan from rest",
                            motions_[cur_].index});
        done_ = true;
        return IpoStatus::Idle;
      }
    }
  }
  const PoseFunction pose = [this](double time) { return pose_at(path_at(time).p); };
  if (auto f = sampler_.sample(pose, t, out)) {  // between the probes: the chain cannot go on
    messages.push_back({Severity::Error, f->code,
                        motion_name(motions_[cur_].spec, motions_[cur_].index) + ": " + f->what +
                            " (between the look-ahead's probe points): the robot stops here",
                        motions_[cur_].index});
    done_ = true;
    return IpoStatus::Idle;
  }
  ++cycle_;
  const MotionSample st = path_at(t);
  // At rest (a stop inside the chain, to rounding: the next group starts here): q̇ = q̈ = 0 exactly, not
  // by the sampler's differences, whose later point already sees the next motion begin.
  if (st.v < 1e-12 && std::fabs(st.a) < 1e-9) {
    out.qd.setZero();
    out.qdd.setZero();
  }
  const int k = motion_at(st.p);
  if (k != cur_) {
    finish_motion(cur_, messages, timing, t);
    cur_ = k;
    timing[motions_[k].slot].start_s = t;
    dirty_ = true;
  }
  motions_[cur_].peak = std::max(motions_[cur_].peak, st.v);
  out.motion = motions_[cur_].index;
  const Span& in_force = spans_.back();
  const bool at_end = closed_ && !dirty_ && cur_ + 1 == static_cast<int>(motions_.size()) &&
                      t >= in_force.t0 + in_force.plan.duration() - kTiny;
  if (!at_end) return IpoStatus::Ok;
  finish_motion(cur_, messages, timing, t);
  done_ = true;
  return IpoStatus::Final;
}

}  // namespace rds
