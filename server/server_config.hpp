#pragma once
// What rds-server is told at start (docs/server.md "Options"): by flags, and by an optional JSON config file
// with the same names (a flag given wins over the file).
#include <string>

#include "sim/core/expected.hpp"

namespace rds::server {

struct ServerConfig {
  int domain_id = 0;               // DDS domain [0, 232]; CYCLONEDDS_URI configures the rest
  std::string server_id;           // the name clients address ("": <host>-<pid>)
  int capacity = 64;               // sessions hosted at once, [1, 100000]
  int threads = 0;                 // worker threads (0: one per core)
  std::string models_dir;          // the models INITIALIZE opens by name ("": <install>/share/rds/models)
  double pace = 1.0;               // streaming pace when a START_STREAM asks for the server's (< 0)
  double reclaim_s = 60;           // a client silent this long loses its sessions [s], (0, 1e6]
  double load_log_s = 10;          // period of the load line in the log [s] (0: none)
  std::string log_level = "info";  // trace, debug, info, warn, error
  std::string address_hints;       // announced as they are (e.g. "lo 127.0.0.1")
  std::string data_dir;            // the job queue's store (docs/jobs.md); "": no job queue
  int job_workers = 1;             // job worker threads, [0, 256] (0: the queue takes jobs, none run here)
  double job_lease_s = 30;         // a job's lease, renewed every third of it [s], [1, 3600]
  double job_yield_load = 0.5;     // job workers start no condition while the sessions' load is above, (0, 1]
  std::string secure;              // DDS Security: the identity's file (idl/security.hpp); "": none
};

// A streaming pace: 0 (as fast as possible) or [kPaceMin, kPaceMax] × real time. (Below kPaceMin a step's
// due time would not fit the clock: the wire fuzzer sent 1e-320.)
inline constexpr double kPaceMin = 1e-3, kPaceMax = 1000;
inline bool valid_pace(double pace) {
  return pace == 0 || (pace >= kPaceMin && pace <= kPaceMax);
}

// The config file's values over `base`: "<file>: <pointer>: <what>" for an unknown key or a bad value.
Expected<ServerConfig> read_config_file(const std::string& path, ServerConfig base);
// The values in their ranges; "" or "<option>: <what>".
std::string check_config(const ServerConfig& c);

}  // namespace rds::server
