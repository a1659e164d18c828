#include "sim/rcs/planned_motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/cartesian_sampler.hpp"
#include "sim/rcs/ptp.hpp"

namespace rds {
namespace {

constexpr double kLimitTolerance = 1e-9;  // relative: sampled use above 1 + this is a violation

struct Planning {
  const RobotModel& model;
  const InverseKinematics& ik;
  const MotionSpec& spec;
  int index;
  const PlannerSettings& settings;
  std::vector<RcsMessage>& messages;
  double jerk_scale;  // PTP: 1, or ½ in a blend

  std::string name() const { return motion_name(spec, index); }
  std::nullopt_t refuse(RcsCode code, const std::string& what) const {
    messages.push_back({Severity::Error, code, name() + ": " + what, index});
    return std::nullopt;
  }
  void warn(RcsCode code, const std::string& what, Severity s = Severity::Warning) const {
    messages.push_back({s, code, name() + ": " + what, index});
  }
  // The whole IPO cycles a motion of `duration` [s] lasts; nullopt (error 210) beyond the budget, checked
  // before any sample is made (a NaN or 1e300 s duration is refused here, never cast to int).
  std::optional<int> cycles(double duration) const {
    const double n = std::ceil(duration / settings.ipo_cycle - 1e-9);
    if (n <= static_cast<double>(settings.max_motion_cycles)) return std::max(0, static_cast<int>(n));
    refuse(RcsCode::BudgetExceeded,
           format_text("would last %.4g s = %.4g IPO cycles, over the budget of %.0f (max_motion_cycles: ",
                       duration, n, static_cast<double>(settings.max_motion_cycles)) +
               "settings/max_motion_cycles in a program, RCS data max_motion_cycles in a session)");
    return std::nullopt;
  }
};

std::string beyond_limits(const RobotModel& m, const VecX& q) {
  for (int k = 0; k < m.nq; ++k)
    if (q[k] < m.limits[k].q_min || q[k] > m.limits[k].q_max)
      return m.joint_names[k] + format_text(" = %.4g° is outside its limits [%.4g°, %.4g°]", q[k] * kRadToDeg,
                                            m.limits[k].q_min * kRadToDeg, m.limits[k].q_max * kRadToDeg);
  return {};
}

std::optional<VecX> ptp_target(const Planning& p, const VecX& q_start) {
  const Target& target = p.spec.target;
  if (target.q) {
    if (const std::string why = beyond_limits(p.model, *target.q); !why.empty())
      return p.refuse(RcsCode::TargetBeyondLimits, "target " + why);
    return *target.q;
  }
  IkRequest req;
  req.X_WT = *target.X_WT;
  req.seed = q_start;  // without Status/Turn: the solution nearest the current joints, as a KRC does
  req.status = target.status;
  req.turn = target.turn;
  const IkResult r = p.ik.solve(req);
  if (r.solutions.empty()) {
    std::string why = r.error;
    for (const std::string& s : r.rejected) why += "; " + s;
    return p.refuse(RcsCode::TargetOutOfReach, "target pose: " + why);
  }
  return r.solutions.front().q;
}

std::vector<IpoSample> sample_ptp(const Planning& p, const PtpMotion& ptp, int cycles) {
  std::vector<IpoSample> out(cycles + 1);
  JointCommand c{VecX(p.model.nq), VecX(p.model.nq), VecX(p.model.nq)};
  for (int k = 0; k <= cycles; ++k) {
    IpoSample& s = out[k];
    s.t = k * p.settings.ipo_cycle;
    ptp.sample(k == cycles ? ptp.duration() : s.t, c);
    s.q = c.q;
    s.qd = c.qd;
    s.qdd = c.qdd;
    s.X_WT = tcp_in_world(p.model, s.q);
    s.motion = p.index;
  }
  return out;
}

std::optional<std::vector<IpoSample>> plan_ptp(const Planning& p, const VecX& q_start) {
  const auto q_target = ptp_target(p, q_start);
  if (!q_target) return std::nullopt;
  const double oa = p.settings.override_acc;
  PtpMotion ptp(
      p.model, q_start, *q_target, p.spec.speeds.planner,
      {p.spec.speeds.vel_axis, p.spec.speeds.acc_axis * oa, p.jerk_scale * p.spec.speeds.jerk_axis,
       p.spec.speeds.vel_axis_each, p.spec.speeds.acc_axis_each * oa, p.spec.speeds.jerk_axis_each});
  const auto n = p.cycles(ptp.duration() / p.settings.override_speed);
  if (!n) return std::nullopt;
  ptp.stretch_to(*n * p.settings.ipo_cycle);
  return sample_ptp(p, ptp, *n);
}

std::optional<Iso3> cartesian_target(const Planning& p, const Target& target, const char* what) {
  if (target.X_WT) return *target.X_WT;
  if (const std::string why = beyond_limits(p.model, *target.q); !why.empty())
    return p.refuse(RcsCode::TargetBeyondLimits, std::string(what) + " " + why);
  return tcp_in_world(p.model, *target.q);
}

std::optional<SampleFault> walk(const Planning& p, const CartesianMotion& cm, const VecX& q_start, int cycles,
                                const std::optional<WristInterpolation>& wrist, std::vector<IpoSample>& out) {
  CartesianSampler sampler(p.model, p.ik, q_start, wrist);
  const PoseFunction pose = [&cm](double t) { return cm.pose(t); };
  out.assign(cycles + 1, IpoSample{});
  for (int k = 0; k <= cycles; ++k) {
    if (auto f = sampler.sample(pose, k * p.settings.ipo_cycle, out[k])) return f;
    out[k].motion = p.index;
  }
  out.front().q = q_start;  // exact, not the IK's round-off
  // At rest at both ends (the profile is rest to rest): q̇ = 0 exactly, not the central differences, which
  // read the first or last millisecond of the motion (up to acc_cp·h/4 for a ramp) and would differ from
  // the neighbouring motion's end sample at the seam.
  out.front().qd.setZero();
  out.back().qd.setZero();
  return std::nullopt;
}

// OriMode::Joint ends in the programmed joints, or for a pose in the solution nearest the start with the
// start's shoulder and elbow (the wrist may flip: passing its singularity is what #JOINT is for).
std::optional<VecX> joint_mode_target(const Planning& p, const VecX& q_start, const Iso3& X1) {
  if (p.spec.target.q) return *p.spec.target.q;
  IkRequest req;
  req.X_WT = X1;
  req.seed = q_start;
  const IkResult r = p.ik.solve(req);
  const std::optional<int> start = p.ik.status_bits(q_start);
  for (const IkSolution& s : r.solutions)  // nearest first
    if (!start || !s.status || ((*s.status ^ *start) & 3) == 0) return s.q;
  return p.refuse(RcsCode::TargetOutOfReach,
                  "target pose: no solution with the start's shoulder and elbow configuration" +
                      (r.error.empty() ? std::string() : " (" + r.error + ")"));
}

// The LIN/CIRC's geometry and timing from its resolved targets, with the checks that need no sample:
// a reachable target pose, a well-formed circle.
std::optional<CartesianMotion> cartesian_geometry(const Planning& p, const VecX& q_start) {
  const auto X1 = cartesian_target(p, p.spec.target, "target");
  if (!X1) return std::nullopt;
  const MotionSpeeds& sp = p.spec.speeds;
  const double oa = p.settings.override_acc;
  const CartesianLimits lim{{sp.vel_cp, sp.acc_cp * oa, sp.jerk_cp * oa},
                            {sp.vel_ori, sp.acc_ori * oa, sp.jerk_ori * oa}};
  if (!p.spec.target.q) {  // an unreachable end is refused before a single sample is walked
    IkRequest req;
    req.X_WT = *X1;
    req.seed = q_start;
    const IkResult r = p.ik.solve(req);
    if (r.solutions.empty()) return p.refuse(RcsCode::TargetOutOfReach, "target pose: " + r.error);
  }
  const Iso3 X0 = tcp_in_world(p.model, q_start);
  Expected<CartesianMotion> made = Error{};
  if (p.spec.type == MotionType::Lin) {
    made = CartesianMotion::lin(X0, *X1, sp.planner, lim, sp.ori);
  } else {
    const auto via = cartesian_target(p, p.spec.via, "via");
    if (!via) return std::nullopt;
    made = CartesianMotion::circ(X0, via->translation(), *X1, sp.planner, lim, sp.ori);
  }
  if (!made) return p.refuse(RcsCode::InvalidGeometry, made.error());
  if (sp.ori == OriMode::Constant && Quat(X0.linear()).angularDistance(Quat(X1->linear())) > 1e-6)
    p.warn(RcsCode::OrientationIgnored, "constant orientation: the target's orientation is not used",
           Severity::Info);
  return std::move(made).value();
}

// A LIN/CIRC keeps the Status of its start (the shoulder and elbow bits only for #JOINT).
bool keeps_configuration(const Planning& p, const VecX& q_start) {
  const int kept = p.spec.speeds.ori == OriMode::Joint ? 3 : 7;
  const auto status = [&](const VecX& q) { return p.ik.status_bits(q).value_or(0) & kept; };
  if (!p.spec.target.q || status(*p.spec.target.q) == status(q_start)) return true;
  p.refuse(RcsCode::ConfigurationChange,
           "the target joints are in another Status than the start (LIN/CIRC keep the configuration; use "
           "PTP to change it)");
  return false;
}

// Uniform slow-down until the joints can follow: the path is kept, every joint's velocity scales by 1/k,
// acceleration by 1/k², jerk by 1/k³ — so one stretch by LimitUse::stretch() suffices up to sampling.
// A stretched walk that still needs more than kUnsettled× is not one the slow-down resolves: its sampled
// joint speed does not fall with the path speed, as on a path through (or within a sample of) a singularity,
// where a wrist joint turns by up to π between two samples however slow the path. Each further stretch would
// walk ~kUnsettled× more samples up to the budget (the wire fuzzer found a LIN taking 2 s of a server's
// worker to be refused so); in every resolvable motion of the tests the second walk needs at most 1.023×.
constexpr double kUnsettled = 1.5;

// The limit that sets a LimitUse's stretch: its axis, its kind and the factor of that limit it needs.
struct Binding {
  int axis;
  const char* what;
  double need;
};
Binding binding(const LimitUse& u) {
  const double by_a = std::sqrt(u.a), by_j = std::cbrt(u.j);  // in stretch terms, as LimitUse::stretch()
  if (u.v >= by_a && u.v >= by_j) return {u.axis_v, "velocity", u.v};
  if (by_a >= by_j) return {u.axis_a, "acceleration", u.a};
  return {u.axis_j, "jerk", u.j};
}
std::optional<std::vector<IpoSample>> plan_cartesian(const Planning& p, const VecX& q_start,
                                                     std::optional<CartesianMotion>& cart) {
  auto geometry = cartesian_geometry(p, q_start);
  if (!geometry) return std::nullopt;
  CartesianMotion cm = std::move(*geometry);
  const MotionSpeeds& sp = p.spec.speeds;
  const Iso3 X1 = cm.pose(cm.duration());
  std::optional<WristInterpolation> wrist;
  if (sp.ori == OriMode::Joint) {
    auto q_end = joint_mode_target(p, q_start, X1);
    if (!q_end) return std::nullopt;
    // The wrist joints follow the orientation profile (or the path when the orientation does not change).
    const CartesianMotion* c = &cm;
    wrist = WristInterpolation{q_start, *q_end, [c](double t) {
                                 if (c->rotation_angle() > 0) return c->rotation_fraction(t);
                                 return c->path_length() > 0 ? c->path_done(t) / c->path_length() : 1.0;
                               }};
  }
  const double programmed = cm.duration() / p.settings.override_speed;
  double duration = programmed;
  std::vector<IpoSample> samples;
  LimitUse worst, last;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const auto cycles = p.cycles(duration);
    if (!cycles) return std::nullopt;
    const int n = *cycles;
    cm.stretch_to(n * p.settings.ipo_cycle);
    if (auto f = walk(p, cm, q_start, n, wrist, samples)) return p.refuse(f->code, f->what);
    const LimitUse use = limit_use(p.model, samples, p.settings.ipo_cycle, sp.planner == ProfileKind::Smooth);
    if (attempt == 0) worst = use;
    last = use;
    if (use.stretch() <= 1 + kLimitTolerance || (attempt > 0 && use.stretch() > kUnsettled)) break;
    duration = n * p.settings.ipo_cycle * use.stretch() * (1 + 1e-9);
  }
  if (last.stretch() > 1 + 1e-6) {  // the sampled use did not settle (a path closing in on a singularity)
    const Binding b = binding(last);
    return p.refuse(RcsCode::JointSpeedExceeded,
                    p.model.joint_names[b.axis] +
                        format_text(" cannot follow the path even slowed down to %.3g× speed (it would still "
                                    "need %.3g× its ",
                                    programmed / duration, b.need) +
                        b.what + " limit): the path passes through or too near a singularity");
  }
  if (worst.stretch() > 1 + kLimitTolerance) {
    const Binding b = binding(worst);
    const std::string text = p.model.joint_names[b.axis] + format_text(" would need %.3g× its ", b.need) +
                             b.what + " limit at the programmed speed";
    if (p.settings.strict) return p.refuse(RcsCode::JointSpeedExceeded, text);
    p.warn(RcsCode::PathSpeedLowered,
           text + format_text(": the whole motion is slowed to %.3g× speed (%.4g s instead of %.4g s)",
                              programmed / cm.duration(), cm.duration(), programmed));
  }
  if (!keeps_configuration(p, q_start)) return std::nullopt;
  cart = std::move(cm);
  return samples;
}

std::optional<std::vector<IpoSample>> plan_wait(const Planning& p, const VecX& q) {
  const auto n = p.cycles(p.spec.wait_s);
  if (!n) return std::nullopt;
  std::vector<IpoSample> out(*n + 1);
  const Iso3 X = tcp_in_world(p.model, q);
  for (size_t k = 0; k < out.size(); ++k)
    out[k] = {k * p.settings.ipo_cycle, q, VecX::Zero(q.size()), VecX::Zero(q.size()), X, p.index};
  return out;
}

}  // namespace

