#include "jobs/iso_batch.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <sstream>
#include <thread>

#include "sim/core/pose.hpp"
#include "sim/session/run_trace.hpp"

namespace rds::iso {
namespace {

nlohmann::json v3(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

nlohmann::json cube_json(const Cube& cube) {
  const Plane plane = test_plane(cube);
  nlohmann::json corners = nlohmann::json::object(), poses = nlohmann::json::object();
  for (int k = 1; k <= 8; ++k) corners[std::string("C").append(std::to_string(k))] = v3(cube.corner(k));
  const auto P = test_poses(cube);
  for (int k = 0; k < 5; ++k) poses[std::string("P").append(std::to_string(k + 1))] = v3(P[k]);
  return {{"centre_m", v3(cube.centre)},
          {"side_m", cube.side},
          {"tcp_abc_deg", v3(abc_from_rotation(cube.R_tool) / kDegToRad)},
          {"status", cube.status},
          {"corners_m", corners},
          {"plane",
           {{"name", "C1-C2-C7-C8"},
            {"origin_m", v3(plane.origin)},
            {"e_u", v3(plane.e_u)},
            {"e_w", v3(plane.e_w)},
            {"normal", v3(plane.normal)},
            {"size_m", {2 * plane.half_u, 2 * plane.half_w}}}},
          {"poses_m", poses}};
}

nlohmann::json path_json(const TestPath& p) {
  nlohmann::json sections = nlohmann::json::array(), junctions = nlohmann::json::array(),
                 poses = nlohmann::json::array();
  for (const Section& s : p.sections) {
    nlohmann::json j = {{"motion", s.motion},
                        {"name", s.name},
                        {"kind", s.kind == Section::Kind::Line ? "line" : "arc"},
                        {"start_m", v3(s.start)},
                        {"end_m", v3(s.end)},
                        {"length_m", s.length()}};
    if (s.kind == Section::Kind::Arc) {
      j["centre_m"] = v3(s.centre);
      j["via_m"] = v3(s.via());
      j["radius_m"] = s.radius;
      j["sweep_deg"] = s.sweep / kDegToRad;
    }
    sections.push_back(j);
  }
  for (const Junction& j : p.junctions)
    junctions.push_back({{"after_motion", j.motion},
                         {"kind", j.kind},
                         {"point_m", v3(j.E)},
                         {"turn_deg", j.turn_rad / kDegToRad}});
  for (const Pose& q : p.poses) poses.push_back({{"name", q.name}, {"motion", q.motion}, {"xyz_m", v3(q.p)}});
  nlohmann::json out = {{"name", p.name}, {"title", p.title}, {"start_m", v3(p.start)}};
  if (!p.sections.empty())
    out["length_m"] = p.length(), out["sections"] = sections, out["junctions"] = junctions;
  if (!p.poses.empty()) out["poses"] = poses;
  return out;
}

nlohmann::json run_task(const Spec& spec, const Task& t, std::vector<CycleRun>& cycles, double& simulated,
                        const std::atomic<bool>* stop) {
  for (int k = 0; k < spec.cycles; ++k) {
    auto run = run_cycle(spec, *t.cube, *t.path, t.condition, k, stop);
    if (!run) {
      cycles.clear();
      return {{"test", t.path->name},
              {"condition", {{"label", t.condition.label()}}},
              {"ok", false},
              {"error", run.error()}};
    }
    simulated += run->result.simulated_s;
    cycles.push_back(std::move(run).value());
  }
  nlohmann::json j = evaluate(spec, *t.path, t.condition, cycles);
  j["ok"] = true;
  return j;
}

Expected<std::unique_ptr<Plan>> make_plan(const Spec& spec) {
  auto cube = find_cube(spec.model, spec.cube);
  if (!cube) return Error{spec.file + ": /cube: " + cube.error()};
  auto plan = std::make_unique<Plan>();
  plan->cube = *cube;
  for (const std::string& name : spec.tests) plan->paths.push_back(make_test(name, plan->cube));
  for (const TestPath& p : plan->paths)
    for (const Condition& c : spec.grid()) plan->tasks.push_back({plan->tasks.size(), &p, &plan->cube, c});
  plan->header = {{"format", "rds-iso9283-results/1"},
                  {"spec", spec.file},
                  {"name", spec.name},
                  {"model", spec.model->name},
                  {"model_file", spec.model_file},
                  {"cube", cube_json(plan->cube)},
                  {"tests", nlohmann::json::array()}};
  for (const TestPath& p : plan->paths) plan->header["tests"].push_back(path_json(p));
  return plan;
}

Batch assemble(const Plan& plan, std::vector<nlohmann::json> runs, double wall_s, double simulated_s,
               int jobs) {
  Batch batch;
  batch.results = plan.header;
  batch.results["runs"] = nlohmann::json::array();
  for (nlohmann::json& r : runs) {
    batch.failed += r.value("ok", false) ? 0 : 1;
    batch.results["runs"].push_back(std::move(r));
  }
  batch.results["wall_s"] = wall_s;
  batch.results["simulated_s"] = simulated_s;
  batch.results["jobs"] = std::max(1, jobs);
  return batch;
}

std::string run_stem(const Task& t) {
  std::string label = t.condition.label();
  std::replace(label.begin(), label.end(), ' ', '_');
  return std::to_string(t.index + 1) + "_" + t.path->name + "_" + label;
}

std::string trace_csv(const Spec& spec, const CycleRun& cycle) {
  std::ostringstream csv;
  csv.precision(12);
  csv_header(csv, spec.model->nq);
  for (const StepOutput& o : cycle.steps) csv_row(csv, o);
  return csv.str();
}

std::vector<std::pair<std::string, std::string>> run_files(const Spec& spec, const Task& t,
                                                           const CycleRun& first_cycle) {
  const std::string stem = run_stem(t);
  return {{std::string("programs/").append(stem).append(".json"), first_cycle.program + "\n"},
          {std::string("traces/").append(stem).append(".csv"), trace_csv(spec, first_cycle)}};
}

Expected<Batch> run_spec(const Spec& spec, int jobs, const TaskDone& done, const Progress& progress) {
  auto planned = make_plan(spec);
  if (!planned) return Error{planned.error()};
  const std::vector<Task>& tasks = (*planned)->tasks;
  std::vector<nlohmann::json> runs(tasks.size());
  std::atomic<size_t> next{0};
  std::mutex mutex;  // done/progress callbacks and the totals
  size_t finished = 0;
  std::exception_ptr failure;
  double simulated_total = 0;
  const auto start = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (size_t i = next++; i < tasks.size(); i = next++) {
      std::vector<CycleRun> cycles;
      double simulated = 0;
      nlohmann::json r = run_task(spec, tasks[i], cycles, simulated);
      const std::lock_guard<std::mutex> lock(mutex);
      try {  // the caller's (writing files) may throw: rethrown on the calling thread
        if (done && !failure) done(tasks[i], cycles, r);
      } catch (...) {
        failure = std::current_exception();
      }
      runs[i] = std::move(r);
      simulated_total += simulated;
      if (progress) progress(++finished, tasks.size(), simulated_total);
    }
  };
  std::vector<std::thread> threads;
  for (int k = 1; k < std::max(1, jobs); ++k) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return assemble(**planned, std::move(runs), wall, simulated_total, jobs);
}

}  // namespace rds::iso
