// rds_soak: rds-server under hours-long use, as a plant uses it (docs/reliability.md "Soak"). Not a Google
// Benchmark and not in CI: it runs for --seconds (default 1800). 8 clients, each its own DDS participant and
// thread, open a session, subscribe to its stream, stream the Puma 560 corner program (even clients on ODE at
// real time, odd ones kinematic-only at 4× real time), read every sample to the end, terminate the
// session, and again. Every 5 s the server's resident set, open file descriptors and threads are sampled.
// Writes DIR/soak.csv and DIR/soak.svg (the three over time) and prints a line a minute. Exit 1 when a stream
// failed, a call went unanswered (state samples a reader lost are counted, not failed), or the RSS,
// descriptors or threads were not flat: the last tenth of the run against the first tenth after the first
// minute (warm-up), RSS within 5 %, descriptors and threads within 2. Usage: rds_soak [--seconds S] [--out
// DIR]
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <thread>

#include "bench/server_rig.hpp"
#include "idl/endpoints.hpp"
#include "sim/model/load_model.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/fixtures/build_paths.hpp"

namespace rds::bench {
namespace {

struct Sample {
  double t_s, rss_mib;
  int fds, threads;
  long cycles;
};

Sample sample_of(pid_t pid, double t, long cycles) {
  Sample s{t, 0, 0, 0, cycles};
  std::ifstream statm("/proc/" + std::to_string(pid) + "/statm");
  double size = 0, resident = 0;
  statm >> size >> resident;
  s.rss_mib = resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1 << 20);
  if (DIR* d = opendir(("/proc/" + std::to_string(pid) + "/fd").c_str())) {
    while (dirent* e = readdir(d)) s.fds += e->d_name[0] != '.';
    closedir(d);
  }
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Threads:", 0) == 0) s.threads = std::atoi(line.c_str() + 8);
  return s;
}

// One client's loop until `until`: the number of streams run, or a failure.
std::string run_client(int k, double until_s, Clock::time_point t0, std::atomic<long>& cycles,
                       std::atomic<long>& lost) {
  auto c = client::Client::connect({rig.domain, 30, {}});
  if (!c.ok() || !c.value()->wait_for_server(kServerId, 30))
    return "client " + std::to_string(k) + ": no server";
  client::Client::Open o;
  o.model_name = "puma560";
  o.options.dynamics = k % 2 ? DynamicsBackend::None : DynamicsBackend::Ode;
  o.options.planner = rig.program.settings;
  while (seconds_since(t0) < until_s) {
    auto [r, s] = c.value()->open(kServerId, o);
    if (!s) return "open: " + r.text;
    auto stream = c.value()->subscribe(s->server(), s->id());
    if (!stream->wait_matched(10)) return "the state stream never matched";
    const client::Reply started = s->start_stream(rig.program, RunSetup{}, k % 2 ? 4 : 1);
    if (started.status != RrsStatus::Ok) return "START_STREAM: " + started.text;
    uint64_t samples = 0;
    for (;;) {
      auto got = stream->next(60);
      if (!got) return "a stream stopped sending";
      samples++;
      if (got->stream_status == 0) continue;
      if (got->stream_status != 1) return "a stream failed: " + got->stopped;
      if (got->step != samples) lost += got->step - samples;  // (keep-last: a reader that fell behind)
      break;
    }
    if (s->terminate().status != RrsStatus::Ok) return "TERMINATE failed";
    cycles++;
  }
  return {};
}

// The first tenth after the warm-up against the last tenth: (first, last) means.
template <class F>
std::pair<double, double> tenths(const std::vector<Sample>& v, double warm_s, F value) {
  std::vector<const Sample*> kept;
  for (const Sample& s : v)
    if (s.t_s >= warm_s) kept.push_back(&s);
  const size_t n = std::max<size_t>(1, kept.size() / 10);
  double first = 0, last = 0;
  for (size_t k = 0; k < n && k < kept.size(); ++k)
    first += value(*kept[k]), last += value(*kept[kept.size() - 1 - k]);
  return {first / static_cast<double>(n), last / static_cast<double>(n)};
}

void write_svg(const std::string& path, const std::vector<Sample>& v) {
  const double w = 760, h = 170, left = 60, t_end = v.empty() ? 1 : std::max(1.0, v.back().t_s);
  struct Panel {
    const char* title;
    double (*value)(const Sample&);
  };
  const Panel panels[] = {{"server RSS [MiB]", [](const Sample& s) { return s.rss_mib; }},
                          {"open file descriptors", [](const Sample& s) { return double(s.fds); }},
                          {"threads", [](const Sample& s) { return double(s.threads); }}};
  std::ofstream svg(path);
  svg << std::fixed << std::setprecision(1);
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w + 80 << "' height='" << 3 * (h + 40) + 30
      << "' font-family='sans-serif' font-size='12'>\n<text x='10' y='18' font-size='14'>rds-server soak: "
      << t_end / 60 << " min, streams opened and closed by 8 clients</text>\n";
  for (int p = 0; p < 3; ++p) {
    const double y0 = 40 + p * (h + 40);
    double lo = 1e300, hi = -1e300;
    for (const Sample& s : v) lo = std::min(lo, panels[p].value(s)), hi = std::max(hi, panels[p].value(s));
    // From 0 for the RSS (its growth relative to the whole), tight around the counts (a change of one shows).
    lo = p == 0 ? 0.0 : lo - 1, hi = p == 0 ? hi * 1.1 : hi + 1;
    svg << "<text x='" << left << "' y='" << y0 - 6 << "'>" << panels[p].title << " (" << lo << " – " << hi
        << ")</text>\n"
        << "<rect x='" << left << "' y='" << y0 << "' width='" << w - left << "' height='" << h
        << "' fill='none' stroke='#999'/>\n<polyline fill='none' stroke='#1f77b4' stroke-width='1.5' "
           "points='";
    for (const Sample& s : v)
      svg << left + (w - left) * s.t_s / t_end << ',' << y0 + h - h * (panels[p].value(s) - lo) / (hi - lo)
          << ' ';
    svg << "'/>\n<text x='" << w - 40 << "' y='" << y0 + h + 14 << "'>" << t_end / 60 << " min</text>\n";
  }
  svg << "</svg>\n";
}

}  // namespace
}  // namespace rds::bench

