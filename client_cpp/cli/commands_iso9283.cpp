// rds iso9283: ISO 9283 accuracy tests in this process (docs/iso9283.md). `plan` shows the test geometry it
// would use — the cube, the plane, the poses, the test paths — and writes the paths as robot programs.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "client_cpp/cli/cli_util.hpp"
#include "client_cpp/cli/commands.hpp"
#include "client_cpp/cli/sim_report.hpp"
#include "client_cpp/cli/svg_plot.hpp"
#include "jobs/iso_batch.hpp"
#include "jobs/iso_report.hpp"
#include "sim/core/pose.hpp"

namespace rds::cli {
namespace {

struct PlanArgs {
  std::string model, centre, side, abc = "0,0,180", programs, svg;
};

// The test paths drawn in the plane's (u, w) [mm]: the composite path with its sections numbered, the line
// and the circles, the poses; each on the plane's outline.
std::string plan_svg(const RobotModel& m, const iso::Cube& cube, const std::vector<iso::TestPath>& paths) {
  const iso::Plane plane = iso::test_plane(cube);
  const auto uw = [&](const Vec3& p, std::vector<double>& u, std::vector<double>& w) {
    u.push_back((p - plane.origin).dot(plane.e_u) * 1000),
        w.push_back((p - plane.origin).dot(plane.e_w) * 1000);
  };
  const auto outline = [&] {
    PlotSeries o;
    o.color = "#bbbbbb";
    o.dashed = true;
    const double hu = plane.half_u * 1000, hw = plane.half_w * 1000;
    o.x = {-hu, hu, hu, -hu, -hu}, o.y = {-hw, -hw, hw, hw, -hw};
    return o;
  };
  const auto drawn = [&](const iso::TestPath& p, int color) {
    PlotSeries s;
    s.label = p.name;
    s.color = plot_color(color);
    uw(p.start, s.x, s.y);
    for (const iso::Section& sec : p.sections)
      for (int k = 1; k <= (sec.kind == iso::Section::Kind::Line ? 1 : 60); ++k)
        uw(sec.point(sec.length() * k / (sec.kind == iso::Section::Kind::Line ? 1 : 60)), s.x, s.y);
    return s;
  };
  std::vector<PlotPanel> panels(3);
  for (PlotPanel& p : panels)
    p.x_label = "u [mm]", p.y_label = "w [mm]", p.equal_aspect = true, p.series = {outline()};
  panels[0].title = "composite path: motion numbers at each section's middle";
  panels[1].title = "line P2 → P4, large and small circle about P1";
  panels[2].title = "poses P1..P5 (cycle P1 → P5 → P4 → P3 → P2 → P1)";
  int color = 0;
  for (const iso::TestPath& p : paths) {
    if (p.name == "composite") {
      panels[0].series.push_back(drawn(p, 0));
      for (const iso::Section& s : p.sections) {
        std::vector<double> u, w;
        uw(s.point(s.length() / 2), u, w);
        panels[0].markers.push_back({u[0], w[0], std::to_string(s.motion)});
      }
    } else if (p.name == "poses") {
      for (const iso::Pose& q : p.poses) {
        std::vector<double> u, w;
        uw(q.p, u, w);
        panels[2].markers.push_back({u[0], w[0], q.name});
      }
    } else {
      panels[1].series.push_back(drawn(p, ++color));
    }
  }
  return svg_figure(m.name + ": ISO 9283 test paths in the plane C1-C2-C7-C8 (cube side " +
                        std::to_string(static_cast<int>(std::lround(cube.side * 1000))) + " mm)",
                    panels, 3);
}

struct RunArgs {
  std::string spec, out = "iso9283";
  int jobs = 1;
};

// "[#######.......] 12/24 runs, 181 s simulated, 9 s" on one line of a terminal.
void show_progress(size_t done, size_t total, double simulated, double wall) {
  std::fprintf(stderr, "\r%s %zu/%zu runs, %.0f s simulated, %.0f s ", progress_bar(done, total).c_str(),
               done, total, simulated, wall);
}

void run_spec_cli(const RunArgs& a) {
  auto spec = iso::load_spec(a.spec);
  if (!spec) throw UsageError(spec.error());
  if (a.jobs < 1 || a.jobs > 256) throw UsageError("--jobs: must be in [1, 256]");
  std::filesystem::create_directories(a.out + "/traces");
  std::filesystem::create_directories(a.out + "/programs");
  const bool tty = isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  std::vector<nlohmann::json> plots;
  auto done = [&](const iso::Task& t, const std::vector<iso::CycleRun>& cycles, const nlohmann::json&) {
    if (plots.size() <= t.index) plots.resize(t.index + 1);
    if (cycles.empty()) return;
    plots[t.index] = iso::report_run(*spec, *t.cube, *t.path, cycles.front());
    for (const auto& [name, data] : iso::run_files(*spec, t, cycles.front()))
      write_text_file(a.out + "/" + name, "--out", data);
  };
  auto progress = [&](size_t n, size_t total, double simulated) {
    if (tty)
      show_progress(n, total, simulated,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  };
  auto batch = iso::run_spec(*spec, a.jobs, done, progress);
  if (tty) std::fprintf(stderr, "\n");
  if (!batch) throw UsageError(batch.error());
  write_text_file(a.out + "/results.json", "--out", batch->results.dump(1) + "\n");
  plots.resize(batch->results["runs"].size());
  auto page = iso::report_html(batch->results, plots);
  if (!page) throw std::runtime_error(page.error());
  write_text_file(a.out + "/report.html", "--out", *page);
  const double wall = batch->results["wall_s"], simulated = batch->results["simulated_s"];
  nlohmann::json failures = nlohmann::json::array();
  for (const nlohmann::json& r : batch->results["runs"])
    if (!r.value("ok", false)) failures.push_back(r["error"]);
  print_json({{"results", a.out + "/results.json"},
              {"report", a.out + "/report.html"},
              {"traces", a.out + "/traces"},
              {"runs", batch->results["runs"].size()},
              {"failed", batch->failed},
              {"failures", failures},
              {"wall_s", wall},
              {"simulated_s", simulated},
              {"simulated_per_wall_s", wall > 0 ? simulated / wall : 0.0}});
  if (batch->failed > 0)
    throw std::runtime_error(std::to_string(batch->failed) + " of " +
                             std::to_string(batch->results["runs"].size()) + " runs failed (see failures)");
}

void run_plan(const PlanArgs& a) {
  const RobotModelPtr m = load_model_or_throw(a.model);
  iso::CubeSearch search;
  if (!a.centre.empty()) search.centre = parse_vec3(a.centre, "--centre");
  if (!a.side.empty()) search.side = parse_vector(a.side, "--side", 1)[0];
  search.abc_deg = parse_vec3(a.abc, "--abc");
  auto cube = iso::find_cube(m, search);
  if (!cube) throw std::runtime_error(a.model + ": " + cube.error());
  nlohmann::json tests = nlohmann::json::array();
  if (!a.programs.empty()) std::filesystem::create_directories(a.programs);
  for (const char* name : iso::kTestNames) {
    const iso::TestPath path = iso::make_test(name, *cube);
    nlohmann::json j = iso::path_json(path);
    if (!a.programs.empty()) {
      const std::string file = a.programs + "/" + name + ".json";
      write_text_file(file, "--programs", iso::test_program(path, *cube, {}).dump(2) + "\n");
      j["program"] = file;
    }
    tests.push_back(j);
  }
  nlohmann::json out = {{"model", m->name}, {"cube", iso::cube_json(*cube)}, {"tests", tests}};
  if (!a.svg.empty()) {
    std::vector<iso::TestPath> paths;
    for (const char* name : iso::kTestNames) paths.push_back(iso::make_test(name, *cube));
    write_text_file(a.svg, "--svg", plan_svg(*m, *cube, paths));
    out["plot"] = a.svg;
  }
  print_json(out);
}

}  // namespace

void add_iso9283_command(CLI::App& app) {
  CLI::App* iso = app.add_subcommand("iso9283", "ISO 9283 accuracy tests (docs/iso9283.md)");
  iso->require_subcommand(0, 1);
  auto r = std::make_shared<RunArgs>();
  iso->add_option("--spec", r->spec, "test spec (docs/iso9283.md): runs its grid in this process");
  iso->add_option("--out", r->out,
                  "output folder: results.json, traces/, programs/, report.html (default iso9283)");
  iso->add_option("--jobs", r->jobs, "runs in parallel (default 1)");
  auto p = std::make_shared<PlanArgs>();
  CLI::App* plan = iso->add_subcommand("plan", "the test cube, plane, poses and paths for a model");
  plan->add_option("--model", p->model, "robot model file")->required();
  plan->add_option("--centre", p->centre, "cube centre x,y,z [m] in the world (default: searched)");
  plan->add_option("--side", p->side, "cube side [m] (default: the largest that fits)");
  plan->add_option("--abc", p->abc, "TCP orientation A,B,C [deg] held at every test point (default 0,0,180)");
  plan->add_option("--programs", p->programs, "write each test path as a robot program DIR/<test>.json");
  plan->add_option("--svg", p->svg, "plot the test paths in the test plane");
  plan->callback([p] { run_plan(*p); });
  iso->callback([iso, plan, r] {
    if (plan->parsed()) return;
    if (r->spec.empty()) throw UsageError("iso9283: give --spec SPEC, or the subcommand plan");
    run_spec_cli(*r);
  });
}

}  // namespace rds::cli
