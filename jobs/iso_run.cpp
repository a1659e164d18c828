#include "jobs/iso_run.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "jobs/iso_metrics.hpp"
#include "sim/rcs/program_json.hpp"

namespace rds::iso {

MotionParams condition_params(const Spec& spec, const Condition& c) {
  MotionParams m = spec.rated;
  m.vel_cp = spec.rated.vel_cp * c.speed;
  m.vel_axis = c.speed;
  m.planner = c.planner;
  m.flyby = c.flyby;
  return m;
}

namespace {

// Cycle k's draws depend on the seed and k only: cycle k of every condition is the same "robot".
struct Draw {
  Draw(uint32_t seed, int cycle) : rng(seed * 2654435761u + static_cast<uint32_t>(cycle) * 40503u + 1) {}
  double within(double f) { return f > 0 ? std::uniform_real_distribution<double>(-f, f)(rng) : 0; }
  std::mt19937 rng;
};

// The plant varies, the controller does not: its gains stay those designed on the nominal machine data (the
// design's plant time constant T = J/D would follow a varied viscous friction otherwise).
Expected<RobotModelPtr> varied_model(const Spec& spec, Draw& draw) {
  if (!(spec.variation.friction > 0)) return spec.model;
  auto gains = check_machine_data(*spec.model);
  if (!gains) return Error{spec.model_file + ": " + gains.error()};
  auto m = std::make_shared<RobotModel>(*spec.model);
  for (int i = 0; i < m->nq; ++i) {
    DriveParams& d = m->drives[i];
    const double f = 1 + draw.within(spec.variation.friction);
    d.viscous_friction *= f, d.coulomb_positive *= f, d.coulomb_negative *= f;
    AxisControl& c = m->control[i];
    c.has_gains = true;
    c.K_PP = (*gains)[i].K_PP, c.K_P = (*gains)[i].K_P, c.K_I = (*gains)[i].K_I;
  }
  return RobotModelPtr(m);
}

Payload varied_load(const Spec& spec, const Condition& c, Draw& draw) {
  Payload p = spec.rated_load;
  const double f = c.load * (1 + draw.within(spec.variation.payload));
  p.mass *= f;
  p.inertia *= f;
  return p;
}

std::string where(const TestPath& path, const Condition& c, int cycle) {
  return "iso9283 " + path.name + " (" + c.label() + ", cycle " + std::to_string(cycle + 1) + ")";
}

}  // namespace

Expected<CycleRun> run_cycle(const Spec& spec, const Cube& cube, const TestPath& path, const Condition& c,
                             int cycle, const std::atomic<bool>* stop) {
  Draw draw(spec.variation.seed, cycle);
  auto varied = varied_model(spec, draw);
  if (!varied) return Error{where(path, c, cycle) + ": " + varied.error()};
  const RobotModelPtr model = *varied;
  const Payload load = varied_load(spec, c, draw);
  CycleRun run;
  run.program = test_program(path, cube, condition_params(spec, c)).dump(1);
  auto parsed = parse_program(run.program, where(path, c, cycle), *model);
  if (!parsed) return Error{parsed.error()};
  Program& program = parsed.value();
  for (Eigen::Index i = 0; i < program.q_start.size(); ++i)
    program.q_start[i] += draw.within(spec.variation.start_scatter_rad);
  SessionOptions options;
  options.dynamics = c.dynamics;
  options.planner = program.settings;
  options.substep_max = spec.substep_s;
  auto session = Session::initialize(model, options);
  if (!session) return Error{where(path, c, cycle) + ": " + session.error()};
  const int every = spec.trace_fine ? 1 : (*session)->timing().substeps;
  FineRecorder recorder(**session, run.trace, every, spec.variation.noise_m, draw.rng());
  RunSetup setup;
  if (load.mass > 0) setup.load = load;
  setup.settle_s = spec.settle_s;
  setup.max_time_s = 3600;
  auto started = ProgramRunner::start(**session, program, setup);
  if (!started) return Error{where(path, c, cycle) + ": " + started.error()};
  ProgramRunner& runner = started.value();
  StepOutput out;
  while (runner.next(out)) {
    if (stop && stop->load(std::memory_order_relaxed))
      return Error{where(path, c, cycle) + format_text(": stopped at %.3f s simulated", out.elapsed_s)};
    if (cycle == 0) run.steps.push_back(out);
    if (recorder.full())
      return Error{
          where(path, c, cycle) +
          format_text(": the trace passed its budget of %g samples at %.3g s simulated (use a higher "
                      "speed, or measurement.trace \"ipo\")",
                      static_cast<double>(FineRecorder::kMaxSamples), out.elapsed_s)};
  }
  run.result = runner.result();
  if (!run.result.ok) return Error{failure_text(where(path, c, cycle), run.result)};
  return run;
}

namespace {

constexpr double kMm = 1000;

nlohmann::json mm3(const Vec3& v) {
  return {v.x() * kMm, v.y() * kMm, v.z() * kMm};
}
nlohmann::json deg3(const Vec3& v) {
  return {v.x() / kDegToRad, v.y() / kDegToRad, v.z() / kDegToRad};
}
nlohmann::json vec(const VecX& v, double scale = 1) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v[i] * scale);
  return j;
}

