// rds-server: hosts virtual robot controllers over DDS (docs/server.md). SIGTERM / SIGINT stop it within a
// second: no new calls, queued ones answered "server shutting down", sessions terminated, exit 0.
#include <malloc.h>
#include <pthread.h>
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "server/server.hpp"

#ifndef RDS_MODELS_DIR
#define RDS_MODELS_DIR "models"
#endif

namespace {

int serve(rds::server::ServerConfig config) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("rds-server"));  // the log on stderr, as a service's
  spdlog::set_level(spdlog::level::from_str(config.log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  // The signals go to one thread that waits for them; every other thread (DDS's, the workers) has them
  // blocked, so nothing runs in a signal handler.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  auto created = rds::server::Server::create(config);
  if (!created) {
    std::fprintf(stderr, "rds-server: %s\n", created.error().c_str());
    return 1;
  }
  rds::server::Server& server = *created.value();
  std::thread waiter([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    spdlog::info("rds-server {}: {} received, shutting down", server.id(),
                 sig == SIGTERM ? "SIGTERM" : "SIGINT");
    server.stop();
  });
  server.run();
  if (waiter.joinable()) {
    pthread_kill(waiter.native_handle(), SIGTERM);  // stopped another way: release the waiter
    waiter.join();
  }
  return 0;
}

// The source tree's models (a build), else <prefix>/share/rds/models beside an installed bin/rds-server.
std::string default_models_dir(const char* argv0) {
  std::error_code ec;
  if (std::filesystem::is_directory(RDS_MODELS_DIR, ec)) return RDS_MODELS_DIR;
  const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe", ec);
  const std::filesystem::path installed =
      (ec ? std::filesystem::path(argv0) : exe).parent_path().parent_path() / "share" / "rds" / "models";
  return installed.string();
}

}  // namespace

int main(int argc, char** argv) {
  // One malloc arena (unless MALLOC_ARENA_MAX says otherwise). The workers free what Cyclone's threads
  // allocated and the other way round; with an arena per thread each kept its own high-water mark and the
  // resident set crept up under a steady load (+5 % over 640 000 calls), with one it stays flat (+1.3 %) at
  // the same throughput (docs/reliability.md "Load").
  if (!std::getenv("MALLOC_ARENA_MAX")) mallopt(M_ARENA_MAX, 1);
  rds::server::ServerConfig config;
  config.models_dir = default_models_dir(argv[0]);
  std::string config_file;
  CLI::App app{"rds-server: virtual robot controllers (RRS services) over Cyclone DDS; docs/server.md"};
  app.add_option("--config", config_file, "JSON file with any of the options below (flags given win)");
  auto* domain = app.add_option("--domain", config.domain_id, "DDS domain id, 0..232 (default 0)");
  auto* id =
      app.add_option("--server-id", config.server_id, "the name clients address (default <host>-<pid>)");
  auto* capacity = app.add_option("--capacity", config.capacity, "sessions hosted at once (default 64)");
  auto* threads = app.add_option("--threads", config.threads, "worker threads (default 0: one per core)");
  auto* models = app.add_option(
      "--models", config.models_dir,
      "directory of the model files INITIALIZE opens by name (default " + config.models_dir + ")");
  auto* pace =
      app.add_option("--pace", config.pace,
                     "streaming pace when a client asks for the server's: 1 real time (default), 0 as "
                     "fast as possible, k: k times real time");
  auto* reclaim = app.add_option("--reclaim", config.reclaim_s,
                                 "a client silent this long loses its sessions [s] (default 60)");
  auto* load_log = app.add_option("--load-log", config.load_log_s,
                                  "period of the load line in the log [s] (default 10, 0: none)");
  auto* level = app.add_option("--log-level", config.log_level, "trace, debug, info (default), warn, error");
  auto* hints = app.add_option("--address-hints", config.address_hints, "text announced to clients as it is");
  auto* data = app.add_option("--data", config.data_dir,
                              "the job queue's data directory (jobs.sqlite; docs/jobs.md); default: no job "
                              "queue");
  auto* job_workers =
      app.add_option("--job-workers", config.job_workers, "job worker threads (default 1; 0: none run here)");
  auto* job_lease =
      app.add_option("--job-lease", config.job_lease_s, "a running job's lease [s] (default 30)");
  auto* job_yield = app.add_option(
      "--job-yield-load", config.job_yield_load,
      "job workers start no condition while the sessions' workers are busier than this (default 0.5)");
  auto* secure =
      app.add_option("--secure", config.secure,
                     "DDS Security: the server identity's file (docs/security.md; scripts/make-pki.sh "
                     "writes one); default: none");
  app.footer(
      "DDS: CYCLONEDDS_URI configures Cyclone (interfaces, peers); e.g. loopback only:\n"
      "  CYCLONEDDS_URI='<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces></General>'");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!config_file.empty()) {  // the file first, then the flags given on top
    rds::server::ServerConfig flags = config;
    auto read = rds::server::read_config_file(config_file, config);
    if (!read) {
      std::fprintf(stderr, "rds-server: --config: %s\n", read.error().c_str());
      return 2;
    }
    config = read.value();
    if (domain->count()) config.domain_id = flags.domain_id;
    if (id->count()) config.server_id = flags.server_id;
    if (capacity->count()) config.capacity = flags.capacity;
    if (threads->count()) config.threads = flags.threads;
    if (models->count()) config.models_dir = flags.models_dir;
    if (pace->count()) config.pace = flags.pace;
    if (reclaim->count()) config.reclaim_s = flags.reclaim_s;
    if (load_log->count()) config.load_log_s = flags.load_log_s;
    if (level->count()) config.log_level = flags.log_level;
    if (hints->count()) config.address_hints = flags.address_hints;
    if (data->count()) config.data_dir = flags.data_dir;
    if (job_workers->count()) config.job_workers = flags.job_workers;
    if (job_lease->count()) config.job_lease_s = flags.job_lease_s;
    if (job_yield->count()) config.job_yield_load = flags.job_yield_load;
    if (secure->count()) config.secure = flags.secure;
  }
  if (const std::string bad = rds::server::check_config(config); !bad.empty()) {
    std::fprintf(stderr, "rds-server: %s\n", bad.c_str());
    return 2;
  }
  if (!config.secure.empty())
    if (auto security = rds::wire::read_security_file(config.secure); !security) {
      std::fprintf(stderr, "rds-server: --secure: %s\n", security.error().c_str());
      return 2;
    }
  std::error_code ec;
  if (!std::filesystem::is_directory(config.models_dir, ec)) {
    std::fprintf(stderr, "rds-server: --models: %s is not a directory\n", config.models_dir.c_str());
    return 2;
  }
  return serve(config);
}
