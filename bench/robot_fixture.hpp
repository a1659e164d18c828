#pragma once
// Shared set-up of the Google Benchmark binaries (STYLE.md §9, after Pinocchio's model-fixture.hpp).
// - The model loads once: --model=PATH, else $RDS_MODEL, else <source tree>/models/puma560.json.
// - Its MuJoCo twins (mujoco_arm.hpp, Euler and RK4) compile once. rds and MuJoCo are checked first to
//   compute the same numbers; above kEquivalenceTol the binary aborts, so every ratio is like for like.
// - RobotFixture rebuilds DynamicsData, mjData and a random state (fixed seed) in SetUp.
// - Every timed call sits behind an RDS_BENCH_NOINLINE wrapper and runs after a warm-up of kMinWarmUpS.
// - record_tail() times single calls after the loop (not in the mean) for the p99 and the worst case.
// - The reporter prints, after Google Benchmark's own lines, a Markdown table rds | MuJoCo | ratio | target.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <benchmark/benchmark.h>

#include "bench/mujoco_arm.hpp"
#include "sim/dynamics/dynamics_data.hpp"
#include "sim/dynamics/rnea.hpp"
#include "sim/model/load_model.hpp"
#include "tests/fixtures/build_paths.hpp"

#define RDS_BENCH_NOINLINE __attribute__((noinline))

namespace rds::bench {

inline constexpr double kMinWarmUpS = 3.0;       // STYLE §9 (Pinocchio's MinWarmUpTime(3.))
inline constexpr double kMinTimeS = 0.5;         // per repetition (Google Benchmark's default)
inline constexpr unsigned kSeed = 20261214;      // every run times the same states
inline constexpr int kEquivalenceStates = 200;   // random states of the start-up check
inline constexpr double kEquivalenceTol = 1e-6;  // abort above this max |rds − MuJoCo|
inline constexpr int kTailSamples = 5000;        // single-call timings per run for p99 / max
inline constexpr int kStepWarmUp = 500;          // steps to a typical state (MuJoCo's step_benchmark_test)
inline constexpr int kStepBatch = 50;            // steps between restores of that state

struct Environment {
  std::string model_path;
  RobotModelPtr model;
  std::unique_ptr<MujocoArm> euler;  // mj_step with MuJoCo's default semi-implicit Euler
  std::unique_ptr<MujocoArm> rk4;    // mj_step with RK4, the integrator of rds's reference step
};

inline Environment& environment() {
  static Environment env;
  return env;
}

// Removes --model=PATH from argv (before benchmark::Initialize sees it), loads the model and its twins.
inline void load_environment(int& argc, char** argv) {
  Environment& env = environment();
  env.model_path = rds::test::source_dir() + "/models/puma560.json";
  if (const char* from_env = std::getenv("RDS_MODEL"); from_env && *from_env) env.model_path = from_env;
  int kept = 1;
  for (int k = 1; k < argc; ++k) {
    if (std::strncmp(argv[k], "--model=", 8) == 0)
      env.model_path = argv[k] + 8;
    else
      argv[kept++] = argv[k];
  }
  argc = kept;
  auto loaded = load_model_file(env.model_path);
  if (!loaded) {
    std::fprintf(stderr, "%s\n", loaded.error().c_str());
    std::exit(2);
  }
  env.model = *loaded;
  env.euler = std::make_unique<MujocoArm>(*env.model, MujocoArmOptions{MjIntegrator::Euler});
  env.rk4 = std::make_unique<MujocoArm>(*env.model, MujocoArmOptions{MjIntegrator::Rk4});
}

// RobotFixture: per run a fresh DynamicsData, a fresh mjData for each MuJoCo twin and one random state.
class RobotFixture : public benchmark::Fixture {
 public:
  using benchmark::Fixture::SetUp;
  using benchmark::Fixture::TearDown;
  void SetUp(const benchmark::State&) override {
    const Environment& env = environment();
    model = env.model;
    data = std::make_unique<DynamicsData>(*model);
    frictionless = DynamicsOptions{};
    frictionless.friction = false;  // MuJoCo has no sign-switching Coulomb friction: compare the same physics
    std::mt19937 rng(kSeed);
    x = random_sample(*model, rng);
    mj = env.euler->model();
    mj_rk4 = env.rk4->model();
    d = mj_makeData(mj);
    d_rk4 = mj_makeData(mj_rk4);
    for (mjData* dd : {d, d_rk4}) {
      for (int i = 0; i < model->nq; ++i) {
        dd->qpos[i] = x.q[i];
        dd->qvel[i] = x.qd[i];
        dd->qacc[i] = x.qdd[i];
        dd->qfrc_applied[i] = x.tau[i];
      }
    }
  }
  void TearDown(const benchmark::State&) override {
    mj_deleteData(d);
    mj_deleteData(d_rk4);
    d = d_rk4 = nullptr;
    data.reset();
  }

