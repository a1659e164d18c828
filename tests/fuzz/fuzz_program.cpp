// Harness: a robot program as a file brings it (docs/program-format.md), parsed for the Puma 560 and for the
// KR 16, then planned whole as `rds plan` plans it. A plan's samples must be finite and in time order, each
// motion's timing in order; a refusal (of the file or of a motion) must be one line naming its origin.
#include <cstdint>

#include "sim/model/load_model.hpp"
#include "sim/rcs/interpolator.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace rds::fuzz {
namespace {

RobotModelPtr shipped(const char* file) {
  auto m = load_model_file(rds::test::source_dir() + "/models/" + file);
  if (!m) finding("cannot load the shipped model: " + m.error());
  return m.value();
}

void check_plan(const RobotModelPtr& model, const Program& program) {
  const PlanResult r = plan_program(model, program);
  note(std::string(r.ok ? "planned: " : "plan stopped: ") + std::to_string(r.samples.size()) + " samples");
  double t = -1;
  for (const IpoSample& s : r.samples) {
    check_finite(s.q, "a planned q");
    check_finite(s.qd, "a planned q̇");
    check_finite(s.X_WT, "a planned TCP pose");
    if (!(s.t > t)) finding("planned samples out of time order at t = " + std::to_string(s.t));
    t = s.t;
  }
  for (const MotionTiming& m : r.timing) {
    check_finite(m.end_s - m.start_s, "a motion's duration");
    if (m.end_s < m.start_s) finding("motion " + std::to_string(m.index) + " ends before it starts");
  }
  if (!r.ok && r.messages.empty()) finding("a plan stopped without a message");
  for (const RcsMessage& m : r.messages)
    if (m.text.empty() || m.text.find('\n') != std::string::npos) finding("a bad RCS message: " + m.text);
}

}  // namespace
}  // namespace rds::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rds;
  static const RobotModelPtr models[] = {fuzz::shipped("puma560.json"), fuzz::shipped("kr16.json")};
  for (const RobotModelPtr& model : models) {
    auto program = parse_program(fuzz::text_of(data, size), "fuzz.json", *model);
    if (!program) {
      fuzz::check_refusal(program.error(), "fuzz.json");
      continue;
    }
    fuzz::check_plan(model, program.value());
  }
  return 0;
}
