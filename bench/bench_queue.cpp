// The job queue (issue #15): the shipped Puma 560 spec's default grid (24 runs) submitted to a real
// rds-server with 2 job workers, timed from the submission until results.json and report.html are back on the
// client, beside its peer in the same run: `rds iso9283 --spec S --out D --jobs 2`, the same grid in one
// process with the same outputs written. Target: the queue ≤ 1.05 × the in-process run. And the store alone:
// empty jobs claimed, given their one result and finished, per second (target ≥ 500/s).
//
// The server runs on DDS domain $RDS_BENCH_DOMAIN (default 199), loopback only; it is stopped by its pid.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "client_cpp/client/job_queue.hpp"
#include "jobs/iso_spec.hpp"
#include "tests/fixtures/build_paths.hpp"

namespace {

const char* kLoopback =
    "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces><AllowMulticast>false</AllowMulticast>"
    "</General><Discovery><ParticipantIndex>auto</ParticipantIndex><LeaseDuration>2s</LeaseDuration>"
    "</Discovery><Tracing><Verbosity>severe</Verbosity></Tracing>";
const std::string kSpec = rds::test::source_dir() + "/models/iso9283/puma560.json";

int domain() {
  const char* d = std::getenv("RDS_BENCH_DOMAIN");
  return d ? std::atoi(d) : 199;
}

std::string scratch(const std::string& name) {
  const std::string d = "/tmp/rds_bench_queue_" + name + "_" + std::to_string(getpid());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// (stdout to /dev/null: the benchmark's table is this process's)
pid_t spawn(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (const int null = open("/dev/null", O_WRONLY); null >= 0) dup2(null, STDOUT_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

void BM_inprocess_rds_iso9283_jobs2(benchmark::State& state) {
  const std::string out = scratch("cli");
  for (auto _ : state) {
    if (wait_for(spawn({RDS_CLI, "iso9283", "--spec", kSpec, "--out", out, "--jobs", "2"})) != 0)
      return state.SkipWithError("rds iso9283 failed");
  }
  state.counters["runs"] = 24;
}
BENCHMARK(BM_inprocess_rds_iso9283_jobs2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_queue_rds_server_2_workers(benchmark::State& state) {
  setenv("CYCLONEDDS_URI", kLoopback, 1);
  const std::string data = scratch("data");
  const pid_t server =
      spawn({RDS_SERVER, "--domain", std::to_string(domain()), "--server-id", "bench-queue", "--data", data,
             "--job-workers", "2", "--log-level", "warn", "--models", rds::test::source_dir() + "/models"});
  auto c = rds::client::Client::connect({domain(), 30});
  if (!c || !(*c)->wait_for_server("bench-queue", 20)) {
    kill(server, SIGKILL), wait_for(server);
    return state.SkipWithError("no server");
  }
  rds::client::JobQueue q(**c, "bench-queue", "bench");
  const std::string text = rds::iso::self_contained_spec(kSpec).value();
  double results_bytes = 0;
  for (auto _ : state) {
    const rds::client::Reply r = q.submit(text, "puma560.json");
    if (r.status != rds::RrsStatus::Ok) {
      state.SkipWithError(r.text.c_str());
      break;
    }
    const int64_t id = r.jobs.front().id;
    auto watch = q.watch();
    for (rds::jobs::JobState s = r.jobs.front().state;
         s == rds::jobs::JobState::Queued || s == rds::jobs::JobState::Running;) {
      if (auto sample = watch->next(1); sample && sample->id == id)
        s = sample->state;
      else
        s = q.status(id).jobs.front().state;  // (a sample missed)
    }
    for (const char* f : {"results.json", "report.html"}) {
      auto got = q.read(id, f);
      if (!got) {
        state.SkipWithError(got.error().c_str());
        break;
      }
      results_bytes += static_cast<double>(got->size());
    }
  }
  state.counters["runs"] = 24;
  state.counters["fetched_MB"] = results_bytes / 1e6;
  kill(server, SIGTERM);
  wait_for(server);
}
BENCHMARK(BM_queue_rds_server_2_workers)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// The store alone: one iteration is one empty job claimed, given its one (empty) result and finished, each
// its own transaction in WAL mode (synchronous NORMAL), as a worker does.
void BM_store_claim_result_finish(benchmark::State& state) {
  const std::string dir = scratch("store");
  auto store = rds::jobs::open_sqlite_store(dir).value();
  constexpr int kBatch = 1000;
  int queued = 0;
  for (auto _ : state) {
    if (queued == 0) {
      state.PauseTiming();
      for (int k = 0; k < kBatch; ++k) store->submit("bench", "empty", "{}", 0, 1);
      queued = kBatch;
      state.ResumeTiming();
    }
    auto claim = store->claim("w", 60);
    if (!claim || !*claim) return state.SkipWithError("no job to claim");
    const int64_t id = (*claim)->job.id;
    if (!*store->put_result(id, "w", 0, "{}") || !*store->finish(id, "w", ""))
      return state.SkipWithError("a store write failed");
    --queued;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_store_claim_result_finish)->Unit(benchmark::kMicrosecond)->MinTime(2);

}  // namespace

BENCHMARK_MAIN();
