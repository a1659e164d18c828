#pragma once
// The fly-by checks of a random-chain plan (random_chain_checks.hpp): every fly-by inside its criterion, its
// window, and every sample on its motion's path or inside the zone of the blend it belongs to.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "sim/kinematics/jacobian.hpp"
#include "sim/rcs/cartesian_sampler.hpp"
#include "tests/rcs/random_chain_case.hpp"

namespace rds::test::random_chains {

// ---- fly-by criteria
// A zone from the 103 message of the look-ahead ("the zone C_DIS is reduced from 20 mm to 7.5 mm").
inline std::optional<double> reduced_zone(const PlanResult& r, int motion) {
  for (const RcsMessage& msg : r.messages) {
    if (msg.code != RcsCode::FlybyZoneReduced || msg.motion != motion) continue;
    const size_t at = msg.text.find(" mm to ");
    if (msg.text.find("the zone C_DIS is reduced") == std::string::npos || at == std::string::npos) continue;
    return std::strtod(msg.text.c_str() + at + 7, nullptr) * 1e-3;
  }
  return std::nullopt;
}
inline bool explained(const PlanResult& r, int motion) {
  for (const RcsMessage& msg : r.messages)
    if (msg.motion == motion &&
        (msg.code == RcsCode::FlybyNotPossible || msg.code == RcsCode::FlybyNoNextMotion))
      return true;
  return false;
}
// The largest fraction of its distance any axis has left at q (C_PTP: blend.cpp's axis_fraction).
inline double fraction_left(const VecX& q, const VecX& q0, const VecX& q1) {
  double f = 0;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double d = std::fabs(q1[i] - q0[i]);
    if (d > 1e-12) f = std::max(f, std::fabs(q1[i] - q[i]) / d);
  }
  return f;
}
inline double rotation_between(const Mat3& a, const Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

inline void check_flyby(const RobotModel* m, Case& c, const std::vector<Info>& in, Stats& stats) {
  const PlanResult& r = c.r;
  const double ipo = c.program.settings.ipo_cycle;
  const int n = static_cast<int>(in.size());
  auto at = [&](double t) -> const IpoSample* {
    const long k = std::lround(t / ipo);
    return k >= 0 && k < static_cast<long>(r.samples.size()) ? &r.samples[k] : nullptr;
  };
  constexpr double kOn = 1e-9;  // [m] / [rad]: on a path
  // The zone radius of each junction that flies by (0: none): Cartesian [m]; a joint chain's [rad].
  std::vector<double> zone(n, 0);
  for (int j = 0; j < n; ++j) {
    const Info& A = in[j];
    const MotionTiming& tA = r.timing[j];
    const Approx& ap = A.spec->approx;
    const std::string name =
        "motion " + std::to_string(j + 1) + " (" + std::string(to_string(A.spec->type)) + ")";
    if (!tA.flyby) {
      if (ap.any() && !explained(r, j + 1))
        c.fail("fly-by explained", name + " has a fly-by criterion, stops exactly, and no message says why");
      continue;
    }
    if (!ap.any()) c.fail("fly-by", name + " flies by without a criterion");
    if (j + 1 >= n) {
      c.fail("fly-by", name + " flies by into nothing");
      continue;
    }
    const Info& B = in[j + 1];
    const MotionTiming& tB = r.timing[j + 1];
    const std::string kind = ap.dis_m ? "C_DIS" : ap.vel_fraction ? "C_VEL" : ap.ori_rad ? "C_ORI" : "C_PTP";
    const Vec3 P = A.corner;
    if (A.chain && B.chain) {  // the look-ahead's contour
      stats.flybys["chain " + kind]++;
      if (A.spec->type == MotionType::Ptp || B.spec->type == MotionType::Ptp) {  // a joint chain
        if (!ap.ptp_fraction || A.spec->type != B.spec->type) {
          c.fail("fly-by", name + ": a look-ahead junction of a PTP without C_PTP or with a LIN/CIRC");
          continue;
        }
        // Its zone: C_PTP/2 of the shorter motion's joint distance (Euclidean) [rad].
        zone[j] = *ap.ptp_fraction / 2 * std::min((A.q_end - A.q_start).norm(), (B.q_end - B.q_start).norm());
        continue;
      }
      if (!ap.dis_m) {
        c.fail("fly-by", name + ": a look-ahead junction without C_DIS");
        continue;
      }
      const double d = std::min({*ap.dis_m, A.path.length / 2, B.path.length / 2});
      const auto reported = reduced_zone(r, j + 1);
      if (d < *ap.dis_m - 1e-9 && (!reported || std::fabs(*reported - d) > 5e-4 * d + 1e-9))
        c.fail("fly-by zone", name + ": the zone is " + num(d * 1e3) + " mm (half a motion), reported " +
                                  (reported ? num(*reported * 1e3) + " mm" : "nothing"));
      zone[j] = d;
      continue;
    }
    // Superposition: the blend runs from B's start to A's end, a whole number of cycles ≥ 1, within A's
    // second and B's first half.
    stats.flybys["superposition " + kind]++;
    const double overlap = tA.end_s - tB.start_s;
    if (overlap < ipo - 1e-9 || overlap > 0.5 * (tA.end_s - tA.start_s) + 1e-9 ||
        overlap > 0.5 * (tB.end_s - tB.start_s) + 1e-9)
      c.fail("fly-by window", name + ": blend [" + num(tB.start_s, 6) + ", " + num(tA.end_s, 6) +
                                  "] s of A [" + num(tA.start_s, 6) + ", " + num(tA.end_s, 6) + "] and B [" +
                                  num(tB.start_s, 6) + ", " + num(tB.end_s, 6) + "]");
    const IpoSample* s0 = at(tB.start_s);  // A's own sample: its criterion holds there
    const IpoSample* s1 = at(tA.end_s);    // B's own sample: still inside the zone
    if (!s0 || !s1) {
      c.fail("fly-by window", name + ": the blend's ends are not samples");
      continue;
    }
    auto crit = [&](const char* which, double value, double max, const IpoSample& s) {
      stats.see(std::string("fly-by ") + kind + " " + which + " / criterion", value / std::max(max, 1e-300),
                [&] { return "case " + std::to_string(c.index) + " " + name + " t = " + num(s.t, 6); });
      if (value > max + 1e-9)
        c.fail("fly-by criterion", name + " " + kind + " " + which + " at t = " + num(s.t, 6) + ": " +
                                       num(value, 6) + " > " + num(max, 6));
    };
    const bool cart_A = A.cart, cart_B = B.cart;
    if (ap.dis_m) {
      if (cart_A)
        crit("path left at the blend start", A.path.length - A.path.done(s0->X_WT.translation()), *ap.dis_m,
             *s0);
      if (cart_B) crit("path done at the blend end", B.path.done(s1->X_WT.translation()), *ap.dis_m, *s1);
    } else if (ap.ori_rad) {
      if (cart_A && !A.joint_ori)
        crit("rotation left at the blend start", rotation_between(s0->X_WT.linear(), A.R_end), *ap.ori_rad,
             *s0);
      if (cart_B && !B.joint_ori)
        crit("rotation done at the blend end", rotation_between(s1->X_WT.linear(), A.R_end), *ap.ori_rad,
             *s1);
    } else if (ap.vel_fraction) {
      // The speed is read from q̇, which at the blend's ends also holds the other motion's q̇ at its rest
      // end: the sampler's difference artefact of check_stops (acc_cp·h/4 for a ramp LIN/CIRC).
      auto artefact = [](const Info& x) {
        const MotionSpeeds& sp = x.spec->speeds;
        const double hd = CartesianSampler::kDifferenceStep;
        if (!x.cart) return 0.0;
        return 1.05 * (sp.planner == ProfileKind::Smooth ? sp.jerk_cp * hd * hd / 12 : sp.acc_cp * hd / 4);
      };
      if (cart_A)
        crit("path speed at the blend start", path_speed(*m, *s0),
             *ap.vel_fraction * A.spec->speeds.vel_cp * (1 + 1e-4) + artefact(B), *s0);
      if (cart_B)
        crit("path speed at the blend end", path_speed(*m, *s1),
             *ap.vel_fraction * B.spec->speeds.vel_cp * (1 + 1e-4) + artefact(A), *s1);
    } else if (ap.ptp_fraction) {
      crit("axis fraction left at the blend start", fraction_left(s0->q, A.q_start, A.q_end),
           *ap.ptp_fraction / 2, *s0);
      if (B.spec->type == MotionType::Ptp)
        crit("axis fraction done at the blend end", fraction_left(s1->q, B.q_end, B.q_start),
             *ap.ptp_fraction / 2, *s1);
    }
    // In Cartesian superposition each piece's distance from the corner shrinks / grows convexly in time,
    // so the blend stays within the larger of its two ends' distances (≤ C_DIS for C_DIS).
    if (cart_A && cart_B && !A.joint_ori && !B.joint_ori)
      zone[j] = std::max((s0->X_WT.translation() - P).norm(), (s1->X_WT.translation() - P).norm());
    // PTP → PTP in joint space: each axis at most ptp/2 of A's distance before and of B's after the corner.
    if (ap.ptp_fraction && B.spec->type == MotionType::Ptp)
      for (double t = tB.start_s; t <= tA.end_s + 1e-9; t += ipo)
        if (const IpoSample* s = at(t))
          for (int i = 0; i < m->nq; ++i) {
            const double bound =
                *ap.ptp_fraction / 2 *
                (std::fabs(A.q_end[i] - A.q_start[i]) + std::fabs(B.q_end[i] - B.q_start[i]));
            if (std::fabs(s->q[i] - A.q_end[i]) > bound + 1e-9)
              c.fail("fly-by zone", name + " C_PTP: " + m->joint_names[i] + " at t = " + num(s->t, 6) +
                                        " is " + num(std::fabs(s->q[i] - A.q_end[i]), 4) +
                                        " rad from the corner, over " + num(bound, 4));
          }
  }
  // Every sample on its motion's path, or in the blend from the motion before (samples of a blend are
  // labelled with the motion it leads into), inside that blend's zone.
  for (const IpoSample& s : r.samples) {
    const int j = s.motion - 1;
    if (j < 0) continue;
    const Info& f = in[j];
    const Vec3 x = s.X_WT.translation();
    bool on = false;
    if (f.cart)
      on = f.path.distance(x) <= kOn;
    else if (f.spec->type == MotionType::Wait)
      on = (s.q - f.q_end).cwiseAbs().maxCoeff() <= 1e-12;
    else {  // a PTP: every axis between its start and its target (each axis moves monotonically)
      on = true;
      for (int i = 0; i < m->nq; ++i)
        on = on && s.q[i] >= std::min(f.q_start[i], f.q_end[i]) - kOn &&
             s.q[i] <= std::max(f.q_start[i], f.q_end[i]) + kOn;
    }
    if (on) continue;
    if (j == 0 || !r.timing[j - 1].flyby) {
      c.fail("on the path", "t = " + num(s.t, 6) + ": motion " + std::to_string(j + 1) +
                                "'s sample is off its path by " +
                                (f.cart ? num(f.path.distance(x), 3) + " m" : std::string("its joint box")) +
                                " and not in a blend");
      continue;
    }
    const Info& A = in[j - 1];
    if (A.cart && A.path.distance(x) <= kOn) continue;
    const bool cartesian_blend = A.cart && f.cart && !A.joint_ori && !f.joint_ori;
    if (A.chain && f.chain && !A.cart && !f.cart) {
      // A joint chain's blend (JointBlend): each axis within d·max(|u_A|, |u_B|) of the corner, which
      // is within C_PTP/2 of each motion's distance on that axis.
      const double d = zone[j - 1];
      const VecX uA = (A.q_end - A.q_start).normalized(), uB = (f.q_end - f.q_start).normalized();
      double worst = 0;
      for (int i = 0; i < m->nq; ++i) {
        const double bound = d * std::max(std::fabs(uA[i]), std::fabs(uB[i]));
        worst = std::max(worst, std::fabs(s.q[i] - A.q_end[i]) / std::max(bound, 1e-300));
        if (std::fabs(s.q[i] - A.q_end[i]) > bound + 1e-9)
          c.fail("fly-by zone", "t = " + num(s.t, 6) + " in the joint blend into motion " +
                                    std::to_string(j + 1) + ": " + m->joint_names[i] + " " +
                                    num(std::fabs(s.q[i] - A.q_end[i]), 6) + " rad from the corner, over " +
                                    num(bound, 6));
      }
      stats.see("fly-by: joint chain, axis from the corner / zone bound", worst, [&] {
        return "case " + std::to_string(c.index) + " t = " + num(s.t, 6) + " motion " + std::to_string(j + 1);
      });
    } else if (cartesian_blend) {
      const double e = (x - A.corner).norm();
      stats.see("fly-by: distance from the corner / zone", e / zone[j - 1], [&] {
        return "case " + std::to_string(c.index) + " t = " + num(s.t, 6) + " motion " + std::to_string(j + 1);
      });
      if (e > zone[j - 1] + 1e-9)
        c.fail("fly-by zone", "t = " + num(s.t, 6) + " in the blend into motion " + std::to_string(j + 1) +
                                  ": " + num(e * 1e3, 6) + " mm from the corner, zone " +
                                  num(zone[j - 1] * 1e3, 6) + " mm" +
                                  (A.chain ? " (look-ahead)" : " (superposition)"));
    } else if (s.t < r.timing[j].start_s - 1e-9 || s.t > r.timing[j - 1].end_s + 1e-9) {
      c.fail("on the path", "t = " + num(s.t, 6) + ": off the paths of motions " + std::to_string(j) +
                                " and " + std::to_string(j + 1) + " outside their joint-space blend");
    }
  }
}
}  // namespace rds::test::random_chains