  RobotModelPtr model;
  std::unique_ptr<DynamicsData> data;
  DynamicsOptions frictionless;
  JointSample x;
  const mjModel* mj = nullptr;
  const mjModel* mj_rk4 = nullptr;
  mjData* d = nullptr;
  mjData* d_rk4 = nullptr;
};

// Times `samples` single calls of op() (reset(k) runs untimed before call k) and stores the 99th percentile
// and the maximum, less the clock's own cost, as counters p99_ns and max_ns. Call it after the timed loop.
template <class Op, class Reset>
void record_tail(benchmark::State& state, Op&& op, Reset&& reset, int samples = kTailSamples) {
  using Clock = std::chrono::steady_clock;
  auto ns = [](Clock::duration t) { return std::chrono::duration<double, std::nano>(t).count(); };
  static const double overhead_ns = [&] {
    double best = 1e9;
    for (int k = 0; k < 1000; ++k) {
      const auto a = Clock::now();
      const auto b = Clock::now();
      best = std::min(best, ns(b - a));
    }
    return best;
  }();
  std::vector<double> t(samples);
  for (int k = 0; k < samples; ++k) {
    reset(k);
    const auto a = Clock::now();
    op();
    const auto b = Clock::now();
    t[k] = std::max(0.0, ns(b - a) - overhead_ns);
  }
  std::sort(t.begin(), t.end());
  state.counters["p99_ns"] = t[static_cast<size_t>(0.99 * (samples - 1))];
  state.counters["max_ns"] = t.back();
}
template <class Op>
void record_tail(benchmark::State& state, Op&& op) {
  record_tail(state, std::forward<Op>(op), [](int) {});
}

// --- mj_step benchmarks shared by bench_dynamics and bench_ode ---

inline RDS_BENCH_NOINLINE void call_mj_step(const mjModel* m, mjData* d) {
  mj_step(m, d);
}

// Steps start at the fixture's q with a tenth of its random q̇, so that the kStepWarmUp steps under
// gravity-holding torques (frictionless) stay a typical motion and do not run far out of the joint range.
inline VecX step_start_velocity(const JointSample& x) {
  return 0.1 * x.qd;
}

// The state a session step starts from: kStepWarmUp steps from the fixture's state under gravity torques.
struct SavedMjState {
  std::vector<double> qpos, qvel, qacc_warmstart;
  double time = 0;
  void save(const mjModel* m, const mjData* d) {
    qpos.assign(d->qpos, d->qpos + m->nq);
    qvel.assign(d->qvel, d->qvel + m->nv);
    qacc_warmstart.assign(d->qacc_warmstart, d->qacc_warmstart + m->nv);
    time = d->time;
  }
  void restore(const mjModel* m, mjData* d) const {
    mju_copy(d->qpos, qpos.data(), m->nq);
    mju_copy(d->qvel, qvel.data(), m->nv);
    mju_copy(d->qacc_warmstart, qacc_warmstart.data(), m->nv);
    d->time = time;
  }
};

inline void mj_step_benchmark(benchmark::State& state, RobotFixture& f, const mjModel* m, mjData* d) {
  const VecX& hold = gravity_torques(*f.model, *f.data, f.x.q);
  mju_copy(d->qfrc_applied, hold.data(), m->nv);
  const VecX qd0 = step_start_velocity(f.x);
  mju_copy(d->qvel, qd0.data(), m->nv);
  for (int k = 0; k < kStepWarmUp; ++k) mj_step(m, d);
  SavedMjState saved;
  saved.save(m, d);
  int k = 0;
  for (auto _ : state) {
    if (++k > kStepBatch) {
      saved.restore(m, d);
      k = 1;
    }
    call_mj_step(m, d);
    benchmark::ClobberMemory();
  }
  saved.restore(m, d);
  record_tail(
      state, [&] { call_mj_step(m, d); },
      [&](int j) {
        if (j % kStepBatch == 0) saved.restore(m, d);
      });
}

inline double max_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

// Unit, warm-up and a "max" aggregate (worst repetition) for every benchmark: ->Apply(configure).
// Google Benchmark 1.7.1 ignores a benchmark's MinWarmUpTime unless its MinTime is set too, hence
// MinTime, which makes --benchmark_min_time a no-op for these benchmarks.
inline void configure(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMicrosecond)
      ->MinTime(kMinTimeS)
      ->MinWarmUpTime(kMinWarmUpS)
      ->ComputeStatistics("max", max_of);
}

// One row of the summary table: an rds benchmark, its MuJoCo peer (or none) and the target.
struct Comparison {
  std::string operation;
  std::string rds;         // benchmark name (the part after "RobotFixture/")
  std::string mujoco;      // "" = no peer
  double max_ratio = NAN;  // target rds / MuJoCo ≤ max_ratio (NAN = none)
  double max_us = NAN;     // target rds mean ≤ max_us (NAN = none)
};

