#pragma once
// Drives a session through a robot program the way an OLP front-end does — SET_INITIAL_POSITION, then
// SET_NEXT_TARGET whenever GET_NEXT_STEP says "need more data" or "final step", FINISH_PROGRAM after the
// last motion — and watches the robot settle on the last target. `rds simulate`, rds-server's streaming mode
// and the job workers all run a program through this one loop.
#include <optional>
#include <string>
#include <vector>

#include "sim/core/field_problem.hpp"
#include "sim/session/session.hpp"

namespace rds {

// What a run varies beyond the program and the session's options.
struct RunSetup {
  std::optional<ProfileKind> planner;           // every motion's planner (none: each motion's own)
  PointAccuracy accuracy = PointAccuracy::Ipo;  // SELECT_POINT_ACCURACY before the first target
  double payload_kg = 0;                        // a point mass at the TCP (0: none), [0.001, 1e4] kg
  double settle_s = 0.5;     // simulated time watched after the last target is reached, [0, 60] s
  double max_time_s = 3600;  // budget: the run stops with an error past this much simulated time, (0, 1e6] s
};
// The setup's values in their ranges; the problem names the field ("payload_kg", "settle_s", "max_time_s").
Problem check_run_setup(const RunSetup& setup);

struct RunResult {
  bool ok = false;          // every motion executed and the settling watched
  double cycle_time_s = 0;  // [s] when the last target was reached (0 when the run failed before)
  double simulated_s = 0;   // [s] simulated time at the last step
  // Why the run stopped early, when it was not a session's failure (a budget): "" otherwise. A session's
  // failure is the last error among `messages` (its code and motion, as the session queued it).
  std::string stopped;
  RrsStatus status = RrsStatus::Ok;  // the failing service's status (Ok when ok)
  std::vector<RcsMessage> messages;  // everything the session queued, in order
};

class ProgramRunner {
 public:
  // Prepares an initialized session — the planner override, payload, point accuracy, the initial position —
  // and sends the first target. An error names the setup field or the service that refused.
  static Expected<ProgramRunner> start(Session& session, Program program, const RunSetup& setup);

  // One IPO cycle: true with the step in `out`; false when the run is over (finished or failed; result()).
  bool next(StepOutput& out);
  const RunResult& result() const { return result_; }
  // Progress: the motions sent so far, of how many; the simulated time.
  size_t motions_sent() const { return next_motion_; }
  size_t motion_count() const { return program_.motions.size(); }
  double elapsed_s() const { return last_elapsed_; }

 private:
  ProgramRunner(Session& session, Program program, const RunSetup& setup);
  bool send();  // the next target, or FINISH_PROGRAM after the last (false then)
  bool stop(RrsStatus status, const std::string& why = {});
  Session* session_;
  Program program_;
  RunSetup setup_;
  long settle_steps_ = 0, settled_ = 0;
  size_t next_motion_ = 0;
  bool done_ = false, finished_ = false, over_ = false;
  double last_elapsed_ = 0;
  RunResult result_;
};

}  // namespace rds
