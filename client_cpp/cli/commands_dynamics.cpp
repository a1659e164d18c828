// rds id | fd | mass | gravity | demo
#include <iostream>
#include <memory>

#include "client_cpp/cli/cli_util.hpp"
#include "client_cpp/cli/commands.hpp"
#include "sim/core/pose.hpp"
#include "sim/dynamics/backend.hpp"
#include "sim/dynamics/crba.hpp"
#include "sim/dynamics/rnea.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/kinematics/inverse_kinematics.hpp"

namespace rds::cli {
namespace {

struct Args {
  std::string model, q, pose, qd, qdd, tau, fext, fext_tcp, gravity;
  DynamicsBackend backend = DynamicsBackend::Reference;
  bool no_friction = false, no_armature = false;
};

struct Setup {
  RobotModelPtr model;
  std::unique_ptr<DynamicsData> data;
  DynamicsOptions options;
  VecX q;
};

Setup setup(const Args& a) {
  Setup s;
  s.model = load_model_or_throw(a.model);
  if (!a.gravity.empty()) s.model = with_gravity(s.model, parse_vec3(a.gravity, "--gravity"));
  s.data = std::make_unique<DynamicsData>(*s.model);
  s.q = joint_vector(*s.model, a.q, a.pose);
  check_joint_input(*s.model, s.q, JointInput::Q, "--q");
  s.options.friction = !a.no_friction;
  s.options.armature = !a.no_armature;
  if (!a.fext.empty() && !a.fext_tcp.empty()) throw UsageError("give either --fext or --fext-tcp, not both");
  if (!a.fext.empty()) {
    s.options.tool_wrench = parse_vector(a.fext, "--fext", 6);
    check_wrench_input(s.options.tool_wrench, "--fext");
  }
  if (!a.fext_tcp.empty()) {
    const Vec6 w = parse_vector(a.fext_tcp, "--fext-tcp", 6);
    check_wrench_input(w, "--fext-tcp");
    s.options.tool_wrench = flange_wrench_from_tcp(*s.model, w);
  }
  return s;
}

VecX joint_input(const RobotModel& m, const std::string& text, const std::string& flag, JointInput kind,
                 bool required = false) {
  const VecX v = text.empty() && !required ? VecX::Zero(m.nq) : parse_vector(text, flag, m.nq);
  check_joint_input(m, v, kind, flag);
  return v;
}

void run_id(const Args& a) {
  Setup s = setup(a);
  const VecX qd = joint_input(*s.model, a.qd, "--qd", JointInput::Qd),
             qdd = joint_input(*s.model, a.qdd, "--qdd", JointInput::Qdd);
  const VecX& tau = rnea(*s.model, *s.data, s.q, qd, qdd, s.options);
  print_json(
      {{"tau", to_json(tau)}, {"unit", "N·m, link side"}, {"warnings", limit_warnings(*s.model, s.q)}});
}

void run_fd(const Args& a) {
  Setup s = setup(a);
  const VecX qd = joint_input(*s.model, a.qd, "--qd", JointInput::Qd),
             tau = joint_input(*s.model, a.tau, "--tau", JointInput::Tau, true);
  if (a.backend ==
      DynamicsBackend::Ode)  // its hard stops sit at the position limits: beyond them there is no free motion
    for (int i = 0; i < s.model->nq; ++i)
      if (s.q[i] < s.model->limits[i].q_min || s.q[i] > s.model->limits[i].q_max)
        throw UsageError("--q: axis " + s.model->joint_names[i] +
                         " is outside its position limits, where the ode backend has its end stops (the "
                         "reference backend computes there)");
  auto backend = make_dynamics(a.backend, s.model);
  if (!backend) throw UsageError("--backend: " + backend.error());
  Dynamics& dyn = *backend.value();
  dyn.options() = s.options;
  VecX qdd;
  if (dyn.forward(s.q, qd, tau, qdd) != Status::Ok) throw std::runtime_error("fd: " + dyn.error_message());
  print_json({{"qdd", to_json(qdd)},
              {"unit", "rad/s²"},
              {"backend", to_string(a.backend)},
              {"warnings", limit_warnings(*s.model, s.q)}});
}

void run_mass(const Args& a) {
  Setup s = setup(a);
  const MatX& M = crba(*s.model, *s.data, s.q, s.options);
  print_json({{"M", to_json(M)}, {"unit", "kg·m², link side"}, {"armature_included", s.options.armature}});
}

void run_demo(const Args& a) {
  Setup s = setup(a);
  const RobotModel& m = *s.model;
  const Iso3 X = tcp_in_world(m, s.q);
  const InverseKinematics ik(s.model);
  IkRequest req;
  req.X_WT = X;
  req.seed = s.q;
  const IkResult r = ik.solve(req);
  nlohmann::json sols = nlohmann::json::array();
  for (const IkSolution& sol : r.solutions) {
    nlohmann::json js = {{"q_deg", to_json(VecX(sol.q * kRadToDeg))}, {"turn", sol.turn}};
    if (sol.status) js["status"] = *sol.status;  // (no Status without a spherical wrist)
    sols.push_back(js);
  }
  const VecX g = gravity_torques(m, *s.data, s.q);
  nlohmann::json out = {{"model", m.name},
                        {"pose", a.pose.empty() ? "--q" : a.pose},
                        {"q_deg", to_json(VecX(s.q * kRadToDeg))},
                        {"fk_tcp_in_world", pose_json(X)},
                        {"ik", {{"method", r.method}, {"solutions", sols}}},
                        {"gravity_torques_Nm", to_json(g)},
                        {"gravity_torques_motor_side_Nm", to_json(VecX(g.array() /
                                                                       [&] {
                                                                         VecX ratio(m.nq);
                                                                         for (int i = 0; i < m.nq; ++i)
                                                                           ratio[i] = m.drives[i].gear_ratio;
                                                                         return ratio;
                                                                       }()
                                                                           .array()))}};
  print_json(out);
}

void common_options(CLI::App* sub, Args& a, bool motion) {
  sub->add_option("--model", a.model, "robot model file")->required();
  sub->add_option("--q", a.q, "joint positions [rad]");
  sub->add_option("--pose", a.pose, "a named pose of the model instead of --q");
  sub->add_option("--gravity", a.gravity, "gravity gx,gy,gz in the world [m/s²] (default: the model's)");
  sub->add_flag("--no-armature", a.no_armature, "leave out the reflected rotor inertia i²·J_m");
  if (motion) sub->add_flag("--no-friction", a.no_friction, "leave out viscous and Coulomb friction");
}

}  // namespace

void add_dynamics_commands(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* id = app.add_subcommand("id", "inverse dynamics (RNEA): torques for q, q̇, q̈");
  common_options(id, *args, true);
  id->add_option("--qd", args->qd, "joint velocities [rad/s] (default 0)");
  id->add_option("--qdd", args->qdd, "joint accelerations [rad/s²] (default 0)");
  id->add_option("--fext", args->fext, "wrench the tool exerts, flange frame: fx,fy,fz,mx,my,mz [N, N·m]");
  id->add_option("--fext-tcp", args->fext_tcp,
                 "the same at the TCP, TCP axes, moment about the TCP [N, N·m]");
  id->callback([args] { run_id(*args); });

  CLI::App* fd = app.add_subcommand("fd", "forward dynamics (ABA): q̈ for q, q̇, τ");
  common_options(fd, *args, true);
  fd->add_option("--qd", args->qd, "joint velocities [rad/s] (default 0)");
  fd->add_option("--tau", args->tau, "link-side joint torques [N·m]")->required();
  fd->add_option("--fext", args->fext, "wrench the tool exerts, flange frame [N, N·m]");
  fd->add_option("--fext-tcp", args->fext_tcp, "the same at the TCP, TCP axes [N, N·m]");
  add_enum_option(fd, "--backend", args->backend, kDynamicsBackendNames,
                  "dynamics backend: reference (ABA) or ode", {DynamicsBackend::None});
  fd->callback([args] { run_fd(*args); });

  CLI::App* mass = app.add_subcommand("mass", "joint-space mass matrix (CRBA), armature included");
  common_options(mass, *args, false);
  mass->callback([args] { run_mass(*args); });

  CLI::App* demo = app.add_subcommand("demo", "FK, IK and gravity torques of a model at a named pose");
  demo->add_option("--model", args->model, "robot model file")->required();
  demo->add_option("--pose", args->pose, "named pose (e.g. qn)")->required();
  demo->callback([args] { run_demo(*args); });
}

}  // namespace rds::cli
