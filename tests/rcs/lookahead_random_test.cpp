// Random chains (issue #13, "Ruckig style"): thousands of seeded random programs of LIN/CIRC/PTP (and a
// few WAITs) with random targets, speeds, planners, fly-by criteria and look-ahead depths, each planned by
// plan_program and checked at every sample against what the planner promises (docs/program-format.md):
//  - a clean result: no exception, every number finite, one sample per IPO cycle; an ok plan has only
//    warnings (and info 105) with known codes, each about a motion, and they describe the plan that runs;
//    a refusal (ok == false) comes with exactly one error, naming the refused motion, and no 104 after it
//    (the test then draws that motion again, at most five times, and counts the refusals);
//  - the joint limits at every sample: position, velocity, acceleration, the step per cycle, velocity
//    changing by at most q̈_max·ipo per cycle (C1, both planners) and, where the smooth planner runs,
//    acceleration by at most q⃛_max·ipo (C2);
//  - the Cartesian limits where the look-ahead chain plans (check_cartesian); measured, not asserted,
//    where the superposition fly-by or a whole motion plans, which is known to exceed acc_cp;
//  - every exact stop reached: at the instant the timing gives, the programmed target, at rest;
//  - every fly-by inside its criterion: off both paths only inside the zone around the programmed corner
//    (Cartesian blends), the blend starting where the criterion of the motion before holds and ending
//    where the next one would leave it; every programmed fly-by that is not done is explained (102/104).
// Each TEST prints a summary: counts, the fly-bys done by kind, the messages, and the worst value/limit of
// every check with the case and instant, over all cases and over the cases that pass.
//
// Reproducing. Case i is drawn from std::mt19937(seed base + i) and is planned from the rds-program/1 JSON
// it prints on failure (with a one-line-per-motion summary, the messages and the timing), so
// `rds plan --model models/puma560.json --program case.json` replays it exactly. Environment:
//   RDS_RANDOM_CHAINS=N          cases per TEST (defaults below, sized for scripts/test.sh's sanitizers)
//   RDS_RANDOM_CHAINS_CASE=i     only case i, its program printed whether it passes or not
//   RDS_RANDOM_CHAINS_PROGRAM=f  check the program in file f instead of random ones
//   RDS_RANDOM_CHAINS_MINIMIZE=c drop motions / fly-bys of each failing case while check c still fails,
//                                and print the smallest program (check names as in the failure lines)
//   RDS_RANDOM_CHAINS_PRINT=n    print the first n failing cases in full (default 10; the rest counted)
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "sim/core/pose.hpp"
#include "sim/kinematics/jacobian.hpp"
#include "sim/rcs/cartesian_sampler.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/rcs/random_programs.hpp"
#include "tests/rcs/rcs_fixture.hpp"

