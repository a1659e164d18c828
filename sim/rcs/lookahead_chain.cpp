// The look-ahead chain (lookahead_chain.hpp): the plan along it and its samples. Adding a motion (its
// geometry, blend and limits): lookahead_chain_add.cpp.
#include "sim/rcs/lookahead_chain.hpp"

#include <algorithm>
#include <cmath>

#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/lookahead_chain_detail.hpp"
#include "sim/rcs/planned_motion.hpp"

namespace rds {

using namespace lookahead_detail;

namespace {

constexpr double kMargin = 0.95;  // share of each axis limit the probes of a path may use

}  // namespace

LookaheadChain::LookaheadChain(const RobotModel& model, const InverseKinematics& ik,
                               const PlannerSettings& settings, const VecX& q_start, long c0, Space space)
    : model_(model),
      ik_(ik),
      settings_(settings),
      space_(space),
      sampler_(model, ik, q_start),
      q_start_(q_start),
      q_end_(q_start),
      c0_(c0),
      cycle_(c0) {
  const int n = model.nq;
  model_caps_ = {VecX(n), VecX(n), VecX(n)};
  for (int k = 0; k < n; ++k) {
    const JointLimits& l = model.limits[k];
    model_caps_.qd[k] = kMargin * l.qd_max, model_caps_.qdd[k] = kMargin * l.qdd_max;
    model_caps_.qddd[k] = kMargin * l.qddd_max;
  }
}

bool LookaheadChain::continues(const MotionSpec& spec, Space space) {
  if (spec.speeds.planner != ProfileKind::Smooth) return false;
  if (space == Space::Joints) return spec.type == MotionType::Ptp && !spec.approx.dis_m;
  // C_VEL and C_ORI fly-bys are the superposition's (a chain joins by distance): such a motion is planned
  // whole, and the chain hands over to it.
  return (spec.type == MotionType::Lin || spec.type == MotionType::Circ) &&
         spec.speeds.ori != OriMode::Joint && !spec.approx.vel_fraction && !spec.approx.ori_rad;
}

std::optional<LookaheadChain::Space> LookaheadChain::starts(const MotionSpec& spec,
                                                            const PlannerSettings& settings) {
  if (settings.lookahead_depth <= 0) return std::nullopt;
  if (continues(spec, Space::Path) && spec.approx.dis_m) return Space::Path;
  if (continues(spec, Space::Joints) && spec.approx.ptp_fraction) return Space::Joints;
  return std::nullopt;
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

std::string LookaheadChain::last_name() const {
  return motions_.empty() ? std::string() : motion_name(motions_.back().spec, motions_.back().index);
}

double LookaheadChain::max_zone(const Motion& m) const {
  if (space_ == Space::Joints) return *m.spec.approx.ptp_fraction / 2 * m.length;
  return std::min(*m.spec.approx.dis_m, m.length / 2);
}

double LookaheadChain::body_end(int k) const {
  const Motion& m = motions_[k];
  const bool last = k + 1 == static_cast<int>(motions_.size());
  if (!last) return m.length - m.zone;
  if (closed_) return m.length;
  // Open: the next motion is not known, so neither is the zone; stop before the largest it can be.
  return m.length - max_zone(m);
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

void LookaheadChain::joints_at(double s, VecX& q, VecX& q_s, VecX& q_ss) const {
  const Piece& p = piece_at(s);
  if (p.blend >= 0) return joint_blends_[p.blend].at(p.offset + std::min(s - p.s0, p.length), q, q_s, q_ss);
  const Motion& m = motions_[p.motion];
  q = m.q_a + (m.zone_in + std::min(s - p.s0, p.length)) * m.u;
  q_s = m.u;
  q_ss.setZero(model_.nq);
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
  const std::string peak = space_ == Space::Joints
                               ? format_text("%.3g %% of the speed", 100 * m.peak / body->v_max)
                               : format_text("%.4g m/s of the %.4g m/s", m.peak, body->v_max);
  messages.push_back(
      {Severity::Warning, RcsCode::LookaheadSlowed,
       motion_name(m.spec, m.index) + ": the path speed peaked at " + peak +
           format_text(" it may run: the motion is too short to reach it between its "
                       "neighbours' speeds and the stop the look-ahead keeps within reach (the "
                       "next %.0f motions)",
                       settings_.lookahead_depth),
       m.index});
}

std::optional<SampleFault> LookaheadChain::sample(double t, IpoSample& out) {
  if (space_ == Space::Path) {
    const PoseFunction pose = [this](double time) { return pose_at(path_at(time).p); };
    return sampler_.sample(pose, t, out);
  }
  // A joint chain: q(s) and its derivatives are closed forms, q̇ = q_s·ṡ and q̈ = q_s·s̈ + q_ss·ṡ².
  const MotionSample st = path_at(t);
  VecX q_s, q_ss;
  joints_at(st.p, out.q, q_s, q_ss);
  out.qd = q_s * st.v;
  out.qdd = q_s * st.a + q_ss * (st.v * st.v);
  out.X_WT = tcp_in_world(model_, out.q);
  out.t = t;
  return std::nullopt;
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
  if (auto f = sample(t, out)) {  // between the probes: the chain cannot go on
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
  // The motion of this sample, and any passed within the cycle (shorter than one: they start and end
  // here).
  for (const int k = motion_at(st.p); cur_ < k;) {
    finish_motion(cur_, messages, timing, t);
    ++cur_;
    timing[motions_[cur_].slot].start_s = t;
    motions_[cur_].peak = std::max(motions_[cur_].peak, st.v);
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
