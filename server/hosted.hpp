#pragma once
// One session as the server holds it: the session itself (touched only on its strand), its owner, and the
// figures other threads read (mode, steps, missed cycles) as atomics.
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "idl/dds_raii.hpp"
#include "server/worker_pool.hpp"
#include "sim/session/program_runner.hpp"

namespace rds::server {

// The writers of replies, state streams and job progress in one DDS partition (Server::outlet).
struct Outlet {
  dds::Entity publisher, reply, state, job;
};

enum class Mode : int { OnDemand = 0, Streaming = 1, Failed = 2, StreamDone = 3 };

struct Hosted {
  uint64_t id = 0;
  uint32_t slot = 0;  // its instance of the state topic (Server::take_slot)
  dds::Guid owner;
  std::string identity;      // the owner's authenticated identity (with security; "" without)
  Outlet* outlet = nullptr;  // where its state samples go: its owner's (never null once open)
  std::shared_ptr<Strand> strand = std::make_shared<Strand>();
  std::string robot;  // written once when the session opens, under the server's sessions_mutex_
  std::atomic<int> mode{static_cast<int>(Mode::OnDemand)};
  std::atomic<double> elapsed_s{0};
  std::atomic<uint64_t> steps{0}, missed{0};
  std::atomic<bool> closed{false};  // terminated or reclaimed: queued tasks do nothing
  // On the strand only:
  std::unique_ptr<Session> session;
  std::string broken;  // why a call threw: the session takes no more calls
  std::optional<ProgramRunner> runner;
  StepOutput out;         // streaming: the step, kept to reuse its storage
  double pace = 0;        // streaming: IPO cycles per ipo_cycle of wall time (0: as fast as possible)
  Clock::time_point due;  // streaming, paced: when the next step is due
  uint64_t state_seq = 0;
  uint64_t stream_messages = 0;  // streaming: the session's messages_queued() when it started
};

}  // namespace rds::server