double LimitUse::stretch() const {
  return std::max({1.0, v, std::sqrt(a), std::cbrt(j)});
}

LimitUse limit_use(const RobotModel& model, const std::vector<IpoSample>& samples, double ipo_cycle,
                   bool with_jerk, size_t first, size_t last) {
  LimitUse u;
  u.v_axis = u.a_axis = u.j_axis = VecX::Zero(model.nq);
  last = std::min(last, samples.size() - 1);
  for (size_t k = first; k <= last; ++k) {
    for (int i = 0; i < model.nq; ++i) {
      const JointLimits& l = model.limits[i];
      u.v_axis[i] = std::max(u.v_axis[i], std::fabs(samples[k].qd[i]) / l.qd_max);
      u.a_axis[i] = std::max(u.a_axis[i], std::fabs(samples[k].qdd[i]) / l.qdd_max);
      if (k > first)  // the mean acceleration over the cycle too: a peak between two samples shows there
        u.a_axis[i] =
            std::max(u.a_axis[i], std::fabs(samples[k].qd[i] - samples[k - 1].qd[i]) / ipo_cycle / l.qdd_max);
      if (with_jerk && k > first)
        u.j_axis[i] = std::max(u.j_axis[i],
                               std::fabs(samples[k].qdd[i] - samples[k - 1].qdd[i]) / ipo_cycle / l.qddd_max);
    }
  }
  Eigen::Index iv, ia, ij;
  u.v = u.v_axis.maxCoeff(&iv), u.a = u.a_axis.maxCoeff(&ia), u.j = u.j_axis.maxCoeff(&ij);
  u.axis_v = static_cast<int>(iv), u.axis_a = static_cast<int>(ia), u.axis_j = static_cast<int>(ij);
  return u;
}

