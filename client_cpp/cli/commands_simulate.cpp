// rds simulate: a robot program through the virtual controller session, with the service calls an OLP
// front-end makes (SET_INITIAL_POSITION, SET_NEXT_TARGET on "need more data" or "final step", GET_NEXT_STEP
// per IPO cycle); JSON summary of how the simulated robot really moved, CSV trace per IPO step.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "client_cpp/cli/cli_util.hpp"
#include "client_cpp/cli/commands.hpp"
#include "client_cpp/cli/sim_report.hpp"
#include "sim/dynamics/dynamics_data.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/program_json.hpp"
#include "sim/session/session.hpp"

namespace rds::cli {
namespace {

struct Args {
  std::string model, program, planner, dynamics = "ode", out, svg, accuracy = "ipo";
  double payload_kg = 0, settle_s = 0.5, substep_s = SessionOptions{}.substep_max, max_time_s = 3600;
  bool feedforward = true;
};

void csv_header(std::ostream& csv, int n) {
  csv << "t";
  for (const char* name : {"q_cmd", "q_act", "qd_act", "tau_motor"})
    for (int i = 1; i <= n; ++i) csv << "," << name << i;
  csv << ",tcp_cmd_x,tcp_cmd_y,tcp_cmd_z,tcp_act_x,tcp_act_y,tcp_act_z,status\n";
}

void csv_row(std::ostream& csv, const StepOutput& o) {
  csv << o.elapsed_s;
  for (const VecX* v : {&o.q_cmd, &o.q_act, &o.qd_act, &o.tau_motor})
    for (Eigen::Index i = 0; i < v->size(); ++i) csv << "," << (*v)[i];
  const Vec3 c = o.X_cmd.translation(), a = o.X_act.translation();
  csv << "," << c.x() << "," << c.y() << "," << c.z() << "," << a.x() << "," << a.y() << "," << a.z() << ","
      << rrs_status_name(o.status) << "\n";
}

constexpr double kPathWindowS = 2.0;

// "puma560: puma_corner.json", the start of a plot's title.
std::string plot_title(const RobotModel& m, const Args& a) {
  return m.name + ": " + a.program.substr(a.program.rfind('/') + 1);
}  // [s] how far along the command path the nearest point is searched

// One run of the program with `planner` ("": the program's own); the summary. `failure` says why it stopped
// early ("" when it ran to the end), located in the program file.
nlohmann::json simulate_once(const RobotModelPtr& m, Program program, const Args& a,
                             const std::string& planner, const std::string& csv_path,
                             const std::string& svg_path, SimTrace& trace, std::string& failure) {
  if (!planner.empty())
    for (MotionSpec& s : program.motions)
      s.speeds.planner = planner == "ramp" ? ProfileKind::Ramp : ProfileKind::Smooth;
  SessionOptions options;
  options.dynamics = a.dynamics;
  options.planner = program.settings;
  options.velocity_feedforward = a.feedforward;
  options.substep_max = a.substep_s;
  auto opened = Session::initialize(m, options);
  if (!opened) throw UsageError(opened.error());
  Session& s = *opened.value();
  if (a.payload_kg > 0) {  // a point mass at the TCP (its range checked in run_simulate)
    Payload p;
    p.mass = a.payload_kg;
    p.com = m->tool.translation();
    if (s.set_payload(p) != RrsStatus::Ok) throw UsageError("--payload-kg: " + s.get_message()->text);
  }
  const PointAccuracy accuracy = a.accuracy == "fine"     ? PointAccuracy::Fine
                                 : a.accuracy == "coarse" ? PointAccuracy::Coarse
                                                          : PointAccuracy::Ipo;
  if (s.select_point_accuracy(accuracy) != RrsStatus::Ok) throw UsageError(s.get_message()->text);
  if (s.set_initial_position(program.q_start) != RrsStatus::Ok) throw UsageError(s.get_message()->text);
  std::optional<OutputFile> csv_file;
  if (!csv_path.empty()) {
    csv_file.emplace(csv_path, "--out");
    (**csv_file).precision(12);
    csv_header(**csv_file, m->nq);
  }
  double cycle_time = 0;
  size_t next = 0;
  bool ok = true, done = false, finished = false;
  std::string over_budget;
  auto send = [&] {  // the OLP side: the next target, or the end of the program
    if (next < program.motions.size()) {
      ok = s.set_next_target(program.motions[next++]) == RrsStatus::Ok;
      return true;
    }
    s.finish_program();
    finished = true;
    return false;
  };
  send();
  StepOutput o;
  const int settle_steps = static_cast<int>(std::lround(a.settle_s / program.settings.ipo_cycle));
  int settled = 0;
  // Progress on a terminal: simulated time and motion, twice a second (long programs take a while).
  const bool tty = isatty(STDERR_FILENO);
  auto shown = std::chrono::steady_clock::now();
  while (ok && settled <= settle_steps) {
    if (tty && std::chrono::steady_clock::now() - shown > std::chrono::milliseconds(500)) {
      shown = std::chrono::steady_clock::now();
      std::fprintf(stderr, "\rsimulate%s%s: %.2f s simulated, motion %zu of %zu ", planner.empty() ? "" : " ",
                   planner.c_str(), o.elapsed_s, next, program.motions.size());
    }
    if (o.elapsed_s > a.max_time_s) {  // the work is bounded whatever the program holds
      over_budget =
          format_text("the simulation passed its budget of %g s simulated time (--max-time)", a.max_time_s);
      ok = false;
      break;
    }
    const RrsStatus st = s.get_next_step(o);
    if (st == RrsStatus::NeedMoreData) {
      if (finished) {  // the session asks for targets after the end of the program: never loop on it
        over_budget = "the session asked for more targets after FINISH_PROGRAM";
        ok = false;
        break;
      }
      send();
      continue;
    }
    if (static_cast<int>(st) < 0) {
      ok = false;
      break;
    }
    trace.add(o);
    if (csv_file) csv_row(**csv_file, o);
    if (st == RrsStatus::FinalStep && !done && !send()) {
      done = true;
      cycle_time = o.elapsed_s;
    }
    if (done) ++settled;  // then watch the robot settle on the last target
  }
  if (tty) std::fprintf(stderr, "\r%60s\r", "");
  if (csv_file) csv_file->close();
  nlohmann::json messages = nlohmann::json::array();
  std::vector<RcsMessage> all;
  while (auto msg = s.get_message()) {
    messages.push_back(message_json(*msg));
    all.push_back(*msg);
  }
  failure = ok ? "" : !over_budget.empty() ? a.program + ": " + over_budget : refusal_text(a.program, all);
  const std::vector<double> path = trace.path_deviation(kPathWindowS);
  nlohmann::json out = {
      {"ok", ok},
      {"dynamics", a.dynamics},
      {"cycle_time_s", cycle_time},
      {"simulated_s", o.elapsed_s},
      {"max_following_error", to_json(trace.max_following_error())},
      {"max_tcp_deviation_m", trace.max_tcp_deviation()},
      {"max_path_deviation_m", path.empty() ? 0.0 : *std::max_element(path.begin(), path.end())},
      {"max_motor_torque", to_json(trace.max_motor_torque())},
      {"saturated_axes", axis_names(*m, trace.saturated())},
      {"axes_at_limit", axis_names(*m, trace.at_limit())},
      {"messages", messages}};
  if (!svg_path.empty()) {
    const std::string planned = planner.empty() ? "the program's planner" : planner + " planner";
    write_text_file(svg_path, "--svg",
                    trace.svg(plot_title(*m, a) + " (" + planned + ", " + a.dynamics + ")", kPathWindowS));
    out["plot"] = svg_path;
  }
  return out;
}

// "trace.csv" → "trace_smooth.csv" (both planners in one call).
std::string with_suffix(const std::string& path, const std::string& suffix) {
  const size_t dot = path.rfind('.'), slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + "_" + suffix;
  return path.substr(0, dot) + "_" + suffix + path.substr(dot);
}

void run_simulate(const Args& a) {
  const RobotModelPtr m = load_model_or_throw(a.model);
  auto loaded = load_program(a.program, *m);
  if (!loaded) throw UsageError(loaded.error());
  Payload payload;
  payload.mass = a.payload_kg;
  if (auto bad = validate_payload(payload)) throw UsageError("--payload-kg: " + *bad);
  if (!(a.settle_s >= 0) || a.settle_s > 60) throw UsageError("--settle: must be in [0, 60] s");
  if (const std::string bad = check_substep(loaded->settings.ipo_cycle, a.substep_s); !bad.empty())
    throw UsageError("--substep: " + bad);
  if (!(a.max_time_s > 0) || a.max_time_s > 1e6) throw UsageError("--max-time: must be in (0, 1e6] s");
  std::string failure;
  if (a.planner != "both") {
    SimTrace trace(*m);
    print_json(simulate_once(m, *loaded, a, a.planner, a.out, a.svg, trace, failure));
    if (!failure.empty()) throw std::runtime_error(failure);
    return;
  }
  // Side by side: every summary field as [smooth, ramp].
  nlohmann::json runs[2];
  const char* planners[2] = {"smooth", "ramp"};
  SimTrace traces[2] = {SimTrace(*m), SimTrace(*m)};
  std::string first_failure;
  for (int k = 0; k < 2; ++k) {
    runs[k] = simulate_once(m, *loaded, a, planners[k], a.out.empty() ? "" : with_suffix(a.out, planners[k]),
                            a.svg.empty() ? "" : with_suffix(a.svg, planners[k]), traces[k], failure);
    if (first_failure.empty() && !failure.empty())
      first_failure = std::string(planners[k]) + " planner: " + failure;
  }
  nlohmann::json out = {{"planner", {"smooth", "ramp"}}};
  for (auto it = runs[0].begin(); it != runs[0].end(); ++it) out[it.key()] = {it.value(), runs[1][it.key()]};
  if (!a.svg.empty()) {  // and the two in one figure, under the name given
    write_text_file(a.svg, "--svg",
                    SimTrace::svg_compare(plot_title(*m, a) + ", smooth vs ramp planner (" + a.dynamics + ")",
                                          traces[0], "smooth", traces[1], "ramp", kPathWindowS));
    out["comparison_plot"] = a.svg;
  }
  // One line per field, so the two columns can be read against each other (still valid JSON).
  std::string text = "{";
  for (auto it = out.begin(); it != out.end(); ++it)
    text += std::string(it == out.begin() ? "" : ",") + "\n  \"" + it.key() + "\": " + it.value().dump();
  if (const std::string bad = non_finite_field(out); !bad.empty())
    throw std::runtime_error("the result has a non-finite number at " + bad);
  std::cout << text << "\n}\n";
  if (!first_failure.empty()) throw std::runtime_error(first_failure);
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("simulate", "run a robot program through the virtual controller");
  sub->add_option("--model", a->model, "robot model file")->required();
  sub->add_option("--program", a->program, "robot program file (docs/program-format.md)")->required();
  sub->add_option(
         "--planner", a->planner,
         "smooth or ramp for every motion (default: the program's); both: run each, summaries side by "
         "side as [smooth, ramp], traces FILE_smooth.csv and FILE_ramp.csv")
      ->check(CLI::IsMember({"smooth", "ramp", "both"}));
  sub->add_option("--dynamics", a->dynamics, "ode (default), reference, or none (kinematic only)")
      ->check(CLI::IsMember({"ode", "reference", "none"}));
  sub->add_option("--payload-kg", a->payload_kg, "point mass at the TCP [kg] (default 0)");
  sub->add_option("--settle", a->settle_s,
                  "simulated time after the last target is commanded [s] (default 0.5)");
  sub->add_option("--substep", a->substep_s,
                  "largest control + dynamics step [s] (default 0.00025; 0.001 is 4x faster, less accurate: "
                  "docs/rrs-services.md)");
  sub->add_option("--max-time", a->max_time_s,
                  "budget: stop with an error after this much simulated time [s] (default 3600)");
  sub->add_flag("--velocity-feedforward,!--no-velocity-feedforward", a->feedforward,
                "the command velocity into the position loop (default on, as industrial controllers run; "
                "off: the paper's bare P-PI cascade, each axis trailing its command by q̇/K_PP)");
  sub->add_option("--point-accuracy", a->accuracy,
                  "when an exact stop is done: ipo (the command arrives; default), coarse or fine (the axes "
                  "also within 1e-3 / 1e-4 rad: the settling counts in the cycle time)")
      ->check(CLI::IsMember({"ipo", "coarse", "fine"}));
  sub->add_option("--svg", a->svg,
                  "plot: TCP path command vs simulated, distance from the path, following errors, motor "
                  "torques over their limits (both planners: FILE_smooth.svg, FILE_ramp.svg, and FILE the "
                  "two compared)");
  sub->add_option(
      "--out", a->out,
      "CSV per IPO step: t, q_cmd, q_act, qd_act, tau_motor per axis, tcp_cmd_x/y/z, tcp_act_x/y/z, status");
  sub->callback([a] { run_simulate(*a); });
}

}  // namespace rds::cli
