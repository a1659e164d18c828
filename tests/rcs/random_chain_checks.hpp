#pragma once
// The checks of one random-chain plan (tests/rcs/lookahead_random_test.cpp): sanity, joint limits and
// continuity, motion geometry and chains, Cartesian limits, exact stops, fly-by criteria and zones. Each
// failed check is recorded in the Case by name (the names are what RDS_RANDOM_CHAINS_MINIMIZE takes and
// kKnownDefects lists); the worst value/limit of each goes to the Stats.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "sim/core/pose.hpp"
#include "sim/kinematics/jacobian.hpp"
#include "sim/rcs/cartesian_sampler.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/rcs/random_chain_case.hpp"
#include "tests/rcs/random_chain_flyby.hpp"
#include "tests/rcs/random_programs.hpp"
#include "tests/rcs/rcs_fixture.hpp"

namespace rds::test::random_chains {

class RandomChainChecks : public RcsTest {
 protected:
  // ---- no crash, no NaN, one sample per cycle, messages as documented
  bool check_sanity(Case& c) const {
    const PlanResult& r = c.r;
    const double ipo = c.program.settings.ipo_cycle;
    const int n = static_cast<int>(c.program.motions.size());
    for (size_t k = 0; k < r.samples.size(); ++k) {
      const IpoSample& s = r.samples[k];
      if (!s.q.allFinite() || !s.qd.allFinite() || !s.qdd.allFinite() || !s.X_WT.matrix().allFinite()) {
        c.fail("finite", "sample " + std::to_string(k) + " at t = " + num(s.t, 6) + " is not finite");
        return false;
      }
      if (std::fabs(s.t - static_cast<double>(k) * ipo) > 1e-9) {
        c.fail("clock", "sample " + std::to_string(k) + " at t = " + num(s.t, 9) + ", not k·ipo");
        return false;
      }
      if (s.motion < 0 || s.motion > n || (k > 0 && s.motion < r.samples[k - 1].motion)) {
        c.fail("clock", "sample " + std::to_string(k) + " labelled motion " + std::to_string(s.motion));
        return false;
      }
    }
    static const std::set<int> warnings = {101, 102, 103, 104, 107};
    static const std::set<int> refusals = {201, 202, 203, 204, 205, 206, 207, 208, 209, 210, 216};
    int errors = 0;
    for (const RcsMessage& msg : r.messages) {
      const int code = static_cast<int>(msg.code);
      const bool known = msg.severity == Severity::Warning ? warnings.count(code) > 0
                         : msg.severity == Severity::Info  ? code == 105
                         : msg.severity == Severity::Error ? refusals.count(code) > 0
                                                           : false;
      if (msg.code == RcsCode::LookaheadSlowed && msg.text.find("re-plan failed") != std::string::npos)
        c.fail("look-ahead re-plan failed",
               msg.text);  // "cannot happen by construction" (lookahead_chain.cpp)
      else if (!known || msg.motion < 1 || msg.motion > n)
        c.fail("messages", "unexpected message " + std::string(to_string(msg.severity)) + " " +
                               std::to_string(code) + " about motion " + std::to_string(msg.motion) + ": " +
                               msg.text);
      if (msg.severity == Severity::Error) ++errors;
    }
    if (r.ok && errors > 0) c.fail("messages", "an ok plan with an error: " + r.messages.back().text);
    if (!r.ok && errors != 1)
      c.fail("messages",
             "a refusal must come with exactly one error (" + std::to_string(errors) + " errors)");
    // After a refusal the program ends there; its error says why, so finish() adds no 104 (interpolator.cpp).
    bool refused = false;
    for (const RcsMessage& msg : r.messages) {
      if (refused && msg.code == RcsCode::FlybyNoNextMotion)
        c.fail("messages after a refusal", "104 after the error: " + msg.text);
      refused = refused || msg.severity == Severity::Error;
    }
    if (r.timing.size() > static_cast<size_t>(n)) c.fail("timing", "more timing entries than motions");
    bool timing_ok = r.timing.size() <= static_cast<size_t>(n);
    for (size_t i = 0; i < r.timing.size(); ++i)
      if (r.timing[i].index != static_cast<int>(i) + 1) {
        c.fail("timing",
               "entry " + std::to_string(i) + " is about motion " + std::to_string(r.timing[i].index));
        timing_ok = false;
      }
    for (const IpoSample& s : r.samples)
      if (s.motion > static_cast<int>(r.timing.size())) {
        c.fail("timing", "a sample of motion " + std::to_string(s.motion) + ", which has no timing");
        timing_ok = false;
        break;
      }
    return timing_ok;
  }