// Console output as usual (colour only on a terminal), then the table: means of the repetitions, p99 and
// max of single-call timings from the worst repetition.
class ComparisonReporter : public benchmark::ConsoleReporter {
 public:
  explicit ComparisonReporter(std::vector<Comparison> rows)
      : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular), rows_(std::move(rows)) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      std::string name = run.run_name.function_name;
      name = name.substr(name.find('/') + 1);
      const double us = run.GetAdjustedRealTime() * to_us(run.time_unit);
      Figures& f = figures_[name];
      auto counter = [&](const char* key) {
        const auto it = run.counters.find(key);
        return it == run.counters.end() ? NAN : it->second.value * 1e-3;
      };
      if (run.run_type == Run::RT_Iteration) {  // no repetitions: the single run is everything
        f.mean_us = us;
        f.p99_us = counter("p99_ns");
        f.max_us = counter("max_ns");
      } else if (run.aggregate_name == "mean") {
        f.mean_us = us;
      } else if (run.aggregate_name == "stddev") {
        f.stddev_us = us;
      } else if (run.aggregate_name == "max") {
        f.p99_us = counter("p99_ns");
        f.max_us = counter("max_ns");
      }
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf(
        "\n| operation | rds µs mean ± sd | rds p99 / max | MuJoCo µs mean ± sd | MuJoCo p99 / max "
        "| ratio | target | |\n|---|---|---|---|---|---|---|---|\n");
    for (const Comparison& c : rows_) {
      const auto r = figures_.find(c.rds);
      if (r == figures_.end()) continue;  // filtered out
      const auto m = c.mujoco.empty() ? figures_.end() : figures_.find(c.mujoco);
      const bool have_mj = m != figures_.end();
      const double ratio = have_mj ? r->second.mean_us / m->second.mean_us : NAN;
      std::string target = "–", verdict = "";
      bool met = true;
      char buf[64];
      if (!std::isnan(c.max_ratio)) {
        std::snprintf(buf, sizeof buf, "≤ %.1f×", c.max_ratio);
        target = buf;
        met = have_mj && ratio <= c.max_ratio;
        verdict = have_mj ? (met ? "met" : "**missed**") : "no peer";
      }
      if (!std::isnan(c.max_us)) {
        std::snprintf(buf, sizeof buf, "≤ %.1f µs", c.max_us);
        target = buf;
        met = r->second.mean_us <= c.max_us;
        verdict = met ? "met" : "**missed**";
      }
      std::printf("| %s | `%s` %s | %s | %s | %s | %s | %s | %s |\n", c.operation.c_str(), c.rds.c_str(),
                  mean_sd(r->second).c_str(), tail(r->second).c_str(),
                  have_mj ? ("`" + c.mujoco + "` " + mean_sd(m->second)).c_str() : "–",
                  have_mj ? tail(m->second).c_str() : "–", have_mj ? fmt("%.2f×", ratio).c_str() : "–",
                  target.c_str(), verdict.c_str());
    }
    std::fflush(stdout);
  }

 private:
  struct Figures {
    double mean_us = NAN, stddev_us = NAN, p99_us = NAN, max_us = NAN;
  };
  static double to_us(benchmark::TimeUnit unit) {
    switch (unit) {
      case benchmark::kNanosecond:
        return 1e-3;
      case benchmark::kMicrosecond:
        return 1.0;
      case benchmark::kMillisecond:
        return 1e3;
      case benchmark::kSecond:
        return 1e6;
    }
    return 1.0;
  }
  static std::string fmt(const char* format, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
  }
  static std::string mean_sd(const Figures& f) {
    return std::isnan(f.stddev_us) ? fmt("%.3f", f.mean_us)
                                   : fmt("%.3f", f.mean_us) + fmt(" ± %.3f", f.stddev_us);
  }
  static std::string tail(const Figures& f) { return fmt("%.2f", f.p99_us) + fmt(" / %.1f", f.max_us); }

  std::vector<Comparison> rows_;
  std::map<std::string, Figures> figures_;
};

// main() of a benchmark binary: load, check rds against MuJoCo, run the benchmarks, print the table.
inline int run_benchmarks(int argc, char** argv, std::vector<Comparison> rows) {
  load_environment(argc, argv);
  const Environment& env = environment();
  std::printf("model %s (%s, %d joints)\n", env.model_path.c_str(), env.model->name.c_str(), env.model->nq);
#ifdef NDEBUG
  const char* build = "NDEBUG (Release)";
#else
  const char* build = "assertions on (NOT a Release build: figures are not representative)";
#endif
  std::printf("compiler %s %s, %s; MuJoCo %s; mj_step timestep %g s\n",
#ifdef __clang__
              "clang",
#else
              "g++",
#endif
              __VERSION__, build, mj_versionString(), env.euler->model()->opt.timestep);
  const EquivalenceReport check = check_equivalence(env.model, kEquivalenceStates, kSeed);
  if (!print_equivalence(check, kEquivalenceTol)) {
    std::fprintf(stderr, "rds and MuJoCo disagree: the comparison would not be apples to apples; aborting\n");
    return 3;
  }
  std::printf("\n");
  std::fflush(stdout);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  ComparisonReporter reporter(std::move(rows));
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace rds::bench
