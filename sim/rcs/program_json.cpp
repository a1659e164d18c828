#include "sim/rcs/program_json.hpp"

#include <fstream>
#include <sstream>

#include "sim/core/input_text.hpp"
#include "sim/core/pose.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/kinematics/inverse_kinematics.hpp"
#include "sim/model/json_reader.hpp"
#include "sim/rcs/validate_motion.hpp"

namespace rds {
namespace {

constexpr std::string_view kFormat = "rds-program/1";

// Points a FieldProblem at its place under `base` ("/motions/3" + "/approx/dis_m").
[[noreturn]] void fail_at(const JsonNode& base, const FieldProblem& p) {
  throw JsonError(base.pointer() + "/" + p.field, p.what);
}

VecX joints_deg(const JsonNode& n, const RobotModel& model) {
  const std::vector<double> v = n.numbers(model.nq);
  VecX q(model.nq);
  for (int i = 0; i < model.nq; ++i) q[i] = v[i] * kDegToRad;
  return q;
}

// A pose; without `abc_deg` (allowed where `previous` is given: LIN/CIRC) the orientation of the target
// before.
Target read_pose(const JsonNode& n, bool with_configuration, int nq, const Iso3* previous = nullptr) {
  if (with_configuration)
    n.only_keys({"xyz_m", "abc_deg", "status", "turn"});
  else
    n.only_keys({"xyz_m", "abc_deg"});
  Target t;
  if (previous && !n.has("abc_deg")) {
    t.X_WT = *previous;
    t.X_WT->translation() = n.at("xyz_m").vec3();
  } else {
    t.X_WT = pose_from_xyz_abc_deg(n.at("xyz_m").vec3(), n.at("abc_deg").vec3());
  }
  if (auto s = n.find("status")) t.status = static_cast<int>(s->integer(0, 7));
  if (auto s = n.find("turn")) t.turn = static_cast<int>(s->integer(0, max_turn(nq)));
  return t;
}

// A motion's end point: exactly one of joints_deg / pose (PTP: with Status/Turn; LIN/CIRC: `abc_deg` may
// be left out for the orientation of `previous`, the target before).
Target read_target(const JsonNode& m, const RobotModel& model, bool ptp, const Iso3& previous) {
  const bool joints = m.has("joints_deg"), pose = m.has("pose");
  if (joints == pose) m.fail("give exactly one of joints_deg and pose");
  if (joints) return Target{joints_deg(m.at("joints_deg"), model), std::nullopt, std::nullopt, std::nullopt};
  return read_pose(m.at("pose"), ptp, model.nq, ptp ? nullptr : &previous);
}

Target read_via(const JsonNode& v, const RobotModel& model) {
  if (v.has("joints_deg")) {
    v.only_keys({"joints_deg"});
    return Target{joints_deg(v.at("joints_deg"), model), std::nullopt, std::nullopt, std::nullopt};
  }
  v.only_keys({"xyz_m", "abc_deg"});
  Target t;
  const Vec3 abc = v.has("abc_deg") ? v.at("abc_deg").vec3() : Vec3::Zero();  // only the position is used
  t.X_WT = pose_from_xyz_abc_deg(v.at("xyz_m").vec3(), abc);
  return t;
}

// Reads the speed keys present in `n` over `s` (defaults, then per-motion overrides).
void read_speeds(const JsonNode& n, MotionSpeeds& s, int nq) {
  if (auto p = n.find("planner")) {
    const std::optional<ProfileKind> k = value_in(kProfileKindNames, p->string());
    if (!k) p->fail("must be " + choices_in(kProfileKindNames));
    s.planner = *k;
  }
  auto number = [&](const char* key, double& out, double scale) {
    if (auto v = n.find(key)) out = v->number() * scale;
  };
  auto per_axis = [&](const char* key, double& all, VecX& each) {  // one percentage, or one per axis
    const auto v = n.find(key);
    if (!v) return;
    if (v->raw().is_array()) {
      const std::vector<double> pct = v->numbers(nq);
      each = Eigen::Map<const VecX>(pct.data(), nq) * 0.01;
    } else {
      all = v->number() * 0.01;
      each.resize(0);
    }
  };
  per_axis("vel_axis_pct", s.vel_axis, s.vel_axis_each);
  per_axis("acc_axis_pct", s.acc_axis, s.acc_axis_each);
  per_axis("jerk_axis_pct", s.jerk_axis, s.jerk_axis_each);
  number("vel_cp", s.vel_cp, 1);
  number("acc_cp", s.acc_cp, 1);
  number("jerk_cp", s.jerk_cp, 1);
  number("vel_ori_deg", s.vel_ori, kDegToRad);
  number("acc_ori_deg", s.acc_ori, kDegToRad);
  number("jerk_ori_deg", s.jerk_ori, kDegToRad);
  if (auto o = n.find("ori")) {
    const std::string k = o->string();
    if (k == "var")
      s.ori = OriMode::Var;
    else if (k == "constant")
      s.ori = OriMode::Constant;
    else if (k == "joint")
      s.ori = OriMode::Joint;
    else
      o->fail("must be \"var\", \"constant\" or \"joint\"");
  }
}

Approx read_approx(const JsonNode& a) {
  a.only_keys({"dis_m", "vel_pct", "ori_deg", "ptp_pct"});
  Approx x;
  if (auto v = a.find("dis_m")) x.dis_m = v->number();
  if (auto v = a.find("vel_pct")) x.vel_fraction = v->number() / 100;
  if (auto v = a.find("ori_deg")) x.ori_rad = v->number() * kDegToRad;
  if (auto v = a.find("ptp_pct")) x.ptp_fraction = v->number() / 100;
  return x;
}

#define RDS_SPEED_KEYS                                                                                      \
  "planner", "vel_axis_pct", "acc_axis_pct", "jerk_axis_pct", "vel_cp", "acc_cp", "jerk_cp", "vel_ori_deg", \
      "acc_ori_deg", "jerk_ori_deg", "ori"

MotionSpec read_motion(const JsonNode& m, const RobotModel& model, const MotionSpeeds& defaults, int index,
                       const Iso3& previous) {
  MotionSpec spec;
  spec.id = index;
  spec.speeds = defaults;
  const std::string type = m.at("type").string();
  if (type == "WAIT") {
    m.only_keys({"type", "s"});
    spec.type = MotionType::Wait;
    spec.wait_s = m.number("s");
  } else if (type == "PTP" || type == "LIN" || type == "CIRC") {
    if (type == "CIRC")
      m.only_keys({"type", "joints_deg", "pose", "via", "approx", RDS_SPEED_KEYS});
    else
      m.only_keys({"type", "joints_deg", "pose", "approx", RDS_SPEED_KEYS});
    spec.type = type == "PTP" ? MotionType::Ptp : type == "LIN" ? MotionType::Lin : MotionType::Circ;
    spec.target = read_target(m, model, spec.type == MotionType::Ptp, previous);
    if (spec.type == MotionType::Circ) spec.via = read_via(m.at("via"), model);
    if (auto a = m.find("approx")) spec.approx = read_approx(*a);
    read_speeds(m, spec.speeds, model.nq);
  } else {
    m.at("type").fail("must be \"PTP\", \"LIN\", \"CIRC\" or \"WAIT\" (got " + quoted_value(type) + ")");
  }
  if (auto bad = validate_motion(model, spec)) fail_at(m, *bad);
  return spec;
}

// A start pose: IK with its Status/Turn, or without them the solution nearest the model's home.
VecX start_joints(const JsonNode& pose, const RobotModel& model) {
  const Target t = read_pose(pose, true, model.nq);
  // The IK keeps a model pointer; this one does not own the model the caller holds.
  const InverseKinematics ik(RobotModelPtr(RobotModelPtr(), &model));
  IkRequest req;
  req.X_WT = *t.X_WT;
  req.status = t.status;
  req.turn = t.turn;
  const IkResult r = ik.solve(req);
  if (r.solutions.empty()) {
    std::string why = r.error.empty() ? "no IK solution" : r.error;
    for (const std::string& x : r.rejected) why += "; " + x;
    pose.fail("out of reach: " + why);
  }
  return r.solutions.front().q;
}

Program read_program(const JsonNode& root, const RobotModel& model) {
  root.only_keys({"format", "name", "start", "settings", "defaults", "motions"});
  if (auto f = root.find("format"); f && f->string() != kFormat)
    f->fail("unsupported format " + quoted_value(f->string()) + " (this is " + std::string(kFormat) + ")");
  Program p;
  const JsonNode start = root.at("start");
  start.only_keys({"joints_deg", "pose_name", "pose"});
  if (start.has("joints_deg") + start.has("pose_name") + start.has("pose") != 1)
    start.fail("give exactly one of joints_deg, pose_name and pose");
  if (auto j = start.find("joints_deg")) {
    p.q_start = joints_deg(*j, model);
  } else if (auto pose = start.find("pose")) {
    p.q_start = start_joints(*pose, model);
  } else {
    const JsonNode name = start.at("pose_name");
    const auto it = model.poses.find(name.string());
    if (it == model.poses.end()) name.fail("the model has no pose " + quoted_value(name.string()));
    p.q_start = it->second;
  }
  for (int i = 0; i < model.nq; ++i)
    if (p.q_start[i] < model.limits[i].q_min || p.q_start[i] > model.limits[i].q_max)
      start.fail(model.joint_names[i] + " is outside its position limits");
  if (auto s = root.find("settings")) {
    s->only_keys({"ipo_cycle_s", "override_pct", "acc_override_pct", "strict", "max_motion_cycles",
                  "max_queued_cycles", "lookahead_depth"});
    if (auto v = s->find("ipo_cycle_s")) p.settings.ipo_cycle = v->number();
    if (auto v = s->find("override_pct")) p.settings.override_speed = v->number() / 100;
    if (auto v = s->find("acc_override_pct")) p.settings.override_acc = v->number() / 100;
    if (auto v = s->find("strict")) p.settings.strict = v->boolean();
    if (auto v = s->find("lookahead_depth"))
      p.settings.lookahead_depth = static_cast<int>(v->integer(0, PlannerSettings::kMaxLookaheadDepth));
    for (const auto& [key, field] : {std::pair{"max_motion_cycles", &PlannerSettings::max_motion_cycles},
                                     std::pair{"max_queued_cycles", &PlannerSettings::max_queued_cycles}})
      if (auto v = s->find(key))
        p.settings.*field = static_cast<long>(v->integer(1, SpeedRanges::budget_max));
    if (auto bad = validate_settings(p.settings)) fail_at(*s, *bad);
  }
  MotionSpeeds defaults;
  if (auto d = root.find("defaults")) {
    d->only_keys({RDS_SPEED_KEYS});
    read_speeds(*d, defaults, model.nq);
    if (auto bad = validate_speeds(defaults, MotionType::Ptp)) fail_at(*d, *bad);
    if (auto bad = validate_speeds(defaults, MotionType::Lin)) fail_at(*d, *bad);
  }
  const JsonNode motions = root.at("motions");
  if (motions.size() == 0) motions.fail("a program needs at least one motion");
  Iso3 previous = tcp_in_world(model, p.q_start);  // the target before: where a LIN's orientation defaults to
  for (size_t i = 0; i < motions.size(); ++i) {
    p.motions.push_back(read_motion(motions.at(i), model, defaults, static_cast<int>(i) + 1, previous));
    const Target& t = p.motions.back().target;
    if (t.X_WT)
      previous = *t.X_WT;
    else if (t.q)
      previous = tcp_in_world(model, *t.q);
  }
  return p;
}

}  // namespace

Expected<Program> parse_program(std::string_view text, const std::string& origin, const RobotModel& model) {
  try {
    const nlohmann::json j = parse_json_text(text, origin);
    return read_program(JsonNode(j, ""), model);
  } catch (const JsonError& e) {
    return Error{located_message(origin, e)};
  } catch (const std::runtime_error& e) {  // syntax errors come located already
    return Error{e.what()};
  }
}

Expected<Program> load_program(const std::string& path, const RobotModel& model) {
  auto text = read_text_file(path, kMaxProgramFileBytes, "program file");
  if (!text) return Error{text.error()};
  return parse_program(*text, path, model);
}

}  // namespace rds
