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
#include "tests/rcs/random_chain_checks.hpp"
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
// to kKnownDefectRate of the cases. None at present (3000 + 3000 + 3000 cases pass at e83aad3+). Fixed:
//  - "joint C2": the joint jerk of tight blends near a wrist singularity exceeded q⃛_max in 0.37 % of smooth
//    cases (up to 2.04×): the probes' d³q/ds³ missed peaks between points, and their ±0.05 mm differences
//    reached out of blends shorter than a millimetre. Refined intervals, piece ends and a difference step
//    scaled to the piece since.
//  - "chain path jerk": 2.4× jerk_cp after a 170° blend of 0.8 mm (smooth case 584): the contour's
//    arc-length table (128 intervals) was too coarse where |dx/dσ| falls to cos(φ/2); 512 since.
// (A #JOINT CIRC that left A1's position limits, mixed case 2088, is refused with 203: the
// sampler's arm solution is checked against the limits.)
const std::set<std::string> kKnownDefects = {};
constexpr double kKnownDefectRate = 0.0;

constexpr int kSmoothCases = kSanitized ? 80 : 500, kMixedCases = kSanitized ? 160 : 1000;
constexpr int kPtpCases = kSanitized ? 100 : 600;

using namespace test::random_chains;  // NOLINT(google-build-using-namespace): the test's own helpers

// ----------------------------------------------------------------------------------------------------------
// The cases: drawn, planned, checked (random_chain_checks.hpp), counted.
class RandomChainTest : public RandomChainChecks {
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
};

// What these tests found, fixed in sim/ (d664e74 → 6c98812): look-ahead re-plans that failed and stepped the
// path speed (23 % of the smooth cases; path jerk up to 198×, joint acceleration 4.5×); a dissolved
// one-motion chain keeping its 107s (11 %); the joint jerk bounded only through q_s·s⃛ (3.3 %, up to 3×);
// exact stops inside a chain between two IPO cycles (4.7 %); C_VEL / C_ORI in a chain stopping silently;
// superposition blends with ramp motions changing a velocity by up to 1.37× q̈_max·ipo in a cycle (the limit
// checks looked at the samples only); a 104 after a refusal; the hand-over of a chain to superposition one
// cycle past half of its last motion, and measuring C_DIS as a chord; then (to 62947c0+) joint jerk missed by
// the probes and a contour's coarse arc-length table (kKnownDefects), and motions shorter than an IPO cycle
// in a chain left without timing (SmoothPtp case 2923).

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