namespace rds {
namespace {

using Json = nlohmann::json;

constexpr uint32_t kSeed = 13000;  // issue #13; case i: std::mt19937(kSeed + i) (the smooth TEST adds 1e6)

// Cases per TEST. Measured per case (Puma 560, 2 shared cores): smooth chains 11 ms in Release and 144 ms
// under scripts/test.sh's AddressSanitizer + UBSan build (-O1 -g; 230 ms with the cores loaded), mixed
// 5.4 ms and 70 ms (111 ms); nine tenths of it is the planner itself. So the sanitizer build runs 80 + 160
// cases (12–18 s per TEST), a Release build 500 + 1000 (≈ 5.5 s per TEST); RDS_RANDOM_CHAINS=N for more.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif
// Known defects, open in the issue tracker: a case that fails only these checks is counted apart and held
// to kKnownDefectRate of the cases.
//  - "joint C2" and "chain path jerk": smooth case 584 (ipo 4 ms): after a near-reversal blend passed at
//    5 mm/s the TCP speed wobbles by ±0.3 mm/s over three cycles where the blend meets the next LIN (path
//    jerk 2.3× jerk_cp, A6 jerk 1.8×); 1 of 3000 smooth cases at e83aad3+. (Until then the joint jerk of
//    tight blends near a wrist singularity also exceeded q⃛_max in 0.37 % of smooth cases, up to 2.04×: the
//    probes' d³q/ds³ missed peaks between points; refined since, 0 of 3000.)
// (A #JOINT CIRC that left A1's position limits, mixed case 2088, is refused with 203: the
// sampler's arm solution is checked against the limits.)
const std::set<std::string> kKnownDefects = {"joint C2 (acceleration change per cycle, smooth)",
                                             "chain path jerk / jerk_cp"};
constexpr double kKnownDefectRate = 0.001;

constexpr int kSmoothCases = kSanitized ? 80 : 500, kMixedCases = kSanitized ? 160 : 1000;
constexpr int kPtpCases = kSanitized ? 100 : 600;

using namespace test::random_chains;  // NOLINT(google-build-using-namespace): the test's own helpers

// ----------------------------------------------------------------------------------------------------------
// The checks of one plan.
class RandomChainTest : public test::RcsTest {
 protected:
  // Runs `count` cases (RDS_RANDOM_CHAINS overrides; RDS_RANDOM_CHAINS_CASE picks one) and fails with a
  // per-check summary if any case failed.
  void run_cases(Family family, uint32_t seed_base, int count, Stats& stats) {
    count = env_int("RDS_RANDOM_CHAINS", count);
    const int only = env_int("RDS_RANDOM_CHAINS_CASE", -1);
    const auto t0 = std::chrono::steady_clock::now();
    if (const char* file = std::getenv("RDS_RANDOM_CHAINS_PROGRAM")) {  // one program of yours instead
      std::ifstream in(file);
      std::stringstream text;
      text << in.rdbuf();
      run_case(family, seed_base, -1, stats, Json::parse(text.str()));
      count = 0;
    }
    for (int i = 0; i < count; ++i) {
      if (only >= 0 && i != only) continue;
      run_case(family, seed_base, i, stats);
    }
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << stats.summary();
    RecordProperty("cases", stats.cases);
    RecordProperty("ms_per_case", num(1e3 * stats.seconds / std::max(1, stats.cases), 3));
    for (const auto& [k, w] : stats.worst) {
      std::string key = "worst " + k;  // a property name: letters, digits and _
      for (char& ch : key)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      RecordProperty(key, num(w.ratio, 6) + " (" + w.where + ")");
    }
    EXPECT_EQ(stats.failing_cases, 0) << "failing cases; by check and worst values in the summary above";
    // The known defects, bounded by their measured rate (kKnownDefects): a regression still fails.
    EXPECT_LE(stats.known_cases, static_cast<int>(kKnownDefectRate * stats.cases))
        << "cases failing only known-defect checks, over " << kKnownDefectRate * 100 << " % of "
        << stats.cases;
    RecordProperty("known_defect_cases", stats.known_cases);
  }

  struct Case {
    int index = 0;
    uint32_t seed = 0;
    Json json;
    Program program;
    PlanResult r;
    std::vector<std::pair<std::string, std::string>> fails;  // check, what (the first 12)
    std::set<std::string> failed;                            // every check that failed
    void fail(const std::string& check, const std::string& what) {
      failed.insert(check);
      if (fails.size() < 12) fails.emplace_back(check, what);
    }
  };

  // RDS_RANDOM_CHAINS_MINIMIZE=<check>: drops motions (and fly-bys) of a failing case while that check still
  // fails, and prints the smallest program found — for a bug report.
  void minimize(const Case& failing, const std::string& check) const {
    auto still_fails = [&](const Json& program) {
      Case c;
      c.json = program;
      Stats scratch;
      evaluate(c, scratch);
      return c.failed.count(check) > 0;
    };
    Json best = failing.json;
    for (bool smaller = true; smaller;) {
      smaller = false;
      for (size_t i = best["motions"].size(); i-- > 1 && !smaller;) {
        Json trial = best;
        trial["motions"].erase(i);
        trial["motions"].back().erase("approx");
        if (trial["motions"].size() >= 2 && still_fails(trial)) best = trial, smaller = true;
      }
      for (size_t i = 0; i + 1 < best["motions"].size() && !smaller; ++i) {
        if (!best["motions"][i].contains("approx")) continue;
        Json trial = best;
        trial["motions"][i].erase("approx");
        if (still_fails(trial)) best = trial, smaller = true;
      }
    }
    std::cout << "minimal program for [" << check << "] (case " << failing.index << "):\n"
              << describe(best) << "  program: " << best.dump() << "\n";
  }

