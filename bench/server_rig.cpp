#include "bench/server_rig.hpp"
#include "tests/fixtures/build_paths.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

#if !defined(RDS_SERVER)
#error "RDS_SERVER must be defined (bench/CMakeLists.txt)"
#endif

namespace rds::bench {

// Loopback only, many participants per domain, a 2 s lease (as tests/server/server_fixture.hpp).
extern const char* const kLoopbackConfig;
const char* const kLoopbackConfig =
    "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces><AllowMulticast>false</AllowMulticast>"
    "</General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>60"
    "</MaxAutoParticipantIndex><LeaseDuration>2s</LeaseDuration></Discovery>"
    "<Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>";

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Durations durations;

// fork + exec with everything built before the fork (this process has DDS threads: the child may only exec);
// `out_fd` ≥ 0 becomes the child's stdout.
pid_t spawn(std::vector<std::string> args, int out_fd) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (out_fd >= 0) dup2(out_fd, STDOUT_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// SIGTERM, then SIGKILL after `grace_s`: the exit status (-1: killed).
int stop_child(pid_t pid, double grace_s) {
  if (pid <= 0) return -1;
  kill(pid, SIGTERM);
  for (const auto t0 = Clock::now(); seconds_since(t0) < grace_s;) {
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

// CPU time of a process [s]: utime + stime, fields 14 and 15 of /proc/<pid>/stat (in clock ticks).
double cpu_seconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  const std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const size_t close = all.rfind(')');  // the command name may hold spaces
  double utime = 0, stime = 0;
  if (close == std::string::npos ||
      std::sscanf(all.c_str() + close + 1, " %*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %lf %lf", &utime,
                  &stime) != 2)
    return NAN;
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// The distribution of single timings [µs]: percentiles as counters <prefix>p50_us, p99_us, p999_us, max_us.
void record_percentiles(benchmark::State& state, std::vector<double> us, const std::string& prefix) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  auto at = [&](double f) { return us[static_cast<size_t>(f * static_cast<double>(us.size() - 1))]; };
  state.counters[prefix + "p50_us"] = at(0.5);
  state.counters[prefix + "p99_us"] = at(0.99);
  if (prefix.empty()) {
    state.counters["p999_us"] = at(0.999);
    state.counters["max_us"] = us.back();
    state.counters["samples"] = static_cast<double>(us.size());
  }
}

Rig rig;

// A domain no test or other benchmark process holds (the lock files of tests/server/server_fixture.hpp),
// trying 200 first.
bool claim_domain() {
  for (int attempt = 0; attempt < 130; ++attempt) {
    const int d = 100 + (100 + attempt) % 130;
    const std::string path = "/tmp/rds-test-domain-" + std::to_string(d) + ".lock";
    const int fd = open(path.c_str(), O_CREAT | O_RDWR, 0600);
    if (fd >= 0 && lockf(fd, F_TLOCK, 0) == 0) {
      rig.domain = d, rig.lock_fd = fd;
      return true;
    }
    if (fd >= 0) close(fd);
  }
  return false;
}

// The server on first use: --capacity 5000 for the kinematic-only sweep, one worker per core.
bool server_up(benchmark::State& state) {
  if (!rig.client && rig.failure.empty()) {
    rig.server = spawn({RDS_SERVER, "--domain", std::to_string(rig.domain), "--server-id", kServerId,
                        "--models", rds::test::source_dir() + "/models", "--log-level", "warn", "--load-log",
                        "0", "--capacity", "5000"});
    auto c = client::Client::connect({rig.domain, 60.0});
    if (!c.ok())
      rig.failure = c.error();
    else if (!c.value()->wait_for_server(kServerId, 30))
      rig.failure = "rds-server was not discovered within 30 s";
    else
      rig.client = std::move(c).value();
  }
  if (!rig.failure.empty()) state.SkipWithError(rig.failure.c_str());
  return rig.client != nullptr;
}

SessionOptions session_options(DynamicsBackend dynamics, double substep_max) {
  SessionOptions o;
  o.dynamics = dynamics;
  o.substep_max = substep_max;
  return o;
}

void read_durations(int& argc, char** argv) {
  auto env = [](const char* name, double& into) {
    if (const char* v = std::getenv(name); v && *v) into = std::atof(v);
  };
  env("RDS_BENCH_HOSTING_S", durations.hosting_s);
  env("RDS_BENCH_RTT_S", durations.rtt_s);
  env("RDS_BENCH_DDSPERF_S", durations.ddsperf_s);
  int kept = 1;
  for (int k = 1; k < argc; ++k) {
    double* into = nullptr;
    const char* v = nullptr;
    for (auto [flag, field] : {std::pair{"--hosting_s=", &durations.hosting_s},
                               {"--rtt_s=", &durations.rtt_s},
                               {"--ddsperf_s=", &durations.ddsperf_s}})
      if (std::strncmp(argv[k], flag, std::strlen(flag)) == 0) into = field, v = argv[k] + std::strlen(flag);
    if (into)
      *into = std::atof(v);
    else
      argv[kept++] = argv[k];
  }
  argc = kept;
}

}  // namespace rds::bench
