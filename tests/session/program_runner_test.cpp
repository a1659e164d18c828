// The program runner (sim/session/program_runner.hpp): the loop `rds simulate`, rds-server's streaming mode
// and the job workers share. A kinematic-only run must reproduce the interpolator's plan exactly (same
// samples, cycle time = the plan's duration); failures keep their status and message code; budgets stop it.
#include <gtest/gtest.h>

#include "sim/rcs/program_json.hpp"
#include "sim/session/program_runner.hpp"
#include "sim/session/run_trace.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/session/session_fixture.hpp"

namespace rds {
namespace {

using test::SessionTest;

class RunnerTest : public SessionTest {
 protected:
  // The program run to its end on a session; the result.
  static RunResult run_out(Session& s, const Program& p) {
    auto started = ProgramRunner::start(s, p, RunSetup{});
    EXPECT_TRUE(started.ok()) << started.error();
    StepOutput o;
    while (started.ok() && started.value().next(o)) {
    }
    return started.ok() ? started.value().result() : RunResult{};
  }
  Program corner() const {
    auto p = load_program(rds::test::source_dir() + "/models/programs/puma_corner.json", *m);
    EXPECT_TRUE(p.ok()) << p.error();
    return *p;
  }
  std::unique_ptr<Session> session(DynamicsBackend dynamics, const Program& p, double fe_max = 0) {
    SessionOptions o;
    o.dynamics = dynamics;
    o.planner = p.settings;
    o.following_error_max = fe_max;
    auto s = Session::initialize(m, o);
    EXPECT_TRUE(s.ok()) << s.error();
    return std::move(s).value();
  }
};

TEST_F(RunnerTest, KinematicOnlyRunIsThePlanSampleForSample) {
  const Program p = corner();
  const PlanResult plan = plan_program(m, p);
  ASSERT_TRUE(plan.ok);
  auto s = session(DynamicsBackend::None, p);
  RunSetup setup;
  setup.settle_s = 0.12;  // ten cycles watched after the end
  auto started = ProgramRunner::start(*s, p, setup);
  ASSERT_TRUE(started.ok()) << started.error();
  ProgramRunner& r = started.value();
  RunTrace trace(m->nq);
  StepOutput o;
  size_t k = 0;
  while (r.next(o)) {
    trace.add(o);
    if (k + 1 < plan.samples.size()) {  // (the plan's first sample is the start, at t = 0)
      EXPECT_NEAR(o.elapsed_s, plan.samples[k + 1].t, 1e-12) << k;
      EXPECT_EQ(o.q_cmd, plan.samples[k + 1].q) << k;  // the same numbers, not just close
    }
    ++k;
  }
  const RunResult& result = r.result();
  EXPECT_TRUE(result.ok);
  EXPECT_EQ(result.status, RrsStatus::Ok);
  EXPECT_TRUE(result.stopped.empty());
  EXPECT_EQ(r.motions_sent(), p.motions.size());
  EXPECT_NEAR(result.cycle_time_s, plan.duration(), 1e-12);
  EXPECT_EQ(k, plan.samples.size() - 1 + 10);  // then settle_s = 10 cycles watched after the final step
  EXPECT_NEAR(result.simulated_s, plan.duration() + 0.12, 1e-9);
  // Actual = command without dynamics: no deviation, no following error anywhere.
  EXPECT_EQ(trace.max_tcp_deviation(), 0.0);
  EXPECT_EQ(trace.max_following_error().maxCoeff(), 0.0);
  const std::vector<double> d = trace.path_deviation();
  EXPECT_EQ(*std::max_element(d.begin(), d.end()), 0.0);
}

TEST_F(RunnerTest, SetupValuesAreCheckedByField) {
  for (const auto& [setup, field] : std::vector<std::pair<RunSetup, std::string>>{
           {{std::nullopt, PointAccuracy::Ipo, -1, 0.5, 3600}, "payload_kg"},
           {{std::nullopt, PointAccuracy::Ipo, 0, std::nan(""), 3600}, "settle_s"},
           {{std::nullopt, PointAccuracy::Ipo, 0, 0.5, 0}, "max_time_s"},
           {{std::nullopt, static_cast<PointAccuracy>(9), 0, 0.5, 3600}, "accuracy"},
           {{std::nullopt, PointAccuracy::Ipo, 0, 0.5, 3600, Payload{-2, Vec3::Zero(), Mat3::Zero()}},
            "load"},
           {{std::nullopt, PointAccuracy::Ipo, 1, 0.5, 3600, Payload{2, Vec3::Zero(), Mat3::Zero()}}, "load"},
       }) {
    const Problem bad = check_run_setup(setup);
    ASSERT_TRUE(bad) << field;
    EXPECT_EQ(bad->field, field);
    const Program p = corner();
    auto s = session(DynamicsBackend::None, p);
    auto started = ProgramRunner::start(*s, p, setup);
    ASSERT_FALSE(started.ok());
    EXPECT_EQ(started.error().rfind(field + ": ", 0), 0u) << started.error();
  }
}

TEST_F(RunnerTest, TheSimulatedTimeBudgetStopsTheRun) {
  const Program p = corner();
  auto s = session(DynamicsBackend::None, p);
  RunSetup setup;
  setup.max_time_s = 1.0;
  auto started = ProgramRunner::start(*s, p, setup);
  ASSERT_TRUE(started.ok());
  StepOutput o;
  long steps = 0;
  while (started.value().next(o)) ++steps;
  const RunResult& r = started.value().result();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, RrsStatus::Ok);  // no service failed: the budget stopped it
  EXPECT_NE(r.stopped.find("budget of 1 s simulated time (max_time_s)"), std::string::npos) << r.stopped;
  EXPECT_EQ(steps, std::lround(1.0 / p.settings.ipo_cycle) + 1);  // the first step past 1 s, then stop
  EXPECT_FALSE(started.value().next(o));                          // and it stays over
}

TEST_F(RunnerTest, ARefusedMotionEndsTheRunWithItsCodeAndMotion) {
  Program p = corner();
  p.motions[2].target.X_WT->translation() = Vec3(3, 0, 0.3);  // 3 m away: beyond the Puma's reach
  auto s = session(DynamicsBackend::None, p);
  const RunResult r = run_out(*s, p);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, RrsStatus::MotionRefused);
  ASSERT_FALSE(r.messages.empty());
  EXPECT_EQ(r.messages.back().code, RcsCode::TargetOutOfReach);
  EXPECT_EQ(r.messages.back().motion, 3);
  EXPECT_EQ(r.cycle_time_s, 0.0);
}