nlohmann::json axes_json(const RobotModel& m, const AxisStats& a) {
  VecX limit(m.nq);
  for (int i = 0; i < m.nq; ++i) limit[i] = m.drives[i].motor_torque_max;
  return {{"peak_motor_torque_Nm", vec(a.peak_torque)},
          {"peak_motor_torque_pct", vec(a.peak_torque.cwiseQuotient(limit), 100)},
          {"time_at_torque_limit_s", vec(a.time_at_limit)},
          {"peak_following_error_deg", vec(a.peak_following_error, 1 / kDegToRad)}};
}

// The worst over cycles of each axis's figures.
AxisStats worst_axes(const std::vector<CycleRun>& cycles, int m0, int m1, int nq) {
  AxisStats w{VecX::Zero(nq), VecX::Zero(nq), VecX::Zero(nq)};
  for (const CycleRun& c : cycles) {
    const auto [a, b] = c.trace.range(m0, m1);
    const AxisStats s = axis_stats(c.trace, a, b, nq);
    w.peak_torque = w.peak_torque.cwiseMax(s.peak_torque);
    w.time_at_limit = w.time_at_limit.cwiseMax(s.time_at_limit);
    w.peak_following_error = w.peak_following_error.cwiseMax(s.peak_following_error);
  }
  return w;
}

// The stop at `target` over samples of motions [m0, m1]: the mean of each figure over cycles.
nlohmann::json stop_json(const std::string& name, int motion, const Vec3& target,
                         const std::vector<CycleRun>& cycles, int m0, int m1,
                         const std::vector<double>& t_command, double band, double* t_settled) {
  std::vector<double> err, stab, after, over, length;
  bool settled = true;
  for (size_t k = 0; k < cycles.size(); ++k) {
    const auto [a, b] = cycles[k].trace.range(m0, m1);
    const StopStats s = stop_stats(target, cycles[k].trace, a, b, t_command[k], band);
    err.push_back(s.error), stab.push_back(s.stabilisation_time), after.push_back(s.settle_after_command);
    over.push_back(s.overshoot), length.push_back(s.path_length);
    settled = settled && s.settled;
    if (t_settled) t_settled[k] = s.t_stay;
  }
  return {{"name", name},
          {"motion", motion},
          {"error_mm", mean_of(err) * kMm},
          {"stabilisation_time_s", mean_of(stab)},
          {"settle_after_command_s", mean_of(after)},
          {"overshoot_mm", mean_of(over) * kMm},
          {"stabilisation_path_mm", mean_of(length) * kMm},
          {"settled", settled}};
}

// [s] of each cycle: when the command first runs motion m.
std::vector<double> start_of(const std::vector<CycleRun>& cycles, int m) {
  std::vector<double> t;
  for (const CycleRun& c : cycles) {
    const auto [a, b] = c.trace.range(m, m);
    t.push_back(a < b ? c.trace.t[a] : 0);
  }
  return t;
}

