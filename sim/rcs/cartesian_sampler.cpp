#include "sim/rcs/cartesian_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/kinematics/jacobian.hpp"

namespace rds {
CartesianSampler::CartesianSampler(const RobotModel& model, const InverseKinematics& ik, const VecX& q_start,
                                   std::optional<WristInterpolation> wrist)
    : model_(model), ik_(ik), status_(ik.status_bits(q_start)), prev_(q_start), wrist_(std::move(wrist)) {
  IkRequest req;
  req.X_WT = tcp_in_world(model, q_start);
  req.seed = q_start;
  req.status = status_;
  const IkResult r = ik.solve(req);
  if (!r.solutions.empty()) start_ = r.solutions.front().singularity;
}

std::optional<SampleFault> CartesianSampler::solve(double t, const Iso3& X, const VecX& seed, VecX& q,
                                                   IkSolution* info) const {
  if (!wrist_) return solve_ik(X, seed, q, info);
  if (auto f = solve_arm(t, X.translation(), seed, q)) return f;
  if (status_ && ((*ik_.status_bits(q) ^ *status_) & 3))  // shoulder and elbow bits; the wrist may flip
    return SampleFault{RcsCode::ConfigurationChange,
                       "the path needs another shoulder/elbow configuration than the start's Status " +
                           std::to_string(*status_)};
  return std::nullopt;
}

std::optional<SampleFault> CartesianSampler::solve_arm(double t, const Vec3& p, const VecX& seed,
                                                       VecX& q) const {
  q = seed;
  const double s = std::clamp(wrist_->fraction(t), 0.0, 1.0);
  for (int i = 3; i < model_.nq; ++i) q[i] = wrist_->q_start[i] + s * (wrist_->q_end[i] - wrist_->q_start[i]);
  for (int iter = 0; iter < 30; ++iter) {  // Newton on q1..q3: quadratic convergence from the previous sample
    const Vec3 e = p - tcp_in_world(model_, q).translation();
    if (e.norm() < 1e-13) return within_limits(q);
    const Eigen::Matrix3d J = geometric_jacobian(model_, q).topLeftCorner<3, 3>();
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(J);
    if (lu.rank() < 3 || std::fabs(J.determinant()) < 1e-9)
      return SampleFault{RcsCode::SingularityOnPath, "the arm (A1–A3) is singular on the path"};
    q.head<3>() += lu.solve(e);
  }
  return SampleFault{RcsCode::PathOutOfReach, "the arm (A1–A3) cannot put the TCP on the path"};
}

// The arm's Newton solution inside the position limits (the IK's solutions are checked by the IK; the wrist
// is interpolated between two checked ends).
std::optional<SampleFault> CartesianSampler::within_limits(const VecX& q) const {
  for (int i = 0; i < model_.nq; ++i) {
    const JointLimits& l = model_.limits[i];
    if (q[i] < l.q_min || q[i] > l.q_max)
      return SampleFault{
          RcsCode::PathOutOfReach,
          model_.joint_names[i] +
              format_text(" would leave its position limits on the path (%.4g° in [%.4g°, %.4g°])",
                          q[i] * kRadToDeg, l.q_min * kRadToDeg, l.q_max * kRadToDeg)};
  }
  return std::nullopt;
}

std::optional<SampleFault> CartesianSampler::solve_ik(const Iso3& X, const VecX& seed, VecX& q,
                                                      IkSolution* info) const {
  IkRequest req;
  req.X_WT = X;
  req.seed = seed;
  req.status = status_;
  IkResult r = ik_.solve(req);
  if (!r.solutions.empty()) {
    q = r.solutions.front().q;
    if (info) *info = std::move(r.solutions.front());
    return std::nullopt;
  }
  if (status_) {  // reachable at all, just not in this configuration?
    req.status.reset();
    const IkResult any = ik_.solve(req);
    if (!any.solutions.empty() && any.solutions.front().status)
      return SampleFault{RcsCode::ConfigurationChange,
                         "the path needs Status " + std::to_string(*any.solutions.front().status) +
                             " but the motion runs in Status " + std::to_string(*status_) +
                             " (LIN/CIRC keep the configuration; use PTP to change it)"};
  }
  std::string why = r.error.empty() ? "no IK solution" : r.error;
  if (!r.rejected.empty()) why += " (" + r.rejected.front() + ")";
  return SampleFault{RcsCode::PathOutOfReach, why};
}

std::optional<SampleFault> CartesianSampler::check_singularity(const IkSolution& s) const {
  if (!s.singularity) return std::nullopt;
  const SingularityMeasure& m = *s.singularity;
  // Leaving a singular start is allowed; coming (closer) to a singularity is not.
  auto closer = [&](double now, double start_value) { return !start_ || now < start_value - 1e-9; };
  if (s.near_wrist && closer(m.wrist_rad, start_ ? start_->wrist_rad : 0))
    return SampleFault{RcsCode::SingularityOnPath,
                       "passes the wrist singularity (" + model_.joint_names[4] +
                           format_text(" %.3g° from axes 4 and 6 colinear)", m.wrist_rad * kRadToDeg)};
  if (s.near_elbow && closer(m.elbow_rad, start_ ? start_->elbow_rad : 0))
    return SampleFault{RcsCode::SingularityOnPath,
                       "passes the elbow singularity (" + model_.joint_names[2] +
                           format_text(" %.3g° from the arm stretched or folded)", m.elbow_rad * kRadToDeg)};
  if (s.near_shoulder && closer(m.shoulder_m, start_ ? start_->shoulder_m : 0))
    return SampleFault{RcsCode::SingularityOnPath,
                       "passes the shoulder singularity (wrist centre" +
                           format_text(" %.3g mm from axis ", m.shoulder_m * 1e3) + model_.joint_names[0] +
                           ")"};
  return std::nullopt;
}

std::optional<SampleFault> CartesianSampler::sample(const PoseFunction& pose, double t, IpoSample& out) {
  auto at = [&](std::optional<SampleFault> f) {
    f->what += format_text(" at t = %.4g s", t);
    return f;
  };
  Iso3 X = pose(t);
  IkSolution info;
  VecX q;
  if (auto f = solve(t, X, prev_, q, &info)) return at(f);
  // A configuration crossing inside one cycle shows as a jump (A4/A6 by π at the wrist, A1 at the shoulder).
  Eigen::Index k;
  if ((q - prev_).cwiseAbs().maxCoeff(&k) > kPi / 2)
    return at(
        SampleFault{RcsCode::SingularityOnPath,
                    model_.joint_names[k] + format_text(" would turn by %.0f° within one cycle: the path "
                                                        "crosses a singularity",
                                                        std::fabs(q[k] - prev_[k]) * kRadToDeg)});
  if (wrist_)
    X = tcp_in_world(model_, q);  // the orientation results from the wrist joints
  else if (auto f = check_singularity(info))
    return at(f);
  constexpr double h = kDifferenceStep;
  VecX q_plus, q_minus;
  if (auto f = solve(t + h, pose(t + h), q, q_plus, nullptr)) return at(f);
  if (auto f = solve(t - h, pose(t - h), q, q_minus, nullptr)) return at(f);
  out.t = t;
  out.qd = (q_plus - q_minus) / (2 * h);
  out.qdd = (q_plus - 2 * q + q_minus) / (h * h);
  out.q = std::move(q);
  out.X_WT = X;
  prev_ = out.q;
  return std::nullopt;
}

}  // namespace rds