  // ---- the joint limits and continuity, at every sample (the fixture's expect_within_limits, per case,
  // over mixed planners: C2 only where both samples belong to smooth motions not blended with a ramp)
  void check_joints(Case& c, Stats& stats) const {
    const PlanResult& r = c.r;
    const auto& motions = c.program.motions;
    const int n = static_cast<int>(motions.size());
    const double ipo = c.program.settings.ipo_cycle;
    auto smooth = [&](int j) {  // 0-based
      return j < 0 || j >= n || motions[j].type == MotionType::Wait ||
             motions[j].speeds.planner == ProfileKind::Smooth;
    };
    auto flies = [&](int j) { return j >= 0 && j < static_cast<int>(r.timing.size()) && r.timing[j].flyby; };
    std::vector<bool> c2(n + 1, true);  // by label (1-based; 0 = the start sample)
    for (int j = 0; j < n; ++j)
      c2[j + 1] = smooth(j) && !(flies(j - 1) && !smooth(j - 1)) && !(flies(j) && !smooth(j + 1));
    constexpr double tol = 1 + 1e-6;  // as expect_within_limits
    static const char* const names[6] = {"joint velocity",
                                         "joint acceleration",
                                         "joint step per cycle",
                                         "joint C1 (velocity change per cycle)",
                                         "joint C2 (acceleration change per cycle, smooth)",
                                         "joint position beyond its limit [rad] (< 0: inside)"};
    Peak peaks[6];
    for (size_t k = 0; k < r.samples.size(); ++k) {
      const IpoSample& s = r.samples[k];
      for (int i = 0; i < m->nq; ++i) {
        const JointLimits& l = m->limits[i];
        auto limit = [&](int check, double value, double max) {
          const double ratio = value / max;
          peaks[check].see(ratio, k, i);
          if (ratio > tol)
            c.fail(names[check], m->joint_names[i] + " t = " + num(s.t, 6) + " (motion " +
                                     std::to_string(s.motion) + "): " + num(value, 6) + " > " + num(max, 6) +
                                     " (" + num(ratio, 6) + "×)");
        };
        const double below = l.q_min - s.q[i], above = s.q[i] - l.q_max;
        peaks[5].see(std::max(below, above), k, i);
        if (std::max(below, above) > 1e-9)
          c.fail("joint position", m->joint_names[i] + " t = " + num(s.t, 6) + " (motion " +
                                       std::to_string(s.motion) + ") outside its limits by " +
                                       num(std::max(below, above), 3) + " rad");
        limit(0, std::fabs(s.qd[i]), l.qd_max);
        limit(1, std::fabs(s.qdd[i]), l.qdd_max);
        if (k == 0) continue;
        const IpoSample& p = r.samples[k - 1];
        limit(2, std::fabs(s.q[i] - p.q[i]), l.qd_max * ipo);
        limit(3, std::fabs(s.qd[i] - p.qd[i]), l.qdd_max * ipo);
        if (c2[s.motion] && c2[p.motion]) limit(4, std::fabs(s.qdd[i] - p.qdd[i]), l.qddd_max * ipo);
      }
    }
    for (int check = 0; check < 6; ++check)
      if (peaks[check].ratio > -1e299)
        stats.see(names[check], peaks[check].ratio, [&] {
          const Peak& pk = peaks[check];
          return "case " + std::to_string(c.index) + " " + m->joint_names[pk.axis] +
                 " t = " + num(r.samples[pk.k].t, 6) + " motion " + std::to_string(r.samples[pk.k].motion);
        });
  }