void evaluate_poses(const Spec& spec, const TestPath& path, const std::vector<CycleRun>& cycles,
                    nlohmann::json& out, std::vector<double>& t_settled) {
  nlohmann::json poses = nlohmann::json::array(), stops = nlohmann::json::array();
  for (const Pose& p : path.poses) {
    std::vector<Vec3> attained, ori;
    const std::vector<double> t_cmd =
        start_of(cycles, p.motion + 1);  // the WAIT begins: the command is there
    for (size_t k = 0; k < cycles.size(); ++k) {
      const auto [a, b] = cycles[k].trace.range(p.motion, p.motion + 1);
      const StopStats s = stop_stats(p.p, cycles[k].trace, a, b, t_cmd[k], spec.band_m);
      attained.push_back(s.p_final);
      ori.push_back(b > a ? cycles[k].trace.ori_dev[b - 1] : Vec3::Zero());
    }
    const PoseStats s = pose_stats(p.p, attained, ori);
    poses.push_back({{"name", p.name},
                     {"motion", p.motion},
                     {"AP_mm", s.AP_p * kMm},
                     {"AP_xyz_mm", mm3(s.AP_xyz)},
                     {"RP_mm", s.RP_l * kMm},
                     {"AP_abc_deg", deg3(s.AP_abc)},
                     {"RP_abc_deg", deg3(s.RP_abc)}});
    stops.push_back(stop_json(p.name, p.motion, p.p, cycles, p.motion, p.motion + 1, t_cmd, spec.band_m,
                              &p == &path.poses.back() ? t_settled.data() : nullptr));
  }
  out["poses"] = poses;
  out["stops"] = stops;
}

void evaluate_sections(const Spec& spec, const TestPath& path, const Condition& c,
                       const std::vector<CycleRun>& cycles, nlohmann::json& out,
                       std::vector<double>& t_settled) {
  std::vector<const FineTrace*> traces;
  for (const CycleRun& r : cycles) traces.push_back(&r.trace);
  const RobotModel& m = *spec.model;
  const double v_c = condition_params(spec, c).vel_cp;
  nlohmann::json sections = nlohmann::json::array(), corners = nlohmann::json::array();
  for (const Section& s : path.sections) {
    const PathStats p = path_stats(s, traces);
    std::vector<Cruise> speeds;
    for (const FineTrace* t : traces) {
      const auto [a, b] = t->range(s.motion, s.motion);
      speeds.push_back(cruise_speeds(*t, a, b));
    }
    const VelocityStats v = velocity_stats(v_c, speeds);
    const auto [a, b] = traces[0]->range(s.motion, s.motion);
    nlohmann::json j = {{"motion", s.motion},
                        {"name", s.name},
                        {"kind", s.kind == Section::Kind::Line ? "line" : "arc"},
                        {"length_mm", s.length() * kMm},
                        {"t_start_s", a < b ? traces[0]->t[a] : 0},
                        {"t_end_s", a < b ? traces[0]->t[b - 1] : 0},
                        {"AT_p_mm", p.AT_p * kMm},
                        {"RT_p_mm", p.RT_p * kMm},
                        {"AT_abc_deg", deg3(p.AT_abc)},
                        {"RT_abc_deg", deg3(p.RT_abc)},
                        {"points", p.points},
                        {"points_in_flyby", p.excluded},
                        {"points_missed", p.missed},
                        {"velocity",
                         {{"v_c_m_s", v.v_c},
                          {"v_cmd_m_s", v.v_cmd},
                          {"v_mean_m_s", v.v_mean},
                          {"AV_pct", v.AV_pct},
                          {"RV_pct", v.RV_pct},
                          {"FV_mm_s", v.FV * kMm},
                          {"samples", v.samples}}},
                        {"axes", axes_json(m, worst_axes(cycles, s.motion, s.motion, m.nq))}};
    if (s.kind == Section::Kind::Arc) {
      j["radius_mm"] = s.radius * kMm;
      j["radius_min_mm"] = p.radius_min * kMm;
      j["radius_max_mm"] = p.radius_max * kMm;
    }
    if (v.samples == 0) j["velocity"]["note"] = "no constant-speed part: no AV/RV/FV";
    sections.push_back(j);
  }
  for (size_t k = 0; k < path.junctions.size(); ++k) {
    const Junction& jn = path.junctions[k];
    const double window =
        std::min({0.5 * path.sections[k].length(), 0.5 * path.sections[k + 1].length(), 0.05});
    std::vector<double> cr, co, spl, dev;
    bool spl_settled = true;
    for (const FineTrace* t : traces) {
      const CornerStats s = corner_stats(jn, path.sections[k], path.sections[k + 1], *t, window, spec.band_m);
      cr.push_back(s.CR), co.push_back(s.CO), spl.push_back(s.SPL), dev.push_back(s.deviation);
      spl_settled = spl_settled && s.SPL_settled;
    }
    nlohmann::json j = {{"after_motion", jn.motion},
                        {"kind", jn.kind},
                        {"turn_deg", jn.turn_rad / kDegToRad},
                        {"corner", jn.corner()},
                        {"point_m", {jn.E.x(), jn.E.y(), jn.E.z()}},
                        {"window_mm", window * kMm},
                        {"deviation_mm", mean_of(dev) * kMm}};
    if (jn.corner()) {
      j["CR_mm"] = mean_of(cr) * kMm, j["CO_mm"] = mean_of(co) * kMm, j["SPL_mm"] = mean_of(spl) * kMm;
      j["SPL_settled"] = spl_settled;  // false: still off the band at the section's end (SPL a lower bound)
    }
    corners.push_back(j);
  }
  out["sections"] = sections;
  out["corners"] = corners;
  const Section& last = path.sections.back();
  std::vector<double> t_cmd;
  for (const CycleRun& r : cycles) t_cmd.push_back(r.result.cycle_time_s);
  out["stops"] =
      nlohmann::json::array({stop_json("end of " + last.name, last.motion, last.end, cycles, last.motion,
                                       last.motion, t_cmd, spec.band_m, t_settled.data())});
}

}  // namespace

