#pragma once
// A test spec's whole grid — every test under every condition, each with its cycles — on N threads in this
// process (the job queue schedules the same work). One failed run (the interpolator refuses a speed, a
// simulation diverges) is recorded with its cause and the others go on.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>

#include "jobs/iso_run.hpp"

namespace rds::iso {

struct Task {
  size_t index = 0;  // into the results' "runs"
  const TestPath* path = nullptr;
  const Cube* cube = nullptr;
  Condition condition;
};

// Called once per task as it ends (from a worker thread, one at a time): its cycles (empty when it failed)
// and its entry in "runs".
using TaskDone = std::function<void(const Task&, const std::vector<CycleRun>&, const nlohmann::json&)>;
// Called after each task: tasks done of total, simulated seconds so far (from one thread at a time).
using Progress = std::function<void(size_t done, size_t total, double simulated_s)>;

// A spec's grid laid out: the cube, the test paths and a task per test and condition, in the order of "runs".
// Tasks point into the plan: it stays where make_plan put it.
struct Plan {
  Cube cube;
  std::vector<TestPath> paths;
  std::vector<Task> tasks;
  nlohmann::json header;  // results.json before its runs: format, spec, model, cube, tests
  Plan() = default;
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;
};
// The cube from the spec; an error when it cannot be placed.
Expected<std::unique_ptr<Plan>> make_plan(const Spec& spec);

// One task's cycles (cleared when one fails) and its entry in "runs"; `simulated` gains their simulated
// time. `stop` set: the run ends at its next IPO step as a failure ("stopped").
nlohmann::json run_task(const Spec& spec, const Task& t, std::vector<CycleRun>& cycles, double& simulated,
                        const std::atomic<bool>* stop = nullptr);

struct Batch {
  nlohmann::json results;  // "rds-iso9283-results/1" (docs/iso9283.md)
  size_t failed = 0;       // runs with an "error"
};
// results.json: the plan's header, the runs in order, the totals.
Batch assemble(const Plan& plan, std::vector<nlohmann::json> runs, double wall_s, double simulated_s,
               int jobs);
Expected<Batch> run_spec(const Spec& spec, int jobs, const TaskDone& done = {},
                         const Progress& progress = {});

// "3_composite_v100_l100_smooth_exact_ode": the stem of a run's files (traces/, programs/), in run order.
std::string run_stem(const Task& t);
// The first cycle's IPO steps as the CSV trace (sim/session/run_trace.hpp).
std::string trace_csv(const Spec& spec, const CycleRun& cycle);
// A run's files by their path under an output folder: programs/<stem>.json and traces/<stem>.csv (what
// `rds iso9283 --out` writes and a job stores; docs/iso9283.md).
std::vector<std::pair<std::string, std::string>> run_files(const Spec& spec, const Task& t,
                                                           const CycleRun& first_cycle);

// The results' description of the geometry (also `rds iso9283 plan`'s output).
nlohmann::json cube_json(const Cube& cube);
nlohmann::json path_json(const TestPath& path);

}  // namespace rds::iso