  // ---- everything that needs an ok plan: motion geometry, chains, Cartesian limits, stops, fly-by

  std::vector<Info> infos(Case& c) const {
    const auto& motions = c.program.motions;
    const PlanResult& r = c.r;
    const int n = static_cast<int>(r.timing.size());
    std::vector<Info> in(n);
    for (size_t k = 0; k < r.samples.size(); ++k) {
      const int j = r.samples[k].motion - 1;
      if (j < 0 || j >= n) continue;
      if (in[j].first < 0) in[j].first = static_cast<int>(k);
      in[j].last = static_cast<int>(k);
    }
    VecX q = c.program.q_start;
    Iso3 X = tcp_in_world(*m, q);
    for (int j = 0; j < n; ++j) {
      Info& f = in[j];
      const MotionSpec& s = motions[j];
      f.spec = &s;
      f.q_start = q;
      f.cart = s.type == MotionType::Lin || s.type == MotionType::Circ;
      f.joint_ori = f.cart && s.speeds.ori == OriMode::Joint;
      if (s.type == MotionType::Wait) {
        f.corner = X.translation(), f.R_end = X.linear(), f.q_end = q;
      } else if (s.type == MotionType::Ptp) {
        if (s.target.q) {
          f.q_end = *s.target.q;
        } else {
          IkRequest req;
          req.X_WT = *s.target.X_WT;
          req.seed = q;
          req.status = s.target.status;
          req.turn = s.target.turn;
          const IkResult sol = ik.solve(req);
          f.q_end = sol.solutions.empty() ? q : sol.solutions.front().q;
        }
        X = tcp_in_world(*m, f.q_end);
        f.corner = X.translation(), f.R_end = X.linear();
      } else {
        const Vec3 p0 = X.translation();
        X = *s.target.X_WT;
        f.corner = X.translation(), f.R_end = X.linear();
        f.path = s.type == MotionType::Lin ? Path::line(p0, f.corner)
                                           : Path::circle(p0, s.via.X_WT->translation(), f.corner);
        // Its end joints: the IK of the target in the configuration of its last sample, nearest to it.
        IkRequest req;
        req.X_WT = X;
        req.seed = f.last >= 0 ? r.samples[f.last].q : q;
        if (!f.joint_ori) req.status = ik.status_bits(req.seed);  // #JOINT may turn the wrist over
        const IkResult sol = ik.solve(req);
        f.q_end = sol.solutions.empty() ? req.seed : sol.solutions.front().q;
      }
      q = f.q_end;
    }
    // A look-ahead junction reports the end of one motion at the start of the next (the instant its blend
    // begins); a superposition fly-by overlaps them by at least one cycle.
    for (int j = 0; j + 1 < n; ++j)
      if (r.timing[j].flyby && std::fabs(r.timing[j].end_s - r.timing[j + 1].start_s) < 1e-9)
        in[j].chain = in[j + 1].chain = true;
    // … and an exact stop inside a chain, or at its end before a motion it does not take, says so.
    for (const RcsMessage& msg : r.messages) {
      const int j = msg.motion - 1;
      if (msg.code != RcsCode::FlybyNotPossible || j < 0 || j >= n) continue;
      const bool inside = msg.text.find("inside a look-ahead chain") != std::string::npos ||
                          msg.text.find("the path reverses") != std::string::npos;
      if (inside || msg.text.find("the look-ahead does not blend into") != std::string::npos)
        in[j].chain = true;
      if (inside && j + 1 < n) in[j + 1].chain = true;
    }
    return in;
  }