std::optional<PlannedMotion> PlannedMotion::plan(const RobotModel& model, const InverseKinematics& ik,
                                                 const MotionSpec& spec, int index, const VecX& q_start,
                                                 const PlannerSettings& settings,
                                                 std::vector<RcsMessage>& messages, bool in_blend) {
  const Planning p{model, ik, spec, index, settings, messages, in_blend ? 0.5 : 1.0};
  PlannedMotion m;
  m.spec_ = spec;
  m.index_ = index;
  std::optional<std::vector<IpoSample>> samples;
  switch (spec.type) {
    case MotionType::Ptp:
      samples = plan_ptp(p, q_start);
      break;
    case MotionType::Lin:
    case MotionType::Circ:
      samples = plan_cartesian(p, q_start, m.cart_);
      break;
    case MotionType::Wait:
      samples = plan_wait(p, q_start);
      break;
  }
  if (!samples) return std::nullopt;
  m.samples_ = std::move(*samples);
  return m;
}

PlannedMotion PlannedMotion::from_samples(const MotionSpec& spec, int index, std::vector<IpoSample> samples,
                                          std::vector<double> path_left, double length) {
  PlannedMotion m;
  m.spec_ = spec;
  m.index_ = index;
  m.samples_ = std::move(samples);
  m.path_left_ = std::move(path_left);
  m.length_ = length;
  return m;
}