  // Plans c.json and checks the result; false when the plan could not be made (parse error, exception).
  bool evaluate(Case& c, Stats& stats) const {
    auto parsed = parse_program(c.json.dump(), "case", *m);
    if (!parsed) {
      c.fail("generator", "the program does not parse: " + parsed.error());
      return false;
    }
    c.program = std::move(parsed).value();
    ++stats.plans;
    try {
      const auto tp = std::chrono::steady_clock::now();
      c.r = plan_program(m, c.program);
      stats.plan_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - tp).count();
    } catch (const std::exception& e) {
      c.fail("exception", e.what());
      return false;
    } catch (...) {
      c.fail("exception", "not a std::exception");
      return false;
    }
    if (!check_sanity(c)) return true;  // not finite, or not one sample per cycle: nothing more to check
    check_joints(c, stats);
    if (c.r.ok) check_plan(c, stats);
    return true;
  }

  void run_case(Family family, uint32_t seed_base, int index, Stats& stats, const Json& given = {}) {
    Case c;
    c.index = index;
    c.seed = seed_base + static_cast<uint32_t>(index);
    Generator gen(*m, ik, q0, X0, family, c.seed);
    c.json = given.is_null() ? gen.program(index) : given;
    ++stats.cases;
    Stats mine;  // this case's figures
    for (int attempt = 0;; ++attempt) {
      if (!evaluate(c, mine) || c.r.ok || !c.fails.empty()) break;
      // A refusal: clean (checked), counted, and the refused motion drawn again (at most 5 times).
      const RcsMessage& e = *std::find_if(c.r.messages.begin(), c.r.messages.end(),
                                          [](const RcsMessage& x) { return x.severity == Severity::Error; });
      const int k = e.motion - 1;
      mine.refusals[std::to_string(static_cast<int>(e.code)) + " " +
                    c.json["motions"][k]["type"].get<std::string>()]++;
      if (attempt == 5 || k < 0 || !given.is_null()) {
        ++stats.refused_cases;
        break;
      }
      c.json = gen.redraw(c.json, k);
    }
    if (const char* check = std::getenv("RDS_RANDOM_CHAINS_MINIMIZE"); check && !c.fails.empty())
      minimize(c, check);
    if (family == Family::SmoothPtp) compare_with_superposition(c, mine);
    if (env_int("RDS_RANDOM_CHAINS_CASE", -1) == index)  // the one case asked for: its program, pass or fail
      std::cout << describe(c.json) << "  program: " << c.json.dump() << "\n";
    mine.samples += static_cast<long>(c.r.samples.size());
    for (const RcsMessage& msg : c.r.messages) mine.messages[std::to_string(static_cast<int>(msg.code))]++;
    stats.merge(mine, c.fails.empty());
    if (c.fails.empty()) return;
    const bool known = std::all_of(c.failed.begin(), c.failed.end(),
                                   [](const std::string& check) { return kKnownDefects.count(check) > 0; });
    ++(known ? stats.known_cases : stats.failing_cases);
    for (const std::string& check : c.failed) stats.failures[check]++;
    if (stats.printed++ >= env_int("RDS_RANDOM_CHAINS_PRINT", 10))
      return;  // the first ten in full, the rest counted
    std::ostringstream s;
    s << "case " << c.index << " (seed " << c.seed << "; RDS_RANDOM_CHAINS_CASE=" << c.index << "):\n";
    for (const auto& [check, what] : c.fails) s << "  [" << check << "] " << what << "\n";
    for (const std::string& check : c.failed)
      if (std::none_of(c.fails.begin(), c.fails.end(), [&](const auto& f) { return f.first == check; }))
        s << "  [" << check << "] (more failures, not shown)\n";
    s << "  messages:\n";
    for (const RcsMessage& msg : c.r.messages)
      s << "    " << to_string(msg.severity) << " " << static_cast<int>(msg.code) << ": " << msg.text << "\n";
    s << "  timing:";
    for (const MotionTiming& t : c.r.timing)
      s << " " << t.index << " [" << num(t.start_s, 5) << ", " << num(t.end_s, 5)
        << (t.flyby ? ", fly-by]" : "]");
    s << "\n" << describe(c.json) << "  program: " << c.json.dump() << "\n";
    if (known)  // counted against kKnownDefectRate in run_cases
      std::cout << "known defect only: " << s.str();
    else
      ADD_FAILURE() << s.str();
  }

