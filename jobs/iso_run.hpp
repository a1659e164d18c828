#pragma once
// Runs ISO 9283 tests in this process: one test under one condition, cycle by cycle (each a fresh session
// with the spec's seeded variation), traced at the position-loop rate; then the characteristics of the test
// per section, corner, stop and pose (iso_metrics.hpp) as JSON (docs/iso9283.md, "results.json").
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jobs/fine_trace.hpp"
#include "jobs/iso_spec.hpp"
#include "sim/session/program_runner.hpp"

namespace rds::iso {

struct CycleRun {
  FineTrace trace;
  std::vector<StepOutput> steps;  // every IPO step of the first cycle (the CSV trace); empty for the others
  RunResult result;
  std::string program;  // the program run, as JSON text
};

// The motion parameters of a condition: the rated speed × the condition's fraction, its planner and fly-by.
MotionParams condition_params(const Spec& spec, const Condition& c);

// Cycle k (0-based) of `path` under `c`; an error when the session refuses or the run fails (the message
// names the test, the condition and the cause, with its RCS code).
// `stop` set: it ends at its next IPO step with an error saying so.
Expected<CycleRun> run_cycle(const Spec& spec, const Cube& cube, const TestPath& path, const Condition& c,
                             int cycle, const std::atomic<bool>* stop = nullptr);

// The test's characteristics over its cycles.
nlohmann::json evaluate(const Spec& spec, const TestPath& path, const Condition& c,
                        const std::vector<CycleRun>& cycles);

}  // namespace rds::iso
