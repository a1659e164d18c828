// rds swing: integrate the arm under constant joint torques with either backend; JSON summary, optional CSV
// trace.
#include <cmath>
#include <memory>
#include <optional>

#include "client_cpp/cli/cli_util.hpp"
#include "client_cpp/cli/commands.hpp"
#include "sim/dynamics/backend.hpp"
#include "sim/dynamics/drive_terms.hpp"
#include "sim/dynamics/energy.hpp"
#include "sim/dynamics/state_check.hpp"
#include "sim/rcs/messages.hpp"

namespace rds::cli {
namespace {

struct Args {
  std::string model, q0, qd0, tau, out, gravity;
  DynamicsBackend backend = DynamicsBackend::Ode;
  double duration = 1.0, dt = 1e-3, ode_step = OdeOptions{}.max_step, max_steps = 1e7;
  bool no_friction = false, no_armature = false;
};

void write_csv_header(std::ostream& csv, const RobotModel& m) {
  csv << "t";
  for (int i = 1; i <= m.nq; ++i) csv << ",q" << i;
  for (int i = 1; i <= m.nq; ++i) csv << ",qd" << i;
  csv << "\n";
}

void write_csv_row(std::ostream& csv, const RobotState& s) {
  csv << s.time;
  for (Eigen::Index i = 0; i < s.q.size(); ++i) csv << "," << s.q[i];
  for (Eigen::Index i = 0; i < s.qd.size(); ++i) csv << "," << s.qd[i];
  csv << "\n";
}

void run_swing(const Args& a) {
  RobotModelPtr m = load_model_or_throw(a.model);
  if (!a.gravity.empty()) m = with_gravity(m, parse_vec3(a.gravity, "--gravity"));
  if (!(a.duration >= 1e-6) || a.duration > 1e6) throw UsageError("--duration: must be in [1e-6, 1e6] s");
  if (!(a.dt >= 1e-6) || a.dt > a.duration) throw UsageError("--dt: must be in [1e-6 s, duration]");
  if (!(a.ode_step >= 1e-6) || a.ode_step > a.dt) throw UsageError("--ode-step: must be in [1e-6 s, dt]");
  if (!(a.max_steps >= 1) || a.max_steps > 1e10) throw UsageError("--max-steps: must be in [1, 1e10]");
  // The work budget, checked before any step: integrator steps (ODE: one per --ode-step in each --dt).
  const double integrator_steps =
      std::ceil(a.duration / a.dt - 1e-9) *
      (a.backend == DynamicsBackend::Ode ? std::ceil(a.dt / a.ode_step - 1e-9) : 1.0);
  if (integrator_steps > a.max_steps)
    throw UsageError(format_text("--duration: %g s at --dt %g s", a.duration, a.dt) +
                     (a.backend == DynamicsBackend::Ode ? format_text(" and --ode-step %g s", a.ode_step)
                                                        : std::string()) +
                     format_text(" is %.4g integrator steps, over the budget of %.4g (--max-steps)",
                                 integrator_steps, a.max_steps));
  RobotState s;
  s.q = parse_vector(a.q0, "--q0", m->nq);
  s.qd = a.qd0.empty() ? VecX::Zero(m->nq) : parse_vector(a.qd0, "--qd0", m->nq);
  const VecX tau = a.tau.empty() ? VecX::Zero(m->nq) : parse_vector(a.tau, "--tau", m->nq);
  check_joint_input(*m, s.q, JointInput::Q, "--q0");
  check_joint_input(*m, s.qd, JointInput::Qd, "--qd0");
  check_joint_input(*m, tau, JointInput::Tau, "--tau");
  OdeOptions ode;
  ode.max_step = a.ode_step;
  auto made = make_dynamics(a.backend, m, ode);
  if (!made) throw UsageError("--backend: " + made.error());
  Dynamics& dyn = *made.value();
  dyn.options().friction = !a.no_friction;
  dyn.options().armature = !a.no_armature;

  std::optional<OutputFile> csv;
  if (!a.out.empty()) {
    csv.emplace(a.out, "--out");
    (**csv).precision(17);
    write_csv_header(**csv, *m);
    write_csv_row(**csv, s);
  }
  // Energy balance: E(t) − E(0) = work of the drive torques − friction losses; its residual is the
  // integration error (plus the trapezoid rule on the dt samples).
  DynamicsData data(*m);
  const DynamicsOptions energy_opts = dyn.options();
  const double e0 = mechanical_energy(*m, data, s.q, s.qd, energy_opts).total();
  VecX tau_applied;
  apply_motor_torque_limit(*m, tau, tau_applied);
  auto power = [&](const VecX& qd) {
    double p = tau_applied.dot(qd);
    if (!a.no_friction)
      for (int i = 0; i < m->nq; ++i) p -= friction_torque(m->drives[i], qd[i]) * qd[i];
    return p;
  };
  double work = 0, peak_kinetic = 0, worst_residual = 0;
  uint64_t limits = 0, saturated = 0;
  const long steps = std::lround(a.duration / a.dt);
  for (long k = 0; k < steps; ++k) {
    const VecX qd_before = s.qd;
    if (dyn.step(s, tau, a.dt) != Status::Ok) throw std::runtime_error("swing: " + dyn.error_message());
    work += 0.5 * a.dt * (power(qd_before) + power(s.qd));
    const Energy e = mechanical_energy(*m, data, s.q, s.qd, energy_opts);
    peak_kinetic = std::max(peak_kinetic, e.kinetic);
    worst_residual = std::max(worst_residual, std::fabs(e.total() - e0 - work));
    limits |= s.at_limit;
    saturated |= s.torque_saturated;
    if (csv) write_csv_row(**csv, s);
  }
  if (csv) csv->close();
  const double e1 = mechanical_energy(*m, data, s.q, s.qd, energy_opts).total();
  nlohmann::json out = {
      {"backend", to_string(a.backend)},
      {"duration_s", s.time},
      {"dt_s", a.dt},
      {"final", {{"q", to_json(s.q)}, {"qd", to_json(s.qd)}}},
      {"energy",
       {{"initial_J", e0},
        {"final_J", e1},
        {"work_in_J", work},
        {"balance_residual_J", e1 - e0 - work},
        {"max_abs_residual_J", worst_residual},
        {"max_residual_over_peak_kinetic", peak_kinetic > 0 ? worst_residual / peak_kinetic : 0.0}}},
      {"axes_at_limit", axis_names(*m, limits)},
      {"torque_saturated_axes", axis_names(*m, saturated)}};
  if (a.backend == DynamicsBackend::Ode) out["ode_step_s"] = a.ode_step;
  if (a.backend == DynamicsBackend::Reference && limits)
    out["note"] = "the reference backend reports joints beyond their limits but has no end stops";
  if (!a.out.empty()) out["trace"] = a.out;
  print_json(out);
}

}  // namespace

void add_swing_command(CLI::App& app) {
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("swing", "integrate the arm under constant joint torques");
  sub->add_option("--model", a->model, "robot model file")->required();
  sub->add_option("--q0", a->q0, "initial joint positions [rad]")->required();
  sub->add_option("--qd0", a->qd0, "initial joint velocities [rad/s] (default 0)");
  sub->add_option("--tau", a->tau, "constant link-side joint torques [N·m] (default 0)");
  sub->add_option("--duration", a->duration, "simulated time [s]")->required();
  sub->add_option("--dt", a->dt, "sample / step interval [s] (default 0.001)");
  add_enum_option(sub, "--backend", a->backend, kDynamicsBackendNames, "ode (default) or reference",
                  {DynamicsBackend::None});
  sub->add_option("--ode-step", a->ode_step, "largest ODE substep [s] (default 0.00025)");
  sub->add_option("--max-steps", a->max_steps,
                  "budget: refuse a run of more integrator steps than this (default 1e7, ~1-2 min)");
  sub->add_option("--gravity", a->gravity, "world gravity gx,gy,gz [m/s²] (default: the model's)");
  sub->add_flag("--no-friction", a->no_friction, "leave out viscous and Coulomb friction");
  sub->add_flag("--no-armature", a->no_armature, "leave out the reflected rotor inertia");
  sub->add_option("--out", a->out, "CSV trace: t, q1..qn, qd1..qn per sample");
  sub->callback([a] { run_swing(*a); });
}

}  // namespace rds::cli