TEST_F(RunnerTest, ASimulationFailureKeepsItsCause) {
  // A following-error limit far below the lag of a fast PTP: the arm "fails" with code 211, not a generic
  // error, and the session reports SimulationFailed.
  const Program p = corner();
  auto s = session(DynamicsBackend::Ode, p, 1e-4);
  const RunResult r = run_out(*s, p);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, RrsStatus::SimulationFailed);
  ASSERT_FALSE(r.messages.empty());
  EXPECT_EQ(r.messages.back().code, RcsCode::FollowingErrorExceeded);
  EXPECT_EQ(r.messages.back().severity, Severity::Error);
  EXPECT_NE(r.messages.back().text.find("following error"), std::string::npos) << r.messages.back().text;
  EXPECT_GT(r.messages.back().motion, 0);
}

TEST(SimulationFailureCode, EachCauseHasItsCode) {
  EXPECT_EQ(simulation_failure_code(Status::FollowingError), RcsCode::FollowingErrorExceeded);
  EXPECT_EQ(simulation_failure_code(Status::NonFinite), RcsCode::StateNonFinite);
  EXPECT_EQ(simulation_failure_code(Status::Diverged), RcsCode::StateRunaway);
  EXPECT_EQ(simulation_failure_code(Status::SolverFailed), RcsCode::SolverFailed);
  EXPECT_EQ(simulation_failure_code(Status::InvalidInput), RcsCode::StateOutOfRange);
  EXPECT_EQ(static_cast<int>(RcsCode::FollowingErrorExceeded), 211);  // stable numbers
  EXPECT_EQ(static_cast<int>(RcsCode::StateOutOfRange), 215);
}

TEST(EnumNames, EveryNameParsesBackToItsValue) {
  for (const auto& e : kDynamicsBackendNames) EXPECT_EQ(parse_dynamics_backend(e.name), e.value);
  for (const auto& e : kRrsStatusNames) EXPECT_EQ(to_string(e.value), e.name);
  for (const auto& e : kPointAccuracyNames) EXPECT_EQ(value_in(kPointAccuracyNames, e.name), e.value);
  EXPECT_EQ(parse_dynamics_backend("mujoco"), std::nullopt);
  EXPECT_EQ(to_string(static_cast<RrsStatus>(99)), "?");
  EXPECT_EQ(choices_in(kDynamicsBackendNames), "\"ode\", \"reference\" or \"none\"");
  EXPECT_EQ(to_string(RrsStatus::SimulationFailed), "simulation failed");
}

}  // namespace
}  // namespace rds
