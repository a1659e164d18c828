// Accuracy of the ODE backend against the RK4 reference, per ODE step size and solver: the table of
// docs/dynamics.md. Not a timing benchmark (the µs column is a wall-clock side note); prints Markdown.
// Usage: build/bench/bench/ode_accuracy [MODEL]   (default models/puma560.json)
#include <chrono>
#include <cstdio>
#include <functional>

#include "sim/dynamics/energy.hpp"
#include "sim/dynamics/newton_euler.hpp"
#include "sim/dynamics/ode_dynamics.hpp"
#include "sim/dynamics/rnea.hpp"
#include "sim/model/load_model.hpp"
#include "tests/fixtures/build_paths.hpp"

using namespace rds;

namespace {

enum class Scenario { FixedProgram, StiffPd, FreeSwing };

struct Result {
  double value = 0;        // max |Δq| [rad], or energy error / peak kinetic energy
  double us_per_step = 0;  // wall-clock per ODE step
};

RobotModelPtr variant(const RobotModel& m, Scenario s) {
  RobotModel copy = m;
  if (s == Scenario::FixedProgram) copy.gravity.setZero();  // open loop under gravity the arm hits its stops
  if (s == Scenario::FreeSwing)
    for (auto& l : copy.limits) l.q_min = -100, l.q_max = 100;  // no stops: energy must be conserved
  return std::make_shared<const RobotModel>(std::move(copy));
}

VecX start(const RobotModel& m, Scenario s) {
  VecX q0 = m.poses.count("qn") ? m.poses.at("qn") : m.home;
  if (s == Scenario::StiffPd && q0.size() > 2) q0[2] = -2.5;
  if (s == Scenario::FreeSwing) q0 = m.home + VecX::Constant(m.nq, 0.3);
  return q0;
}

// The same torque laws as tests/dynamics/ode_trajectory_test.cpp.
VecX torque(Scenario s, const RobotModel& m, DynamicsData& d, const VecX& q0, const RobotState& st,
            double t) {
  VecX tau = VecX::Zero(m.nq);
  for (int i = 0; i < m.nq; ++i) {
    const double small = i < 3 ? 1.0 : 0.05;
    if (s == Scenario::FixedProgram) tau[i] = 2.0 * small * std::cos((0.7 + 0.2 * i) * t);
  }
  if (s == Scenario::StiffPd) {
    tau = gravity_torques(m, d, st.q);
    for (int i = 0; i < m.nq; ++i) {
      const double kp = i < 3 ? 2000 : 50, kd = i < 3 ? 100 : 3;
      tau[i] += kp * (q0[i] + 0.5 * std::sin((0.5 + 0.1 * i) * t) - st.q[i]) - kd * st.qd[i];
    }
  }
  return tau;
}

Result run(const RobotModel& base, Scenario s, const OdeOptions& o) {
  const RobotModelPtr m = variant(base, s);
  auto made = OdeDynamics::create(m, o);
  if (!made) {
    std::fprintf(stderr, "error: %s\n", made.error().c_str());
    std::exit(1);
  }
  auto& ode = *made.value();
  NewtonEulerDynamics ref(m);
  ode.options().coulomb = ref.options().coulomb = false;  // the reference has no stiction
  if (s == Scenario::FreeSwing) ode.options().friction = ref.options().friction = false;
  const VecX q0 = start(*m, s);
  RobotState a, b;
  a.q = b.q = q0;
  a.qd = b.qd = VecX::Zero(m->nq);
  DynamicsData d(*m), de(*m);
  const double e0 = mechanical_energy(*m, de, a.q, a.qd).total();
  double worst = 0, peak = 0, seconds = 0;
  for (int k = 0; k < 10000; ++k) {  // 10 s in 1 ms samples
    const double t = k * 1e-3;
    const VecX ta = torque(s, *m, d, q0, a, t), tb = torque(s, *m, d, q0, b, t);
    const auto t0 = std::chrono::steady_clock::now();
    if (ode.step(a, ta, 1e-3) != Status::Ok) {
      std::fprintf(stderr, "error: %s\n", ode.error_message().c_str());
      std::exit(1);
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s == Scenario::FreeSwing) {
      const Energy e = mechanical_energy(*m, de, a.q, a.qd);
      worst = std::max(worst, std::fabs(e.total() - e0));
      peak = std::max(peak, e.kinetic);
    } else {
      for (int j = 0; j < 4; ++j) ref.step(b, tb, 2.5e-4);
      worst = std::max(worst, (a.q - b.q).cwiseAbs().maxCoeff());
    }
  }
  const double steps = 10.0 / std::min(o.max_step, 1e-3);
  return {s == Scenario::FreeSwing ? worst / peak : worst, seconds / steps * 1e6};
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? std::string(argv[1]) : rds::test::source_dir() + "/models/puma560.json";
  auto loaded = load_model_file(path);
  if (!loaded) {
    std::fprintf(stderr, "error: %s\n", loaded.error().c_str());
    return 2;
  }
  const RobotModel& m = **loaded;
  std::printf("%s, 10 s per scenario, ODE against RK4 at 0.25 ms, sampled every 1 ms\n\n", m.name.c_str());
  std::printf(
      "| stepper | ODE step | fixed torque program: max abs dq [rad] | stiff PD under gravity: max abs dq "
      "[rad] | free-swing energy error / peak KE | us per ODE step (PD run) |\n|---|---|---|---|---|---|\n");
  for (const auto stepper : {OdeOptions::Stepper::Step, OdeOptions::Stepper::QuickStep}) {
    for (double h : {1e-3, 5e-4, 2.5e-4, 1e-4, 5e-5}) {
      if (stepper == OdeOptions::Stepper::QuickStep && h < 2.5e-4) continue;
      OdeOptions o;
      o.max_step = h;
      o.stepper = stepper;
      const Result fixed = run(m, Scenario::FixedProgram, o), pd = run(m, Scenario::StiffPd, o),
                   swing = run(m, Scenario::FreeSwing, o);
      std::printf("| %s | %g ms | %.2e | %.2e | %.2e | %.1f |\n",
                  stepper == OdeOptions::Stepper::Step ? "dWorldStep" : "dWorldQuickStep (50 it.)", h * 1e3,
                  fixed.value, pd.value, swing.value, pd.us_per_step);
      std::fflush(stdout);
    }
  }
}
