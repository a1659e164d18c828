// rds plan: run a robot program through the RCS interpolator; JSON summary (timing per motion, messages, how
// much of each joint limit is used) and the command trajectory at the IPO cycle as CSV.
#include <fstream>
#include <memory>

#include "client_cpp/cli/cli_util.hpp"
#include "client_cpp/cli/commands.hpp"
#include "client_cpp/cli/svg_plot.hpp"
#include "sim/core/pose.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/interpolator.hpp"
#include "sim/rcs/program_json.hpp"
#include "sim/rcs/validate_motion.hpp"

namespace rds::cli {
namespace {

struct Args {
  std::string model, program, planner, out, svg;
  double override_pct = 0;  // 0: the program's
  bool strict = false;
};

void write_csv(const std::string& path, const RobotModel& m, const std::vector<IpoSample>& samples) {
  OutputFile file(path, "--out");
  std::ostream& csv = *file;
  csv.precision(12);
  csv << "t";
  for (const char* name : {"q_cmd", "qd_cmd", "qdd_cmd"})
    for (int i = 1; i <= m.nq; ++i) csv << "," << name << i;
  csv << ",x,y,z,A,B,C,motion\n";  // motion: 1-based; a blend's samples: the motion it leads into
  for (const IpoSample& s : samples) {
    csv << s.t;
    for (const VecX* v : {&s.q, &s.qd, &s.qdd})
      for (int i = 0; i < m.nq; ++i) csv << "," << (*v)[i];
    const Vec3 p = s.X_WT.translation(), abc = abc_deg_from_pose(s.X_WT);
    csv << "," << p.x() << "," << p.y() << "," << p.z() << "," << abc.x() << "," << abc.y() << "," << abc.z()
        << "," << s.motion << "\n";
  }
  file.close();
}

nlohmann::json limit_json(const RobotModel& m, const std::vector<IpoSample>& samples, double ipo,
                          bool smooth) {
  const LimitUse u = limit_use(m, samples, ipo, smooth);
  nlohmann::json axes = nlohmann::json::array();
  for (int i = 0; i < m.nq; ++i) {
    nlohmann::json axis = {
        {"axis", m.joint_names[i]}, {"velocity", u.v_axis[i]}, {"acceleration", u.a_axis[i]}};
    if (smooth) axis["jerk"] = u.j_axis[i];
    axes.push_back(axis);
  }
  return axes;
}

// Top and side view of the command TCP path with the programmed points, path speed, joint velocities and
// accelerations over their limits.
void write_svg(const std::string& path, const RobotModel& m, const Program& program, const PlanResult& r,
               const std::string& title) {
  PlotSeries top{"", {}, {}}, side{"", {}, {}}, speed{"", {}, {}};
  std::vector<PlotSeries> vel(m.nq), acc(m.nq);
  const double ipo = program.settings.ipo_cycle;
  for (size_t k = 0; k < r.samples.size(); ++k) {
    const IpoSample& s = r.samples[k];
    const Vec3 p = s.X_WT.translation();
    top.x.push_back(p.x()), top.y.push_back(p.y());
    side.x.push_back(p.x()), side.y.push_back(p.z());
    if (k > 0 && k + 1 < r.samples.size()) {
      speed.x.push_back(s.t);
      speed.y.push_back((r.samples[k + 1].X_WT.translation() - r.samples[k - 1].X_WT.translation()).norm() /
                        (2 * ipo));
    }
    for (int i = 0; i < m.nq; ++i) {
      vel[i].x.push_back(s.t), vel[i].y.push_back(s.qd[i] / m.limits[i].qd_max);
      acc[i].x.push_back(s.t), acc[i].y.push_back(s.qdd[i] / m.limits[i].qdd_max);
    }
  }
  for (int i = 0; i < m.nq; ++i) {
    vel[i].label = acc[i].label = m.joint_names[i];
    vel[i].color = acc[i].color = plot_color(i);
  }
  std::vector<PlotMarker> top_points, side_points;
  for (size_t i = 0; i < program.motions.size() && i < r.timing.size(); ++i) {
    const Target& t = program.motions[i].target;
    if (program.motions[i].type == MotionType::Wait || (!t.X_WT && !t.q)) continue;
    const Vec3 p = t.X_WT ? Vec3(t.X_WT->translation()) : Vec3(tcp_in_world(m, *t.q).translation());
    const std::string label = "P" + std::to_string(i + 1) + (r.timing[i].flyby ? " (fly-by)" : "");
    top_points.push_back({p.x(), p.y(), label});
    side_points.push_back({p.x(), p.z(), label});
  }
  std::vector<PlotPanel> panels = {
      {"TCP path, top view", "x [m]", "y [m]", {top}, top_points, {}, true},
      {"TCP path, side view", "x [m]", "z [m]", {side}, side_points, {}, true},
      {"TCP path speed", "t [s]", "|v| [m/s]", {speed}, {}, {}, false},
      {"joint velocity / its limit", "t [s]", "qd / qd_max", vel, {}, {-1, 1}, false},
      {"joint acceleration / its limit", "t [s]", "qdd / qdd_max", acc, {}, {-1, 1}, false},
  };
  write_text_file(path, "--svg", svg_figure(title, panels));
}

void run_plan(const Args& a) {
  const RobotModelPtr m = load_model_or_throw(a.model);
  auto loaded = load_program(a.program, *m);
  if (!loaded) throw UsageError(loaded.error());
  Program program = std::move(loaded).value();
  if (!a.planner.empty())
    for (MotionSpec& s : program.motions) s.speeds.planner = *value_in(kProfileKindNames, a.planner);
  if (a.override_pct != 0) program.settings.override_speed = a.override_pct / 100;
  if (a.strict) program.settings.strict = true;
  if (auto bad = validate_settings(program.settings)) throw UsageError("--override: " + bad->what);
  const PlanResult r = plan_program(m, program);
  nlohmann::json motions = nlohmann::json::array(), messages = nlohmann::json::array();
  for (const MotionTiming& t : r.timing)
    motions.push_back({{"index", t.index},
                       {"type", to_string(program.motions[t.index - 1].type)},
                       {"start_s", t.start_s},
                       {"end_s", t.end_s},
                       {"flyby", t.flyby}});
  for (const RcsMessage& msg : r.messages) messages.push_back(message_json(msg));
  bool smooth = true;
  for (const MotionSpec& s : program.motions) smooth &= s.speeds.planner == ProfileKind::Smooth;
  nlohmann::json out = {{"ok", r.ok},
                        {"duration_s", r.duration()},
                        {"ipo_cycle_s", program.settings.ipo_cycle},
                        {"samples", r.samples.size()},
                        {"motions", motions},
                        {"messages", messages},
                        {"limit_use", limit_json(*m, r.samples, program.settings.ipo_cycle, smooth)}};
  if (!a.out.empty()) {
    write_csv(a.out, *m, r.samples);
    out["trajectory"] = a.out;
  }
  if (!a.svg.empty()) {
    write_svg(a.svg, *m, program, r,
              "rds plan: " + a.program + " (" + (smooth ? "smooth" : "ramp/mixed") + ")");
    out["plot"] = a.svg;
  }
  print_json(out);
  if (!r.ok) throw std::runtime_error(refusal_text(a.program, r.messages) + " (planned up to that motion)");
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("plan", "run a robot program through the RCS interpolator");
  sub->add_option("--model", a->model, "robot model file")->required();
  sub->add_option("--program", a->program, "robot program file (docs/program-format.md)")->required();
  sub->add_option("--planner", a->planner, "smooth or ramp for every motion (default: the program's)")
      ->check(CLI::IsMember({"smooth", "ramp"}));
  sub->add_option("--override", a->override_pct, "speed override [%], [1, 100] (default: the program's)")
      ->check(CLI::Range(1.0, 100.0));
  sub->add_flag("--strict", a->strict, "refuse instead of adapting (no speed lowering or fly-by fallback)");
  sub->add_option("--out", a->out,
                  "CSV: t, q_cmd, qd_cmd, qdd_cmd per axis, x, y, z [m], A, B, C [deg], motion");
  sub->add_option("--svg", a->svg,
                  "plot: TCP path (top, side), path speed, joint velocities and accelerations");
  sub->callback([a] { run_plan(*a); });
}

}  // namespace rds::cli