int main(int argc, char** argv) {
  using namespace rds;
  using namespace rds::bench;
  double seconds = 1800;
  std::string out = "build/soak";
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--seconds"))
      seconds = std::atof(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--out"))
      out = argv[k + 1];
  }
  if (!(seconds >= 60)) {
    std::fprintf(stderr, "usage: rds_soak [--seconds S (>= 60)] [--out DIR]\n");
    return 2;
  }
  setenv("CYCLONEDDS_URI", kLoopbackConfig, 0);
  if (!claim_domain()) return std::fprintf(stderr, "rds_soak: no free DDS domain\n"), 1;
  rig.model = load_model_file(rds::test::source_dir() + "/models/puma560.json").value();
  rig.program =
      load_program(rds::test::source_dir() + "/models/programs/puma_corner.json", *rig.model).value();
  mkdir(out.c_str(), 0755);
  rig.server =
      spawn({RDS_SERVER, "--domain", std::to_string(rig.domain), "--server-id", kServerId, "--models",
             rds::test::source_dir() + "/models", "--log-level", "warn", "--load-log", "0"});
  const auto t0 = Clock::now();
  std::atomic<long> cycles{0}, lost{0};
  std::vector<std::string> failures(8);
  std::vector<std::thread> clients;
  for (int k = 0; k < 8; ++k)
    clients.emplace_back([&, k] { failures[k] = run_client(k, seconds, t0, cycles, lost); });
  std::vector<Sample> samples;
  for (double next = 0; seconds_since(t0) < seconds;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (seconds_since(t0) < next) continue;
    samples.push_back(sample_of(rig.server, seconds_since(t0), cycles));
    if (static_cast<int>(next) % 60 == 0) {
      const Sample& s = samples.back();
      std::printf("[soak] %5.1f / %.0f min: %ld streams, server RSS %.1f MiB, %d fds, %d threads\n",
                  s.t_s / 60, seconds / 60, s.cycles, s.rss_mib, s.fds, s.threads);
      std::fflush(stdout);
    }
    next += 5;
  }
  for (std::thread& t : clients) t.join();
  const int exit_status = stop_child(rig.server);
  std::ofstream csv(out + "/soak.csv");
  csv << "t_s,rss_mib,fds,threads,streams\n";
  for (const Sample& s : samples)
    csv << s.t_s << ',' << s.rss_mib << ',' << s.fds << ',' << s.threads << ',' << s.cycles << '\n';
  write_svg(out + "/soak.svg", samples);
  const auto [rss0, rss1] = tenths(samples, 60, [](const Sample& s) { return s.rss_mib; });
  const auto [fd0, fd1] = tenths(samples, 60, [](const Sample& s) { return double(s.fds); });
  const auto [th0, th1] = tenths(samples, 60, [](const Sample& s) { return double(s.threads); });
  bool ok = exit_status == 0;
  for (const std::string& f : failures)
    if (!f.empty()) std::printf("rds_soak: %s\n", f.c_str()), ok = false;
  const bool flat = rss1 <= 1.05 * rss0 && std::abs(fd1 - fd0) <= 2 && std::abs(th1 - th0) <= 2;
  std::printf("rds_soak: %ld state samples lost by readers that fell behind (keep-last %d)\n", lost.load(),
              wire::kStateDepth);
  std::printf(
      "rds_soak: %.0f min, %ld streams; first and last tenth after the first minute: RSS %.1f → %.1f MiB "
      "(%+.1f %%), fds %.0f → %.0f, threads %.0f → %.0f; server exit %d; %s (%s/soak.svg)\n",
      seconds / 60, cycles.load(), rss0, rss1, 100 * (rss1 / rss0 - 1), fd0, fd1, th0, th1, exit_status,
      ok && flat ? "flat" : "NOT FLAT OR FAILED", out.c_str());
  return ok && flat ? 0 : 1;
}