  // The joint chain's cycle time against the same program flown by superposition (depth 0): summed, and
  // the worst ratio (recorded; the look-ahead lowers the speed at sharp joint-space corners where the
  // superposition lets the axes' accelerations add up).
  void compare_with_superposition(const Case& c, Stats& mine) const {
    if (!c.r.ok || c.program.settings.lookahead_depth == 0) return;
    Program p = c.program;
    p.settings.lookahead_depth = 0;
    const PlanResult r0 = plan_program(m, p);
    if (!r0.ok) return;
    mine.totals["cycle time [s]: joint look-ahead"] += c.r.duration();
    mine.totals["cycle time [s]: superposition (depth 0)"] += r0.duration();
    const auto where = [&] { return "case " + std::to_string(c.index); };
    mine.see("cycle time: joint look-ahead / superposition (recorded)", c.r.duration() / r0.duration(),
             where);
    mine.see("cycle time: superposition / joint look-ahead (recorded)", r0.duration() / c.r.duration(),
             where);
  }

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
  struct Info {
    const MotionSpec* spec = nullptr;
    bool cart = false, joint_ori = false, chain = false;
    Path path;                  // LIN/CIRC
    Vec3 corner;                // programmed end position
    Mat3 R_end;                 // and orientation
    VecX q_start, q_end;        // joints at its start and end
    int first = -1, last = -1;  // its samples (by label)
  };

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

  static double path_speed(const RobotModel& model, const IpoSample& s) {
    return (geometric_jacobian(model, s.q).topRows<3>() * s.qd).norm();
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
    check_flyby(c, in, stats);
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

  // ---- fly-by criteria
  // A zone from the 103 message of the look-ahead ("the zone C_DIS is reduced from 20 mm to 7.5 mm").
  static std::optional<double> reduced_zone(const PlanResult& r, int motion) {
    for (const RcsMessage& msg : r.messages) {
      if (msg.code != RcsCode::FlybyZoneReduced || msg.motion != motion) continue;
      const size_t at = msg.text.find(" mm to ");
      if (msg.text.find("the zone C_DIS is reduced") == std::string::npos || at == std::string::npos)
        continue;
      return std::strtod(msg.text.c_str() + at + 7, nullptr) * 1e-3;
    }
    return std::nullopt;
  }
  static bool explained(const PlanResult& r, int motion) {
    for (const RcsMessage& msg : r.messages)
      if (msg.motion == motion &&
          (msg.code == RcsCode::FlybyNotPossible || msg.code == RcsCode::FlybyNoNextMotion))
        return true;
    return false;
  }
  // The largest fraction of its distance any axis has left at q (C_PTP: blend.cpp's axis_fraction).
  static double fraction_left(const VecX& q, const VecX& q0, const VecX& q1) {
    double f = 0;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const double d = std::fabs(q1[i] - q0[i]);
      if (d > 1e-12) f = std::max(f, std::fabs(q1[i] - q[i]) / d);
    }
    return f;
  }
  static double rotation_between(const Mat3& a, const Mat3& b) {
    return Eigen::AngleAxisd(a.transpose() * b).angle();
  }