  void check_plan(Case& c, Stats& stats) const {
    const std::vector<Info> in = infos(c);
    for (const Info& f : in)
      stats.motions[std::string(to_string(f.spec->type)) + (f.chain ? " (chain)" : "")]++;
    for (const Info& f : in)
      if (f.chain &&
          ((!f.cart && f.spec->type != MotionType::Ptp) || f.joint_ori ||
           f.spec->speeds.planner != ProfileKind::Smooth || c.program.settings.lookahead_depth == 0))
        c.fail("chain", "a look-ahead junction at a motion the look-ahead does not take");
    // The messages describe the plan that runs: 107 comes from the look-ahead, 101 from a motion planned
    // whole (a one-motion chain dissolved into a superposition fly-by must not keep its chain's warnings).
    for (const RcsMessage& msg : c.r.messages) {
      const int j = msg.motion - 1;
      if (j < 0 || j >= static_cast<int>(in.size())) continue;
      if ((msg.code == RcsCode::LookaheadSlowed && !in[j].chain) ||
          (msg.code == RcsCode::PathSpeedLowered && in[j].chain))
        c.fail("messages match the plan",
               std::string(in[j].chain ? "look-ahead" : "whole-motion (superposition)") + " motion " +
                   std::to_string(j + 1) + " has: " + msg.text);
    }
    check_cartesian(c, in, stats);
    check_stops(c, in, stats);
    check_flyby(m.get(), c, in, stats);
  }

