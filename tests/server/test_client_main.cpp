// rds_test_client: a client process for the tests that must kill one. Connects on a domain, opens
// `sessions` sessions on `server`, prints their ids on one line, then waits to be killed (at most 120 s).
// Usage: rds_test_client DOMAIN SERVER SESSIONS
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "client_cpp/client/client.hpp"

int main(int argc, char** argv) {
  if (argc != 4) return 2;
  auto c = rds::client::Client::connect({std::atoi(argv[1]), 10});
  if (!c.ok() || !c.value()->wait_for_server(argv[2], 20)) return 1;
  std::vector<std::unique_ptr<rds::client::RemoteSession>> open;
  for (int k = 0; k < std::atoi(argv[3]); ++k) {
    rds::client::Client::Open o;
    o.model_name = "puma560";
    o.options.dynamics = rds::DynamicsBackend::None;
    auto [r, s] = c.value()->open(argv[2], o);
    if (!s) return 1;
    std::printf("%llu ", static_cast<unsigned long long>(s->id()));
    open.push_back(std::move(s));
  }
  std::printf("\n");
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::seconds(120));
  return 0;
}
