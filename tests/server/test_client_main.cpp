// rds_test_client: a client process for the tests that must kill one. Connects on a domain, opens
// `sessions` sessions on `server`, prints their ids on one line, then waits to be killed (at most 120 s).
// With "busy": it keeps calling meanwhile — GET_NEXT_STEP on every session, four calls in flight per session
// — so a kill lands in the middle of calls, with requests queued at the server and replies on their way.
// Usage: rds_test_client DOMAIN SERVER SESSIONS [busy]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <future>
#include <thread>

#include "client_cpp/client/client.hpp"

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) return 2;
  const bool busy = argc == 5 && std::strcmp(argv[4], "busy") == 0;
  auto c = rds::client::Client::connect({std::atoi(argv[1]), 10, {}});
  if (!c.ok() || !c.value()->wait_for_server(argv[2], 20)) return 1;
  std::vector<std::unique_ptr<rds::client::RemoteSession>> open;
  for (int k = 0; k < std::atoi(argv[3]); ++k) {
    rds::client::Client::Open o;
    o.model_name = "puma560";
    o.options.dynamics = busy ? rds::DynamicsBackend::Ode : rds::DynamicsBackend::None;
    auto [r, s] = c.value()->open(argv[2], o);
    if (!s) return 1;
    if (busy && s->set_initial_position(rds::VecX::Constant(6, 0.1)).status != rds::RrsStatus::Ok) return 1;
    std::printf("%llu ", static_cast<unsigned long long>(s->id()));
    open.push_back(std::move(s));
  }
  std::printf("\n");
  std::fflush(stdout);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  if (!busy) std::this_thread::sleep_until(until);
  std::deque<std::future<rds::client::Reply>> in_flight;
  while (busy && std::chrono::steady_clock::now() < until) {
    for (auto& s : open) in_flight.push_back(s->get_next_step_async());
    while (in_flight.size() > 4 * open.size()) {
      in_flight.front().wait();
      in_flight.pop_front();
    }
  }
  return 0;
}
