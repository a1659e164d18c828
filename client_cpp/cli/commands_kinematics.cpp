// rds model check | fk | ik | jacobian
#include <memory>

#include "client_cpp/cli/cli_util.hpp"
#include "client_cpp/cli/commands.hpp"
#include "sim/core/input_text.hpp"
#include "sim/core/pose.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/kinematics/inverse_kinematics.hpp"
#include "sim/kinematics/jacobian.hpp"
#include "sim/model/load_model.hpp"
#include "sim/rcs/validate_motion.hpp"
#include "sim/session/session.hpp"

namespace rds::cli {
namespace {

struct Args {
  std::string model, q, pose, position, abc_deg, seed;
  long long status = 0, turn = 0;
  bool status_given = false, turn_given = false;
  bool all = false, flange = false;
};

nlohmann::json singularity_json(const IkSolution& s) {
  return {{"wrist_rad", s.singularity->wrist_rad},
          {"elbow_rad", s.singularity->elbow_rad},
          {"shoulder_m", s.singularity->shoulder_m},
          {"near", {{"wrist", s.near_wrist}, {"elbow", s.near_elbow}, {"shoulder", s.near_shoulder}}}};
}

void run_model_check(const Args& a) {
  const RobotModelPtr m = load_model_or_throw(a.model);
  // Everything INITIALIZE checks, located in the file (the values were checked by the loader).
  if (auto checked = check_machine_data(*m); !checked) throw UsageError(a.model + ": " + checked.error());
  nlohmann::json poses = nlohmann::json::array();
  for (const auto& [name, q] : m->poses) poses.push_back(name);
  const InverseKinematics ik(m);
  print_json({{"ok", true},
              {"file", a.model},
              {"name", m->name},
              {"joints", m->nq},
              {"joint_names", m->joint_names},
              {"convention", m->convention == DhConvention::Standard ? "standard_dh" : "modified_dh"},
              {"closed_form_ik", ik.has_closed_form()},
              {"poses", poses},
              {"warnings", model_warnings(*m)}});
}

void run_fk(const Args& a) {
  const RobotModelPtr m = load_model_or_throw(a.model);
  const VecX q = joint_vector(*m, a.q, a.pose);
  nlohmann::json out = pose_json(tcp_in_world(*m, q));
  out["q"] = to_json(q);
  out["frame"] = "TCP in world";
  const InverseKinematics ik(m);
  if (auto status = ik.status_bits(q)) out["status"] = *status;
  out["turn"] = ik.turn_bits(q);
  out["warnings"] = limit_warnings(*m, q);
  print_json(out);
}

void run_jacobian(const Args& a) {
  const RobotModelPtr m = load_model_or_throw(a.model);
  const VecX q = joint_vector(*m, a.q, a.pose);
  const Mat6X J = geometric_jacobian(*m, q, a.flange ? JacobianPoint::Flange : JacobianPoint::Tcp);
  print_json(
      {{"J", to_json(Eigen::MatrixXd(J))},
       {"rows", "vx vy vz wx wy wz (world frame), point: " + std::string(a.flange ? "flange" : "TCP")}});
}

void run_ik(const Args& a) {
  const RobotModelPtr m = load_model_or_throw(a.model);
  IkRequest req;
  req.X_WT = pose_from_xyz_abc_deg(parse_vec3(a.position, "--position"), parse_vec3(a.abc_deg, "--abc-deg"));
  if (!a.seed.empty()) req.seed = parse_vector(a.seed, "--seed", m->nq);
  if (a.status_given) {
    if (a.status < 0 || a.status > 7)
      throw UsageError("--status: must be 0..7 (3 bits), got " + std::to_string(a.status));
    req.status = static_cast<int>(a.status);
  }
  if (a.turn_given) {
    if (a.turn < 0 || a.turn > max_turn(m->nq))
      throw UsageError("--turn: must be 0.." + std::to_string(max_turn(m->nq)) + ", got " +
                       std::to_string(a.turn));
    req.turn = static_cast<int>(a.turn);
  }
  const InverseKinematics ik(m);
  const IkResult r = ik.solve(req);
  nlohmann::json sols = nlohmann::json::array();
  for (const IkSolution& s : r.solutions) {
    nlohmann::json js = {{"q", to_json(s.q)}, {"turn", s.turn}};
    if (s.status) js["status"] = *s.status;  // absent: no closed form, no Status
    if (s.singularity) js["singularity"] = singularity_json(s);
    sols.push_back(js);
    if (!a.all) break;
  }
  nlohmann::json out = {{"method", r.method}, {"solutions", sols}};
  if (a.all) out["rejected"] = r.rejected;
  if (!r.error.empty()) out["error"] = r.error;
  if (!r.note.empty()) out["ik_note"] = r.note;
  if (!ik.has_closed_form()) out["note"] = ik.closed_form_note();
  print_json(out);
  if (r.solutions.empty()) {  // a valid question without an answer: exit 1, naming the question
    std::string asked = "--position " + one_line(a.position, 80) + " --abc-deg " + one_line(a.abc_deg, 80);
    if (a.status_given) asked += " --status " + std::to_string(a.status);
    if (a.turn_given) asked += " --turn " + std::to_string(a.turn);
    throw std::runtime_error("ik: " + r.error + " for " + asked);
  }
}

CLI::App* model_option(CLI::App* sub, Args& a) {
  sub->add_option("--model", a.model, "robot model file (JSON, docs/model-format.md)")->required();
  return sub;
}

}  // namespace

void add_kinematics_commands(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* model = app.add_subcommand("model", "machine-data utilities");
  model->require_subcommand(1);
  CLI::App* check = model->add_subcommand("check", "validate a model file; prints a summary");
  check->add_option("file", args->model, "model file")->required();
  check->callback([args] { run_model_check(*args); });

  CLI::App* fk = model_option(app.add_subcommand("fk", "forward kinematics: TCP pose in the world"), *args);
  fk->add_option("--q", args->q, "joint positions q1,..,qn [rad]");
  fk->add_option("--pose", args->pose, "a named pose of the model instead of --q");
  fk->callback([args] { run_fk(*args); });

  CLI::App* jac = model_option(app.add_subcommand("jacobian", "geometric Jacobian (world frame)"), *args);
  jac->add_option("--q", args->q, "joint positions [rad]");
  jac->add_option("--pose", args->pose, "a named pose instead of --q");
  jac->add_flag("--flange", args->flange, "Jacobian of the flange instead of the TCP");
  jac->callback([args] { run_jacobian(*args); });

  CLI::App* ik =
      model_option(app.add_subcommand("ik", "inverse kinematics of a TCP pose in the world"), *args);
  ik->add_option("--position", args->position, "TCP position x,y,z [m]")->required();
  ik->add_option("--abc-deg", args->abc_deg, "TCP orientation A,B,C [deg] (Rz(A)·Ry(B)·Rx(C))")->required();
  ik->add_option("--seed", args->seed, "joint positions to stay near [rad] (default: home)");
  ik->add_option("--status", args->status, "KUKA Status: keep only this configuration (0..7)")
      ->each([args](const std::string&) { args->status_given = true; });
  ik->add_option("--turn", args->turn, "KUKA Turn: bit i set = joint i+1 negative")
      ->each([args](const std::string&) { args->turn_given = true; });
  ik->add_flag("--all", args->all, "all configurations, nearest to the seed first");
  ik->callback([args] { run_ik(*args); });
}

}  // namespace rds::cli
