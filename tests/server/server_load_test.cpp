// Many clients at once: 16 clients, each with its own DDS participant and thread, drive 4 sessions each
// (one on ODE, three kinematic-only) through a program, interleaved; every session's steps must equal the
// same program run in this process. Sessions never see each other's work.
#include <gtest/gtest.h>

#include <thread>

#include "sim/model/load_model.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/server/server_fixture.hpp"

namespace rds {
namespace {

struct Reference {
  std::vector<StepOutput> steps;
  double cycle_time = 0;
};

Reference local_run(const RobotModelPtr& m, const Program& p, DynamicsBackend d) {
  SessionOptions o;
  o.dynamics = d;
  o.planner = p.settings;
  auto s = Session::initialize(m, o);
  auto run = ProgramRunner::start(*s.value(), p, RunSetup{});
  Reference e;
  StepOutput out;
  while (run.value().next(out)) e.steps.push_back(out);
  e.cycle_time = run.value().result().cycle_time_s;
  return e;
}

using LoadTest = test::ServerTest;

TEST_F(LoadTest, SixteenClientsWithFourSessionsEachAllGetTheirOwnRun) {
  const RobotModelPtr m = load_model_file(std::string(RDS_SOURCE_DIR) + "/models/puma560.json").value();
  Program p = load_program(std::string(RDS_SOURCE_DIR) + "/models/programs/puma_corner.json", *m).value();
  p.motions.resize(3);  // PTP, LIN, LIN with fly-by: a short program with every kind of step
  const Reference want[2] = {local_run(m, p, DynamicsBackend::None), local_run(m, p, DynamicsBackend::Ode)};
  constexpr int kClients = 16, kSessions = 4;
  std::vector<std::string> failures(kClients);
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] {
      auto client = client::Client::connect({domain_.domain(), 30});
      if (!client.ok() || !client.value()->wait_for_server(server_->id(), 30)) {
        failures[c] = "no connection";
        return;
      }
      std::vector<std::unique_ptr<client::RemoteSession>> sessions;
      std::vector<ProgramRunner> runners;
      std::vector<std::vector<StepOutput>> got(kSessions);
      for (int k = 0; k < kSessions; ++k) {
        client::Client::Open o;
        o.model_name = "puma560";
        o.options.dynamics = k == 0 ? DynamicsBackend::Ode : DynamicsBackend::None;
        o.options.planner = p.settings;
        auto [r, s] = client.value()->open(server_->id(), o);
        if (!s) {
          failures[c] = "open: " + r.text;
          return;
        }
        auto run = ProgramRunner::start(std::make_unique<client::RemotePort>(*s), *m, p.settings.ipo_cycle, p,
                                        RunSetup{});
        if (!run.ok()) {
          failures[c] = run.error();
          return;
        }
        sessions.push_back(std::move(s));
        runners.push_back(std::move(run).value());
      }
      // Round robin over the four: one step of each in turn.
      for (bool more = true; more;) {
        more = false;
        for (int k = 0; k < kSessions; ++k) {
          StepOutput o;
          if (runners[k].next(o)) {
            got[k].push_back(o);
            more = true;
          }
        }
      }
      for (int k = 0; k < kSessions; ++k) {
        const Reference& e = want[k == 0 ? 1 : 0];
        const RunResult& r = runners[k].result();
        if (!r.ok) failures[c] += " session " + std::to_string(k) + " failed: " + r.stopped;
        if (r.cycle_time_s != e.cycle_time) failures[c] += " session " + std::to_string(k) + ": cycle time";
        if (got[k].size() != e.steps.size()) {
          failures[c] += " session " + std::to_string(k) + ": " + std::to_string(got[k].size()) + " steps";
          continue;
        }
        for (size_t j = 0; j < e.steps.size(); ++j)
          if (got[k][j].q_act != e.steps[j].q_act || got[k][j].elapsed_s != e.steps[j].elapsed_s) {
            failures[c] += " session " + std::to_string(k) + ": step " + std::to_string(j) + " differs";
            break;
          }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int c = 0; c < kClients; ++c) EXPECT_TRUE(failures[c].empty()) << "client " << c << ":" << failures[c];
  EXPECT_EQ(client_->list_sessions(server_->id()).sessions.size(), 0u);  // all closed by their clients
  EXPECT_EQ(server_->stop(), 0) << "the server exits cleanly after the load";
}

}  // namespace
}  // namespace rds
