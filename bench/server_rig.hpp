#pragma once
// What the benchmarks of bench_server share (bench_server.cpp: round trip, setup; bench_hosting.cpp:
// hosting): the durations, the child processes (rds-server, ddsperf), the domain, and one client of the
// server.
#include <sys/types.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "client_cpp/client/client.hpp"
#include "sim/rcs/motion_spec.hpp"
#include "sim/session/session.hpp"

namespace rds::bench {

using Clock = std::chrono::steady_clock;
inline const char* const kServerId = "bench";

double seconds_since(Clock::time_point t0);

// --hosting_s= / RDS_BENCH_HOSTING_S, --rtt_s= / RDS_BENCH_RTT_S, --ddsperf_s= / RDS_BENCH_DDSPERF_S [s]
struct Durations {
  double hosting_s = 60, rtt_s = 10, ddsperf_s = 10;
};
extern Durations durations;
// The flags (removed from argv before Google Benchmark sees them), else the environment.
void read_durations(int& argc, char** argv);

// Loopback only, many participants per domain, a 2 s lease (as tests/server/server_fixture.hpp).
extern const char* const kLoopbackConfig;

// fork + exec with everything built before the fork (this process has DDS threads: the child may only exec);
// `out_fd` ≥ 0 becomes the child's stdout.
pid_t spawn(std::vector<std::string> args, int out_fd = -1);
// SIGTERM, then SIGKILL after `grace_s`: the exit status (-1: killed).
int stop_child(pid_t pid, double grace_s = 5);
// CPU time of a process [s] (utime + stime).
double cpu_seconds(pid_t pid);
// The distribution of single timings [µs]: percentiles as counters <prefix>p50_us, p99_us (no prefix: also
// p999_us, max_us, samples).
void record_percentiles(benchmark::State& state, std::vector<double> us, const std::string& prefix = "");

// Everything the benchmarks share: the domain, the model and program, the server and one client.
struct Rig {
  int domain = -1, lock_fd = -1;
  RobotModelPtr model;
  Program program;  // puma_corner.json, once
  pid_t server = -1;
  std::unique_ptr<client::Client> client;
  std::string failure;  // why the server could not be reached ("": fine)
};
extern Rig rig;

// A domain no test or other benchmark process holds (the lock files of tests/server/server_fixture.hpp).
bool claim_domain();
// The server on first use (false, and the benchmark skipped with the reason, if it cannot be reached).
bool server_up(benchmark::State& state);
SessionOptions session_options(DynamicsBackend dynamics, double substep_max);

// bench_hosting.cpp
void register_hosting_benchmarks();

}  // namespace rds::bench