  // ---- Cartesian limits of the command TCP.
  // Path speed v_k = |J(q_k)·q̇_k| (q̇ is the sampler's central difference of the exact IK over ±1 ms, so
  // v is |ẋ| to ~1e-5 m/s; unlike the chord |x_k+1 − x_k−1|/2h it does not shrink on a tight curve). Then
  //  - path acceleration (v_k+1 − v_k−1)/2h: exactly the mean of s̈ over [t−h, t+h], so never above the
  //    largest |s̈| there — held to acc_cp, with 0.5 % + 1e-3 m/s² for the 1e-5 m/s in v;
  //  - path jerk (v_k+1 − 2v_k + v_k−1)/h²: a weighted mean of s⃛ (hat kernel, unit mass) — held to jerk_cp
  //    with 2 % + 0.05 m/s³ (the same 1e-5 m/s error over h² = 1.4e-4 s² would be 0.14 m/s³ if it did not
  //    cancel; over 10 000 cases the passing ones read at most 1.000·acc_cp and 1.011·jerk_cp);
  //  - the acceleration vector |x_k+1 − 2x_k + x_k−1|/h² (exact positions, a weighted mean of ẍ): the chain
  //    bounds the tangential s̈ ≤ acc_cp and, on blends and arcs, the normal v²κ ≤ acc_cp separately, so
  //    |ẍ| ≤ √2·acc_cp is what it promises; the ratio to acc_cp itself is recorded (docs/program-format.md
  //    says |a| stays within acc_cp: 1.31 measured in a CIRC → CIRC chain, the speed changing on the arc);
  //  - the jerk vector (5-point difference): not bounded by design (ẍ' has the terms 3v·s̈·κ and v³κ² that
  //    neither limit holds), recorded only.
  // Each motion's body keeps its own acc_cp / jerk_cp and a blend the lower of its two motions' (the chain
  // plans every piece with its own limits).
  // Where the superposition fly-by or a whole rest-to-rest motion plans (not in a chain), |ẍ| and |x⃛| are
  // recorded, not asserted (joint-space blends, with a PTP or #JOINT, left out: no Cartesian limit there):
  // a superposition blend adds two motions' accelerations (2.44 against 2 at a 90° corner), and a CIRC
  // planned whole does not bound v²/R at all.
  void check_cartesian(Case& c, const std::vector<Info>& in, Stats& stats) const {
    const PlanResult& r = c.r;
    const double h = c.program.settings.ipo_cycle;
    const size_t N = r.samples.size();
    std::vector<double> v(N);
    for (size_t k = 0; k < N; ++k) v[k] = path_speed(*m, r.samples[k]);
    auto x = [&](size_t k) -> Vec3 { return r.samples[k].X_WT.translation(); };
    auto info = [&](size_t k) -> const Info* {
      const int j = r.samples[k].motion - 1;
      return j >= 0 && j < static_cast<int>(in.size()) ? &in[j] : nullptr;
    };
    std::vector<int> blend(N, 0);             // 1: in the blend from the motion before (off its own path)
    std::vector<bool> chained(N, false);      // planned by the chain (not in a superposition blend out of it)
    std::vector<bool> joint_blend(N, false);  // in a superposition blend done in joint space
    for (size_t k = 0; k < N; ++k) {
      const Info* f = info(k);
      const int j = r.samples[k].motion - 1;
      blend[k] = f && f->cart && j >= 1 && r.timing[j - 1].flyby && f->path.distance(x(k)) > 1e-9;
      // A chain's last motion can fly by into a motion planned whole by superposition; from the blend's
      // first sample on, the next motion's q̇ is added in (at its start, the sampler's difference artefact).
      chained[k] = f && f->chain &&
                   !(j + 1 < static_cast<int>(in.size()) && r.timing[j].flyby && !in[j + 1].chain &&
                     r.samples[k].t >= r.timing[j + 1].start_s - 1e-9);
      // Inside a joint-space blend (with a PTP, a WAIT or #JOINT) the TCP has no Cartesian limit at all.
      auto posed = [&](int i) {
        return i >= 0 && i < static_cast<int>(in.size()) && in[i].cart && !in[i].joint_ori;
      };
      const double t = r.samples[k].t;
      if (j >= 1 && r.timing[j - 1].flyby && (!posed(j - 1) || !posed(j)) &&
          t <= r.timing[j - 1].end_s + 1e-9)
        joint_blend[k] = true;
      if (j >= 0 && j + 1 < static_cast<int>(in.size()) && r.timing[j].flyby &&
          (!posed(j) || !posed(j + 1)) && t >= r.timing[j + 1].start_s - 1e-9)
        joint_blend[k] = true;
    }
    static const char* const chain_names[5] = {
        "chain path acceleration / acc_cp", "chain path jerk / jerk_cp",
        "chain |acceleration vector| / (√2·acc_cp)", "chain |acceleration vector| / acc_cp (recorded)",
        "chain |jerk vector| / jerk_cp (recorded)"};
    Peak chain[5], other[3][2];  // other: ramp / smooth LIN / smooth with CIRC; |a|, |j|
    for (size_t k = 2; k + 2 < N; ++k) {
      const Info* f[5] = {info(k - 2), info(k - 1), info(k), info(k + 1), info(k + 2)};
      bool all_cart = true, all_chain = true, all_lin = true, any_ramp = false;
      for (int i = 1; i <= 3; ++i) {
        if (!f[i] || !f[i]->cart || f[i]->joint_ori) {
          all_cart = false;
          break;
        }
        all_chain = all_chain && chained[k + i - 2];
        all_lin = all_lin && f[i]->spec->type == MotionType::Lin;
        any_ramp = any_ramp || f[i]->spec->speeds.planner == ProfileKind::Ramp;
      }
      if (!all_cart) continue;
      // The stencil's limits: its motion's on one body, the lower of both inside one blend, else the larger
      // of every motion involved (each instant lies on one of their bodies or blends).
      double acc = 0, jerk = 0;
      const int b0 = blend[k - 1];
      if (f[1] == f[3] && b0 == blend[k] && b0 == blend[k + 1]) {
        const MotionSpeeds& sp = f[2]->spec->speeds;
        acc = sp.acc_cp, jerk = sp.jerk_cp;
        if (b0) {
          const MotionSpeeds& pa = in[r.samples[k].motion - 2].spec->speeds;
          acc = std::min(acc, pa.acc_cp), jerk = std::min(jerk, pa.jerk_cp);
        }
      } else {
        for (int i = 1; i <= 3; ++i) {
          const int j = r.samples[k + i - 2].motion - 1;
          for (int jj = std::max(0, j - blend[k + i - 2]); jj <= j; ++jj)
            acc = std::max(acc, in[jj].spec->speeds.acc_cp),
            jerk = std::max(jerk, in[jj].spec->speeds.jerk_cp);
        }
      }
      const double a_t = std::fabs(v[k + 1] - v[k - 1]) / (2 * h);
      const double j_t = std::fabs(v[k + 1] - 2 * v[k] + v[k - 1]) / (h * h);
      const double a_vec = (x(k + 1) - 2 * x(k) + x(k - 1)).norm() / (h * h);
      const bool five = f[0] && f[4] && f[0]->cart && f[4]->cart && !f[0]->joint_ori && !f[4]->joint_ori &&
                        chained[k - 2] == all_chain && chained[k + 2] == all_chain;
      const double j_vec =
          five ? (x(k + 2) - 2 * x(k + 1) + 2 * x(k - 1) - x(k - 2)).norm() / (2 * h * h * h) : 0.0;
      const IpoSample& s = r.samples[k];
      if (all_chain) {
        ++stats.chain_samples;
        auto limit = [&](int check, double value, double max, double rel, double abs) {
          chain[check].see(value / max, k);
          if (value > max * (1 + rel) + abs)
            c.fail(chain_names[check], "t = " + num(s.t, 6) + " (motion " + std::to_string(s.motion) +
                                           "): " + num(value, 6) + " > " + num(max, 6) + " (" +
                                           num(value / max, 6) + "×)");
        };
        limit(0, a_t, acc, 5e-3, 1e-3);
        limit(1, j_t, jerk, 0.02, 0.05);
        limit(2, a_vec, std::sqrt(2.0) * acc, 5e-3, 1e-3);
        chain[3].see(a_vec / acc, k);
        if (five) chain[4].see(j_vec / jerk, k);
      } else if (!joint_blend[k - 1] && !joint_blend[k] && !joint_blend[k + 1]) {  // measured only
        Peak* g = other[any_ramp ? 0 : all_lin ? 1 : 2];
        g[0].see(a_vec / acc, k);
        if (!any_ramp && five && !joint_blend[k - 2] && !joint_blend[k + 2]) g[1].see(j_vec / jerk, k);
      }
    }
    auto report = [&](const std::string& name, const Peak& pk) {
      if (pk.ratio < -1e299) return;
      stats.see(name, pk.ratio, [&] {
        return "case " + std::to_string(c.index) + " t = " + num(r.samples[pk.k].t, 6) + " motion " +
               std::to_string(r.samples[pk.k].motion);
      });
    };
    for (int i = 0; i < 5; ++i) report(chain_names[i], chain[i]);
    static const char* const groups[3] = {"ramp", "smooth LIN", "smooth with CIRC"};
    for (int i = 0; i < 3; ++i) {
      report(std::string("not chain, ") + groups[i] + ": |acceleration vector| / acc_cp (recorded)",
             other[i][0]);
      report(std::string("not chain, ") + groups[i] + ": |jerk vector| / jerk_cp (recorded)", other[i][1]);
    }
  }

