// The ISO 9283 runner (jobs/): the shipped Puma 560 spec's default grid (composite path, 3 speeds × 2 loads ×
// 2 planners × 2 fly-by modes, ODE) with --jobs 1 and 2, beside its peer: the same 24 programs run bare
// through the session and the program runner (what `rds simulate` does, no fine trace, no metrics) on as many
// threads. The difference is what tracing at the position-loop rate and the metrics cost. Target (issue #14):
// ≤ 60 s with 2 jobs on this machine.
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#include "jobs/iso_batch.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/fixtures/build_paths.hpp"

namespace {

const rds::iso::Spec& spec() {
  static const rds::iso::Spec s = [] {
    auto loaded = rds::iso::load_spec(rds::test::source_dir() + "/models/iso9283/puma560.json");
    if (!loaded) throw std::runtime_error(loaded.error());
    return *loaded;
  }();
  return s;
}

void set_counters(benchmark::State& state, double simulated, double runs) {
  state.counters["runs"] = runs;
  state.counters["simulated_s"] = simulated;
  state.counters["sim_per_wall"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_iso9283_default_grid(benchmark::State& state) {
  double simulated = 0, runs = 0;
  for (auto _ : state) {
    auto batch = rds::iso::run_spec(spec(), static_cast<int>(state.range(0)));
    if (!batch || batch->failed > 0) {
      state.SkipWithError("the grid failed");
      return;
    }
    simulated += batch->results["simulated_s"].get<double>();
    runs += static_cast<double>(batch->results["runs"].size());
  }
  set_counters(state, simulated, runs);
}
BENCHMARK(BM_iso9283_default_grid)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// Peer: the grid's programs, bare.
void BM_bare_programs_of_the_grid(benchmark::State& state) {
  const rds::iso::Spec& s = spec();
  auto cube = rds::iso::find_cube(s.model, s.cube);
  const rds::iso::TestPath path = rds::iso::make_test("composite", *cube);
  std::vector<std::pair<rds::Program, rds::iso::Condition>> programs;
  for (const rds::iso::Condition& c : s.grid()) {
    auto p = rds::parse_program(rds::iso::test_program(path, *cube, rds::iso::condition_params(s, c)).dump(),
                                "grid", *s.model);
    programs.emplace_back(*p, c);
  }
  double simulated = 0;
  for (auto _ : state) {
    std::atomic<size_t> next{0};
    std::atomic<long> cycles{0};
    auto worker = [&] {
      for (size_t i = next++; i < programs.size(); i = next++) {
        const auto& [program, c] = programs[i];
        rds::SessionOptions o;
        o.dynamics = c.dynamics;
        o.planner = program.settings;
        auto session = rds::Session::initialize(s.model, o);
        rds::RunSetup setup;
        rds::Payload load = s.rated_load;
        load.mass *= c.load, load.inertia *= c.load;
        setup.load = load;
        setup.settle_s = s.settle_s;
        auto runner = rds::ProgramRunner::start(**session, program, setup);
        rds::StepOutput out;
        long n = 0;
        while (runner.value().next(out)) ++n;
        cycles += n;
      }
    };
    std::vector<std::thread> threads;
    for (int k = 1; k < state.range(0); ++k) threads.emplace_back(worker);
    worker();
    for (auto& t : threads) t.join();
    simulated += static_cast<double>(cycles.load()) * programs.front().first.settings.ipo_cycle;
  }
  set_counters(state, simulated, static_cast<double>(programs.size()));
}
BENCHMARK(BM_bare_programs_of_the_grid)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