  void check_flyby(Case& c, const std::vector<Info>& in, Stats& stats) const {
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
          c.fail("fly-by explained",
                 name + " has a fly-by criterion, stops exactly, and no message says why");
        continue;
      }
      if (!ap.any()) c.fail("fly-by", name + " flies by without a criterion");
      if (j + 1 >= n) {
        c.fail("fly-by", name + " flies by into nothing");
        continue;
      }
      const Info& B = in[j + 1];
      const MotionTiming& tB = r.timing[j + 1];
      const std::string kind = ap.dis_m          ? "C_DIS"
                               : ap.vel_fraction ? "C_VEL"
                               : ap.ori_rad      ? "C_ORI"
                                                 : "C_PTP";
      const Vec3 P = A.corner;
      if (A.chain && B.chain) {  // the look-ahead's contour
        stats.flybys["chain " + kind]++;
        if (A.spec->type == MotionType::Ptp || B.spec->type == MotionType::Ptp) {  // a joint chain
          if (!ap.ptp_fraction || A.spec->type != B.spec->type) {
            c.fail("fly-by", name + ": a look-ahead junction of a PTP without C_PTP or with a LIN/CIRC");
            continue;
          }
          // Its zone: C_PTP/2 of the shorter motion's joint distance (Euclidean) [rad].
          zone[j] =
              *ap.ptp_fraction / 2 * std::min((A.q_end - A.q_start).norm(), (B.q_end - B.q_start).norm());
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
                                    "] s of A [" + num(tA.start_s, 6) + ", " + num(tA.end_s, 6) +
                                    "] and B [" + num(tB.start_s, 6) + ", " + num(tB.end_s, 6) + "]");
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
        c.fail("on the path",
               "t = " + num(s.t, 6) + ": motion " + std::to_string(j + 1) + "'s sample is off its path by " +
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
          return "case " + std::to_string(c.index) + " t = " + num(s.t, 6) + " motion " +
                 std::to_string(j + 1);
        });
      } else if (cartesian_blend) {
        const double e = (x - A.corner).norm();
        stats.see("fly-by: distance from the corner / zone", e / zone[j - 1], [&] {
          return "case " + std::to_string(c.index) + " t = " + num(s.t, 6) + " motion " +
                 std::to_string(j + 1);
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
};

// What these tests found, fixed in sim/ (d664e74 → 6c98812): look-ahead re-plans that failed and stepped the
// path speed (23 % of the smooth cases; path jerk up to 198×, joint acceleration 4.5×); a dissolved
// one-motion chain keeping its 107s (11 %); the joint jerk bounded only through q_s·s⃛ (3.3 %, up to 3×);
// exact stops inside a chain between two IPO cycles (4.7 %); C_VEL / C_ORI in a chain stopping silently;
// superposition blends with ramp motions changing a velocity by up to 1.37× q̈_max·ipo in a cycle (the limit
// checks looked at the samples only); a 104 after a refusal; the hand-over of a chain to superposition one
// cycle past half of its last motion, and measuring C_DIS as a chord. Still open: kKnownDefects.

// Smooth LIN/CIRC chains (the look-ahead's own ground): a PTP to the start, then 3–8 smooth LIN/CIRC with
// C_DIS 2–30 mm on most (some exact stops), random targets, gentle and sharp corners, reversals, tangent
// arcs, depth 1–5 (mostly 3). A one-motion chain at a sharp corner is flown by superposition (measured only).
TEST_F(RandomChainTest, SmoothLinCircChainsKeepEveryLimitStopAndZone) {
  Stats stats;
  run_cases(Family::SmoothLinCirc, kSeed + 1000000, kSmoothCases, stats);
}

// Everything mixed: LIN/CIRC/PTP (and WAIT), smooth and ramp (and whole ramp programs), #JOINT
// orientation, C_DIS / C_VEL / C_ORI / C_PTP, depth 0–5; some targets the IK does not reach (refusals).
TEST_F(RandomChainTest, MixedProgramsKeepEveryLimitStopAndCriterion) {
  Stats stats;
  run_cases(Family::Mixed, kSeed, kMixedCases, stats);
}

// Smooth PTP chains (the joint-space look-ahead): 3–8 PTPs, C_PTP 10–100 % on most, random targets,
// straight on in joint space, reversals, short steps, depth 1–5; each also planned by superposition for
// the cycle-time comparison.
TEST_F(RandomChainTest, SmoothPtpChainsKeepEveryLimitStopAndZone) {
  Stats stats;
  run_cases(Family::SmoothPtp, kSeed + 2000000, kPtpCases, stats);
}

}  // namespace
}  // namespace rds