  // ---- exact stops: at the end of every motion that does not fly by, the programmed target at rest.
  void check_stops(Case& c, const std::vector<Info>& in, Stats& stats) const {
    const PlanResult& r = c.r;
    const double ipo = c.program.settings.ipo_cycle;
    for (size_t j = 0; j < in.size(); ++j) {
      const MotionTiming& t = r.timing[j];
      if (t.flyby) continue;
      const Info& f = in[j];
      const long k = std::lround(t.end_s / ipo);
      std::string name =
          "motion " + std::to_string(j + 1) + " (" + std::string(to_string(f.spec->type)) + ")";
      if (k < 0 || k >= static_cast<long>(r.samples.size())) {
        c.fail("exact stop", name + ": its end " + num(t.end_s, 6) + " s is not a sample");
        continue;
      }
      ++stats.exact_stops;
      const IpoSample& s = r.samples[k];
      const std::string how = !f.chain                               ? " (planned whole)"
                              : j + 1 < in.size() && in[j + 1].chain ? " (inside a look-ahead chain)"
                                                                     : " (end of a look-ahead chain)";
      name += how;
      auto where = [&] { return "case " + std::to_string(c.index) + " " + name + " t = " + num(s.t, 6); };
      if (f.spec->type == MotionType::Ptp || f.spec->type == MotionType::Wait) {
        const double e = (s.q - f.q_end).cwiseAbs().maxCoeff();
        stats.see("exact stop: joints from the PTP target [rad / 1e-9]", e / 1e-9, where);
        if (e > 1e-9)
          c.fail("exact stop",
                 name + " at t = " + num(s.t, 6) + ": joints " + num(e, 3) + " rad from the target");
      } else {
        const double e = (s.X_WT.translation() - f.corner).norm();
        const double a = Eigen::AngleAxisd(s.X_WT.linear().transpose() * f.R_end).angle();
        stats.see("exact stop: position from the target [m / 1e-6]", e / 1e-6, where);
        stats.see("exact stop: orientation from the target [rad / 1e-6]", a / 1e-6, where);
        if (e > 1e-6 || a > 1e-6)
          c.fail("exact stop", name + " at t = " + num(s.t, 6) + ": " + num(e, 3) + " m and " + num(a, 3) +
                                   " rad from the target (sample labelled motion " +
                                   std::to_string(s.motion) + ")");
      }
      // At rest. A PTP (sampled from its profile) and a WAIT: q̇ = 0 exactly. A LIN/CIRC's q̇ is the
      // sampler's central difference over ±h (h = 1 ms) of a pose that holds still after the end, so it
      // reads the last millisecond of the stop: s(T − τ) = s_end − j·τ³/6 (smooth) or − a·τ²/2 (ramp),
      // τ ≤ h, gives a TCP speed up to jerk_cp·h²/12 (2.5e-6 m/s at 30 m/s³) or acc_cp·h/4 (7.5e-4 m/s at
      // 3 m/s²), and the same for the orientation; inside a chain the next motion's first millisecond adds
      // its own. That is the bound (5 % over); anything above is motion.
      const double qd = s.qd.cwiseAbs().maxCoeff(), qdd = s.qdd.cwiseAbs().maxCoeff();
      stats.see("exact stop: |q̈| at rest [rad/s², recorded]", qdd, where);
      if (!f.cart) {
        stats.see("exact stop: PTP/WAIT |q̇| at rest [rad/s / 1e-12]", qd / 1e-12, where);
        if (qd > 1e-12)
          c.fail("exact stop at rest", name + " at t = " + num(s.t, 6) + ": |q̇| = " + num(qd, 3) + " rad/s");
      } else {
        const MotionSpeeds& sp = f.spec->speeds;
        const double hd = CartesianSampler::kDifferenceStep;
        const bool smooth = sp.planner == ProfileKind::Smooth;
        double v_max = smooth ? sp.jerk_cp * hd * hd / 12 : sp.acc_cp * hd / 4;
        double w_max = smooth ? sp.jerk_ori * hd * hd / 12 : sp.acc_ori * hd / 4;
        if (f.chain && j + 1 < in.size() && in[j + 1].chain) {  // inside a chain the difference also reads
          const MotionSpeeds& nx = in[j + 1].spec->speeds;      // the first millisecond of the next motion
          v_max += nx.jerk_cp * hd * hd / 12, w_max += nx.jerk_ori * hd * hd / 12;
        }
        v_max = 1.05 * v_max + 1e-12, w_max = 1.05 * w_max + 1e-12;
        const Mat6X J = geometric_jacobian(*m, s.q);
        const double v = (J.topRows<3>() * s.qd).norm();
        const double w = f.joint_ori ? 0.0 : (J.bottomRows<3>() * s.qd).norm();  // #JOINT: the wrist's own
        stats.see("exact stop: LIN/CIRC TCP speed at rest / its difference bound",
                  std::max(v / v_max, w / w_max), where);
        if (v > v_max || w > w_max)
          c.fail("exact stop at rest", name + " at t = " + num(s.t, 6) + ": TCP " + num(v, 3) + " m/s, " +
                                           num(w, 3) + " rad/s (differences allow " + num(v_max, 3) + ", " +
                                           num(w_max, 3) + "), |q̇| = " + num(qd, 3) +
                                           " rad/s, |q̈| = " + num(qdd, 3));
      }
      if (j + 1 < in.size() && r.timing[j + 1].start_s < t.end_s - 1e-9)
        c.fail("exact stop", name + ": the next motion starts at " + num(r.timing[j + 1].start_s, 6) +
                                 " s, before it stops");
    }
  }
};

}  // namespace rds::test::random_chains
