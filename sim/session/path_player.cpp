#include "sim/session/path_player.hpp"

#include <algorithm>
#include <cmath>

#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/fine_interpolation.hpp"

namespace rds {

void PathPlayer::reset(const IpoSample& start) {
  buf_.assign(1, start);
  buf_.front().t = 0;
  tau_ = 0;
  rate_ = target_ = 1;
  slope_ = 0;
  cycle_ = 0;
  ended_ = true;
  path_qd_ = VecX::Zero(start.q.size());
}

void PathPlayer::set_rate(double rate, double ramp_s) {
  target_ = std::clamp(rate, 0.0, 1.0);
  slope_ = ramp_s > 0 ? std::fabs(target_ - rate_) / ramp_s : INFINITY;
}

IpoStatus PathPlayer::next(Interpolator& ip, IpoSample& out) {
  const double r0 = rate_;
  const double step = slope_ * ipo_;
  const double r1 = r0 < target_ ? std::min(target_, r0 + step) : std::max(target_, r0 - step);
  double tau = tau_ + 0.5 * (r0 + r1) * ipo_;  // ṡ = r, trapezoid over the cycle (exact for a linear ramp)
  while (buf_.back().t < tau - 1e-9) {  // fetch the program-time samples up to the new point of the path
    IpoSample s;
    const IpoStatus st = ip.next(s);
    if (st == IpoStatus::NeedMoreData) return st;  // no step: the caller gives the next target first
    if (st == IpoStatus::Idle) break;
    ended_ = st == IpoStatus::Final;
    buf_.push_back(std::move(s));
  }
  tau = std::min(tau, buf_.back().t);  // the end of the path: stand there
  while (buf_.size() > 1 && buf_[1].t <= tau + 1e-9) buf_.pop_front();
  const IpoSample& a = buf_.front();
  if (std::fabs(a.t - tau) < 1e-9 || buf_.size() == 1) {  // on a sample: take it as it is
    tau = a.t;
    out = a;
    path_qd_ = a.qd;
    out.qd = r1 * a.qd;
    out.qdd = r1 * r1 * a.qdd + (r1 - r0) / ipo_ * a.qd;
    if (buf_.size() == 1 && ended_ && tau >= a.t) out.qd.setZero(), out.qdd.setZero();
  } else {  // between two samples: the quintic through both, in program time
    const IpoSample& b = buf_[1];
    JointCommand& c = between_;
    if (c.q.size() != a.q.size()) c = {VecX(a.q.size()), VecX(a.q.size()), VecX(a.q.size())};
    fine_interpolate(a, b, tau, c);
    out.q = c.q;
    path_qd_ = c.qd;
    out.qd = r1 * c.qd;
    out.qdd = r1 * r1 * c.qdd + (r1 - r0) / ipo_ * c.qd;
    out.X_WT = tcp_in_world(*model_, out.q);
    out.motion = b.motion;
  }
  tau_ = tau;
  rate_ = r1;
  out.t = static_cast<double>(++cycle_) * ipo_;
  return ended_ && buf_.size() == 1 ? IpoStatus::Final : IpoStatus::Ok;
}

}  // namespace rds
