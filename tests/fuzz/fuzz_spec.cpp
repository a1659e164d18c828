// Harness: an ISO 9283 test spec as JOB_SUBMIT checks it on a server (docs/iso9283.md, docs/jobs.md): parsed
// with its model given as a document or as a name of the shipped models, then laid out (the cube, the test
// paths, a task per test and condition). An accepted spec must give a finite cube inside the robot's reach,
// finite test paths and a results header that serialises; a refusal is one line naming the spec.
#include <cstdint>

#include "jobs/job_runner.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rds;
  auto checked = jobs::check_spec(std::string(fuzz::text_of(data, size)), "fuzz_spec.json",
                                  rds::test::source_dir() + "/models");
  if (!checked) {
    fuzz::check_refusal(checked.error(), "fuzz_spec.json");
    return 0;
  }
  const iso::Plan& plan = *checked.value().plan;
  fuzz::check_finite(plan.cube.centre, "the cube's centre");
  if (!(plan.cube.side > 0) || !std::isfinite(plan.cube.side)) fuzz::finding("a cube side not > 0");
  for (const iso::TestPath& p : plan.paths) {
    fuzz::check_finite(p.start, "a test path's start");
    fuzz::check_finite(p.length(), "a test path's length");
  }
  if (plan.tasks.empty()) fuzz::finding("an accepted spec without a task");
  (void)plan.header.dump();  // throws (a finding) on text that is not UTF-8
  fuzz::note("accepted");
  return 0;
}
