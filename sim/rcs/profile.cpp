#include "sim/rcs/profile.hpp"

#include <algorithm>
#include <cmath>

namespace rds {

void Profile::add(double duration, double jerk, double a0) {
  if (duration <= 0) return;
  Piece p;
  p.duration = duration;
  p.jerk = jerk;
  p.a0 = a0;
  if (count_ > 0) {  // continue p and v from the previous piece's end
    const Piece& q = pieces_[count_ - 1];
    const double t = q.duration;
    p.p0 = q.p0 + q.v0 * t + q.a0 * t * t / 2 + q.jerk * t * t * t / 6;
    p.v0 = q.v0 + q.a0 * t + q.jerk * t * t / 2;
  } else {
    p.v0 = v_start_;
  }
  pieces_[count_++] = p;
  duration_ += duration;
}

Profile Profile::rest_to_rest(ProfileKind kind, double distance, const ProfileLimits& lim) {
  Profile pr;
  pr.sign_ = distance < 0 ? -1.0 : 1.0;
  const double D = std::fabs(distance), V = lim.v, A = lim.a, J = lim.j;
  pr.length_ = D;
  if (D == 0) return pr;
  if (kind == ProfileKind::Ramp) {
    // Trapezoid: cruise at V if D ≥ V²/A, else a triangle with peak speed √(A·D).
    const double v_peak = D >= V * V / A ? V : std::sqrt(A * D);
    const double t_acc = v_peak / A, t_cruise = (D - v_peak * t_acc) / v_peak;
    pr.add(t_acc, 0, A);
    pr.add(t_cruise, 0, 0);
    pr.add(t_acc, 0, -A);
    return pr;
  }
  // 7 segments +J, 0, −J | cruise | −J, 0, +J: t_j (jerk), t_a (constant acceleration), t_v (cruise).
  double t_j, t_a, t_v;
  const double t_acc_full = V * J >= A * A ? V / A + A / J : 2 * std::sqrt(V / J);  // 0 → V
  if (D >= V * t_acc_full) {                                                        // V reached
    t_j = V * J >= A * A ? A / J : std::sqrt(V / J);
    t_a = V * J >= A * A ? V / A - A / J : 0.0;
    t_v = (D - V * t_acc_full) / V;
  } else {
    const double v_p = (-A * A / J + std::sqrt(A * A * A * A / (J * J) + 4 * A * D)) / 2;
    if (v_p >= A * A / J) {  // A reached, V not
      t_j = A / J;
      t_a = v_p / A - A / J;
    } else {  // neither
      t_j = std::cbrt(D / (2 * J));
      t_a = 0;
    }
    t_v = 0;
  }
  const double a_p = J * t_j;
  pr.add(t_j, J, 0);
  pr.add(t_a, 0, a_p);
  pr.add(t_j, -J, a_p);
  pr.add(t_v, 0, 0);
  pr.add(t_j, -J, 0);
  pr.add(t_a, 0, -a_p);
  pr.add(t_j, J, -a_p);
  return pr;
}

void Profile::stretch_to(double duration) {
  if (rests_at_ends() && duration_ > 0 && duration > this->duration()) {
    scale_ = duration / duration_;
    stretched_ = duration;
  }
}

double Profile::next_zero_acceleration(double t) const {
  constexpr double kZero = 1e-12;  // [m/s²]: the pieces' own zeros are exact, this absorbs round-off
  double start = 0;
  for (int k = 0; k < count_; ++k) {
    const Piece& q = pieces_[k];
    const bool zero_at_start = std::fabs(q.a0) <= kZero;
    if (zero_at_start && t <= start * scale_) return start * scale_;
    if (zero_at_start && q.jerk == 0 && t < (start + q.duration) * scale_) return t;  // inside a cruise
    start += q.duration;
  }
  return std::max(t, duration());
}

MotionSample Profile::sample(double t) const {
  if (count_ == 0) return {0, sign_ * v_end_, sign_ * a_end_, 0};  // zero length: equal boundary states
  MotionSample s;
  double tau = std::clamp(t / scale_, 0.0, duration_);
  int k = 0;
  while (k < count_ - 1 && tau > pieces_[k].duration) tau -= pieces_[k++].duration;
  const Piece& q = pieces_[k];
  tau = std::min(tau, q.duration);
  s.p = q.p0 + q.v0 * tau + q.a0 * tau * tau / 2 + q.jerk * tau * tau * tau / 6;
  s.v = q.v0 + q.a0 * tau + q.jerk * tau * tau / 2;
  s.a = q.a0 + q.jerk * tau;
  s.j = q.jerk;
  if (t >= duration()) s = {length_, v_end_, a_end_, 0};  // the end is exact, not a sum of rounded pieces
  const double k1 = 1 / scale_;
  return {sign_ * s.p, sign_ * s.v * k1, sign_ * s.a * k1 * k1, sign_ * s.j * k1 * k1 * k1};
}

double Profile::time_at_position(double p) const {
  p = std::fabs(p);
  if (count_ == 0 || p <= 0) return 0;
  if (p >= length_) return duration();
  double t0 = 0;
  int k = 0;
  while (k < count_ - 1 && pieces_[k + 1].p0 <= p) t0 += pieces_[k++].duration;
  const Piece& q = pieces_[k];
  auto at = [&q](double tau) {
    return q.p0 + q.v0 * tau + q.a0 * tau * tau / 2 + q.jerk * tau * tau * tau / 6;
  };
  auto speed = [&q](double tau) { return q.v0 + q.a0 * tau + q.jerk * tau * tau / 2; };
  // at() is non-decreasing on the piece: Newton inside a shrinking bracket (bisection where a step leaves
  // it or the speed is 0), until the position is within 1e-15 of p or the bracket two adjacent doubles.
  double lo = 0, hi = q.duration, tau = 0.5 * (lo + hi);
  for (int i = 0; i < 200; ++i) {
    const double f = at(tau) - p;
    if (std::fabs(f) <= 1e-15 * (1 + p)) return (t0 + tau) * scale_;
    (f < 0 ? lo : hi) = tau;
    const double v = speed(tau);
    double next = v > 0 ? tau - f / v : lo;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next <= lo || next >= hi) break;
    tau = next;
  }
  return (t0 + hi) * scale_;
}

double Profile::max_speed(double ta, double tb) const {
  if (count_ == 0) return std::fabs(v_end_);
  const double a = std::clamp(ta / scale_, 0.0, duration_), b = std::clamp(tb / scale_, a, duration_);
  double best = std::max(std::fabs(sample(ta).v), std::fabs(sample(tb).v)) * scale_;  // unscaled
  double t0 = 0;
  for (int k = 0; k < count_; t0 += pieces_[k++].duration) {
    const Piece& q = pieces_[k];
    const double lo = std::max(a, t0), hi = std::min(b, t0 + q.duration);
    if (lo > hi) continue;
    auto v = [&q](double tau) { return q.v0 + q.a0 * tau + q.jerk * tau * tau / 2; };
    best = std::max({best, std::fabs(v(lo - t0)), std::fabs(v(hi - t0))});
    if (q.jerk != 0) {  // a = a0 + j·τ = 0 inside
      const double tau = -q.a0 / q.jerk;
      if (tau > lo - t0 && tau < hi - t0) best = std::max(best, std::fabs(v(tau)));
    }
  }
  return best / scale_;
}

}  // namespace rds
