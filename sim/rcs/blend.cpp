#include "sim/rcs/blend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/cartesian_sampler.hpp"

namespace rds {
namespace {

constexpr double kEps = 1e-12;

double programmed_speed(const PlannedMotion& m, const PlannerSettings& s) {
  return m.spec().speeds.vel_cp * s.override_speed;
}

// The speed C_VEL's `fraction` names for motion m: of its programmed speed, less what rounding its duration
// up to whole IPO cycles takes (the profile is slowed uniformly from T to T' ≤ T + ipo, its speed by T/T' ≥
// 1 − ipo/T'): so 100 % is met by a motion that reaches its programmed speed.
double velocity_criterion(const PlannedMotion& m, double fraction, const PlannerSettings& s) {
  const double rounding = m.cycles() > 0 ? 1.0 / m.cycles() : 0.0;
  return fraction * programmed_speed(m, s) * (1 - rounding);
}

// Does A's criterion hold at its sample k (the zone has been entered)?
bool entered(const PlannedMotion& A, int k, const PlannerSettings& s) {
  const Approx& ap = A.spec().approx;
  if (ap.ptp_fraction) return A.axis_fraction_left(k) <= *ap.ptp_fraction / 2 + kEps;
  if (!A.cartesian()) return ap.dis_m && A.path_left(k) >= 0 && A.path_left(k) <= *ap.dis_m + kEps;
  const CartesianMotion& c = *A.cartesian();
  const double t = k * s.ipo_cycle;
  if (ap.dis_m) return c.path_length() - c.path_done(t) <= *ap.dis_m + kEps;
  if (ap.ori_rad) return c.rotation_angle() - c.angle_done(t) <= *ap.ori_rad + kEps;
  if (ap.vel_fraction)
    return 2 * k >= A.cycles() && c.path_speed(t) <= velocity_criterion(A, *ap.vel_fraction, s);
  return false;
}

// Is B, m cycles after its start, still inside the zone of A's end point (same criterion, mirrored)?
bool still_inside(const PlannedMotion& A, const PlannedMotion& B, int m, const PlannerSettings& s) {
  const Approx& ap = A.spec().approx;
  const double t = m * s.ipo_cycle;
  if (ap.ptp_fraction) return !B.cartesian() ? B.axis_fraction_done(m) <= *ap.ptp_fraction / 2 + kEps : true;
  if (!B.cartesian()) return true;  // a PTP after a LIN/CIRC: only the half-motion bound applies
  const CartesianMotion& c = *B.cartesian();
  if (ap.dis_m) return c.path_done(t) <= *ap.dis_m + kEps;
  if (ap.ori_rad) return c.angle_done(t) <= *ap.ori_rad + kEps;
  if (ap.vel_fraction) return c.path_speed(t) <= velocity_criterion(B, *ap.vel_fraction, s) + kEps;
  return true;
}

// Why the zone does not fit into half of A or B ("" when it does).
std::string zone_misfit(const PlannedMotion& A, const PlannedMotion& B, const PlannerSettings& s) {
  const Approx& ap = A.spec().approx;
  auto too_big = [](const char* what, double zone, double half, const PlannedMotion& m, double unit,
                    const char* u) {
    return std::string(what) + format_text(" = %.4g", zone * unit) + u + " is more than half of " +
           motion_name(m.spec(), m.index()) + format_text(" (%.4g", half * unit) + u + ")";
  };
  for (const PlannedMotion* m : {&A, &B}) {
    if (!m->cartesian()) continue;
    const CartesianMotion& c = *m->cartesian();
    if (ap.dis_m && *ap.dis_m > c.path_length() / 2 + kEps)  // kEps: 10 mm on a 20 mm LIN fits
      return too_big("the zone C_DIS", *ap.dis_m, c.path_length() / 2, *m, 1e3, " mm");
    if (ap.ori_rad && c.rotation_angle() > 0 && *ap.ori_rad > c.rotation_angle() / 2 + kEps)
      return too_big("the zone C_ORI", *ap.ori_rad, c.rotation_angle() / 2, *m, kRadToDeg, "°");
  }
  if (ap.vel_fraction && A.cartesian()) {
    double peak = 0;
    for (int k = 0; k <= A.cycles(); ++k) peak = std::max(peak, A.cartesian()->path_speed(k * s.ipo_cycle));
    if (peak < velocity_criterion(A, *ap.vel_fraction, s))
      return format_text(
          "the path speed peaks at %.3g m/s, below C_VEL = %.3g %% of the programmed speed: the "
          "motion is too short for velocity fly-by",
          peak, *ap.vel_fraction * 100);
  }
  return {};
}

std::string check_limits(const RobotModel& model, const PlannedMotion& A, const PlannedMotion& B,
                         const std::vector<IpoSample>& blend, double ipo) {
  std::vector<IpoSample> seam;  // A's sample before the overlap, the overlap, B's sample after it
  const int k0 = A.cycles() - static_cast<int>(blend.size()) + 1;
  if (k0 > 0) seam.push_back(A.samples()[k0 - 1]);
  seam.insert(seam.end(), blend.begin(), blend.end());
  if (blend.size() < B.samples().size()) seam.push_back(B.samples()[blend.size()]);
  const bool smooth =
      A.spec().speeds.planner == ProfileKind::Smooth && B.spec().speeds.planner == ProfileKind::Smooth;
  const LimitUse u = limit_use(model, seam, ipo, smooth);
  constexpr double tol = 1 + 1e-9;
  if (u.v > tol)
    return model.joint_names[u.axis_v] + format_text(" would need %.3g× its velocity limit", u.v);
  if (u.a > tol)
    return model.joint_names[u.axis_a] + format_text(" would need %.3g× its acceleration limit", u.a);
  if (u.j > tol) return model.joint_names[u.axis_j] + format_text(" would need %.3g× its jerk limit", u.j);
  return {};
}

}  // namespace

int criterion_cycles(const PlannedMotion& A, const PlannerSettings& s) {
  const int n = A.cycles();
  int k = n;
  while (2 * (n - k + 1) <= n && entered(A, k - 1, s)) --k;
  return n - k;
}

BlendWindow blend_window(const PlannedMotion& A, const PlannedMotion& B, const PlannerSettings& s) {
  if (!A.spec().approx.any()) return {};
  if (B.spec().type == MotionType::Wait) return {0, false, "a WAIT follows"};
  if (A.cycles() == 0 || B.cycles() == 0) return {0, false, "a motion of zero length takes part"};
  if (std::string why = zone_misfit(A, B, s); !why.empty()) return {0, false, why};
  int m = std::min(criterion_cycles(A, s), B.cycles() / 2);
  while (m > 0 && !still_inside(A, B, m, s)) --m;
  if (m == 0) return {0, false, "the blend would be shorter than one IPO cycle"};
  return {m, true, {}};
}

BlendSamples blend_samples(const RobotModel& model, const InverseKinematics& ik, const PlannedMotion& A,
                           const PlannedMotion& B, int m, const PlannerSettings& s) {
  BlendSamples out;
  out.samples.resize(m + 1);
  const int k0 = A.cycles() - m;
  const double ipo = s.ipo_cycle;
  // Cartesian superposition needs both poses as functions of time; a #JOINT-orientation motion has its
  // orientation only through its joints, so it blends in joint space like a PTP.
  auto posed = [](const PlannedMotion& x) { return x.cartesian() && x.spec().speeds.ori != OriMode::Joint; };
  if (posed(A) && posed(B)) {
    const CartesianMotion &a = *A.cartesian(), &b = *B.cartesian();
    const Vec3 corner = A.X_end().translation();
    const Mat3 R_corner_T = A.X_end().linear().transpose();
    const double t0 = k0 * ipo;
    const PoseFunction pose = [&](double t) {
      const Iso3 Xa = a.pose(t0 + t), Xb = b.pose(t);
      Iso3 X = Iso3::Identity();
      X.translation() = Xa.translation() + Xb.translation() - corner;
      X.linear() = Xa.linear() * R_corner_T * Xb.linear();  // A's rotation, then B's rotation from the corner
      return X;
    };
    CartesianSampler sampler(model, ik, A.samples()[k0].q);
    for (int j = 0; j <= m; ++j)
      if (auto f = sampler.sample(pose, j * ipo, out.samples[j])) {
        out.fault = f->what;
        return out;
      }
  } else {
    const VecX& corner = A.q_end();
    for (int j = 0; j <= m; ++j) {
      const IpoSample &a = A.samples()[k0 + j], &b = B.samples()[j];
      IpoSample& o = out.samples[j];
      o.q = a.q + b.q - corner;
      o.qd = a.qd + b.qd;
      o.qdd = a.qdd + b.qdd;
      o.X_WT = tcp_in_world(model, o.q);
    }
  }
  for (int j = 0; j <= m; ++j) {
    out.samples[j].t = (k0 + j) * ipo;  // A's local time
    out.samples[j].motion = j == 0 ? A.index() : B.index();
  }
  out.fault = check_limits(model, A, B, out.samples, ipo);
  return out;
}

}  // namespace rds