std::optional<VecX> PlannedMotion::ptp_joints(const RobotModel& model, const InverseKinematics& ik,
                                              const MotionSpec& spec, int index, const VecX& q_start,
                                              const PlannerSettings& settings,
                                              std::vector<RcsMessage>& messages) {
  return ptp_target({model, ik, spec, index, settings, messages, 1.0}, q_start);
}

std::optional<CartesianMotion> PlannedMotion::geometry(const RobotModel& model, const InverseKinematics& ik,
                                                       const MotionSpec& spec, int index, const VecX& q_start,
                                                       const PlannerSettings& settings,
                                                       std::vector<RcsMessage>& messages) {
  const Planning p{model, ik, spec, index, settings, messages, 1.0};
  auto cm = cartesian_geometry(p, q_start);
  if (!cm || !keeps_configuration(p, q_start)) return std::nullopt;
  return cm;
}

double PlannedMotion::axis_fraction(int k, bool left) const {
  // Known by its samples (a joint chain's last PTP, each axis on one line): the path's own fraction, as
  // its first sample here is where the motion left the blend before, not its start.
  if (!path_left_.empty() && length_ > 0) {
    const double f = path_left_[k] / length_;
    return left ? f : 1 - f;
  }
  double f = 0;
  const VecX &q0 = samples_.front().q, &q1 = samples_.back().q, &q = samples_[k].q;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double d = std::fabs(q1[i] - q0[i]);
    if (d > 1e-12) f = std::max(f, std::fabs(left ? q1[i] - q[i] : q[i] - q0[i]) / d);
  }
  return f;
}

std::string motion_name(const MotionSpec& spec, int index) {
  return "motion " + std::to_string(index) + " (" + std::string(to_string(spec.type)) + ")";
}

}  // namespace rds