nlohmann::json evaluate(const Spec& spec, const TestPath& path, const Condition& c,
                        const std::vector<CycleRun>& cycles) {
  const Variation& v = spec.variation;
  nlohmann::json out = {
      {"test", path.name},
      {"condition",
       {{"label", c.label()},
        {"speed_pct", c.speed * 100},
        {"vel_cp_m_s", condition_params(spec, c).vel_cp},
        {"load_pct", c.load * 100},
        {"load_kg", spec.rated_load.mass * c.load},
        {"planner", std::string(to_string(c.planner))},
        {"flyby", std::string(to_string(c.flyby))},
        {"dynamics", std::string(to_string(c.dynamics))}}},
      {"cycles", cycles.size()},
      {"repeatability",
       v.on() ? format_text("seeded variation: friction ±%g %%, payload ±%g %%, measurement noise σ %g mm",
                            v.friction * 100, v.payload * 100, v.noise_m * kMm) +
                    format_text(", start scatter ±%g deg", v.start_scatter_rad / kDegToRad)
              : "off: every cycle is the same deterministic run, so RP = RT = RV = 0 by construction"}};
  std::vector<double> t_settled(cycles.size(), 0), t_end;
  for (const CycleRun& r : cycles) t_end.push_back(r.result.cycle_time_s);
  if (!path.poses.empty()) {
    evaluate_poses(spec, path, cycles, out, t_settled);
    t_end = start_of(cycles, path.poses.back().motion + 1);  // the cycle ends at P1, before its dwell
  } else {
    evaluate_sections(spec, path, c, cycles, out, t_settled);
  }
  // Settled: inside the band for good, and not before the command is there (it may enter the band earlier).
  for (size_t k = 0; k < cycles.size(); ++k) t_settled[k] = std::max(t_settled[k], t_end[k]);
  out["cycle_time_s"] = mean_of(t_end);
  out["cycle_time_settled_s"] = mean_of(t_settled);
  out["axes"] = axes_json(*spec.model, worst_axes(cycles, 0, 1 << 30, spec.model->nq));
  nlohmann::json messages = nlohmann::json::array();
  for (const RcsMessage& msg : cycles.front().result.messages)
    messages.push_back({{"code", static_cast<int>(msg.code)}, {"motion", msg.motion}, {"text", msg.text}});
  out["messages"] = messages;
  return out;
}

}  // namespace rds::iso
