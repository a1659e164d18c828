// Harness: machine data as a model file brings it (docs/model-format.md) — load and validate, then what a
// session builds from it: both dynamics worlds (ODE and the Newton-Euler reference) and the cascade design.
// A valid model must give both worlds, a finite q̈ at home and a finite first IPO cycle; a refusal must name
// the file in one line (fuzz_check.hpp).
#include <cstdint>

#include "sim/dynamics/backend.hpp"
#include "sim/model/load_model.hpp"
#include "sim/session/session.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace rds::fuzz {
namespace {

void check_world(DynamicsBackend backend, const RobotModelPtr& model) {
  auto dynamics = make_dynamics(backend, model);
  if (!dynamics)
    finding("a valid model has no " + std::string(to_string(backend)) + " world: " + dynamics.error());
  const VecX zero = VecX::Zero(model->nq);
  VecX qdd;
  const Status st = dynamics.value()->forward(model->home, zero, zero, qdd);
  if (st == Status::Ok) check_finite(qdd, "q̈ at home under zero torque");
}

void check_session(const RobotModelPtr& model) {
  SessionOptions options;
  options.planner.ipo_cycle = 0.012;
  auto opened = Session::initialize(model, options);
  if (!opened) return check_refusal(opened.error(), "INITIALIZE");
  Session& s = *opened.value();
  StepOutput out;
  if (static_cast<int>(s.set_initial_position(model->home)) < 0) return;
  if (static_cast<int>(s.get_next_step(out)) < 0) return;
  check_finite(out.q_act, "q_act of the first cycle");
  check_finite(out.tau_motor, "tau_motor of the first cycle");
  check_finite(out.X_act, "X_act of the first cycle");
}

}  // namespace
}  // namespace rds::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rds;
  auto model = load_model_json(fuzz::text_of(data, size), "fuzz.json");
  if (!model) {
    fuzz::check_refusal(model.error(), "fuzz.json");
    return 0;
  }
  (void)model_warnings(*model.value());
  fuzz::check_world(DynamicsBackend::Ode, model.value());
  fuzz::check_world(DynamicsBackend::Reference, model.value());
  fuzz::check_session(model.value());
  fuzz::note("accepted");
  return 0;
}
