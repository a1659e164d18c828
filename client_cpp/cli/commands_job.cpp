// rds job submit | list | status | cancel | result | delete: ISO 9283 specs queued on an rds-server
// (docs/jobs.md). The spec goes with its model document in it, so the job holds everything it runs with.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <thread>

#include "client_cpp/cli/commands.hpp"
#include "client_cpp/cli/remote.hpp"
#include "client_cpp/client/job_queue.hpp"
#include "jobs/iso_spec.hpp"
#include "sim/core/input_text.hpp"

namespace rds::cli {
namespace {

struct JobArgs {
  RemoteArgs remote;
  std::string identity;
  int64_t job = 0;
  // submit
  std::string spec;
  int priority = 0;
  bool wait = false;
  // list
  bool all = false;
  // result
  std::string out;
  bool traces = false;
};

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string when(double unix_s) {
  if (unix_s <= 0) return "-";
  const std::time_t t = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

nlohmann::json job_json(const jobs::JobInfo& j, const std::string& server) {
  nlohmann::json out = {{"job", j.id},
                        {"server", server},
                        {"name", j.name},
                        {"owner", j.owner},
                        {"state", to_string(j.state)},
                        {"priority", j.priority},
                        {"conditions_done", j.conditions_done},
                        {"conditions_total", j.conditions_total},
                        {"attempts", j.attempts},
                        {"submitted", when(j.submitted)},
                        {"started", when(j.started)},
                        {"finished", when(j.finished)}};
  if (j.started > 0) out["elapsed_s"] = (j.finished > 0 ? j.finished : unix_now()) - j.started;
  if (!j.error.empty()) out["error"] = j.error;
  return out;
}

bool over(jobs::JobState s) {
  return s != jobs::JobState::Queued && s != jobs::JobState::Running;
}

// The server asked for; "auto": the one server with a job queue (an error when none or several).
std::string queue_server(client::Client& c, const JobArgs& a) {
  if (a.remote.server != "auto") return find_server(c, a.remote).id;
  std::this_thread::sleep_for(std::chrono::duration<double>(std::min(a.remote.wait_s, 1.0)));
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.remote.wait_s);
  for (;;) {
    std::vector<std::string> with_queue;
    for (const client::ServerInfo& s : c.servers())
      if (s.job_workers >= 0) with_queue.push_back(s.id);
    if (with_queue.size() == 1)
      return find_server(c, {with_queue[0], a.remote.domain, a.remote.wait_s, a.remote.secure}).id;
    if (with_queue.size() > 1) {
      std::string list;
      for (const std::string& s : with_queue) list += (list.empty() ? "" : ", ") + s;
      throw UsageError("--server: several servers have a job queue (" + list + "): say which");
    }
    if (std::chrono::steady_clock::now() > until)
      throw std::runtime_error(
          format_text("no server with a job queue discovered within %g s (start one with "
                      "rds-server --data DIR)",
                      a.remote.wait_s));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

struct Queue {
  std::unique_ptr<client::Client> client;
  std::unique_ptr<client::JobQueue> queue;
};

Queue open_queue(const JobArgs& a) {
  Queue q;
  q.client = connect_client(a.remote);
  const std::string server = queue_server(*q.client, a);
  q.queue = std::make_unique<client::JobQueue>(*q.client, server,
                                               a.identity.empty() ? client::default_identity() : a.identity);
  return q;
}

// A failed call: bad input (the server refused what was sent) exits 2, the rest 1.
client::Reply checked(client::Reply r, const char* what) {
  if (r.status == RrsStatus::Ok) return r;
  const std::string text = r.text + " (" + std::string(to_string(r.status)) + ")";
  if (r.status == RrsStatus::InvalidArgument || r.status == RrsStatus::BadRequest) throw UsageError(text);
  // (the server's text names the service; the client's own failures, a timeout, say it here)
  throw std::runtime_error(r.text.starts_with(what) ? text : std::string(what) + ": " + text);
}

// "[#########.....] 12/24 conditions, 1m20s, about 1m20s left" on one terminal line.
void show_progress(const jobs::JobInfo& j) {
  const double elapsed = j.started > 0 ? std::max(0.0, unix_now() - j.started) : 0.0;
  std::string left = "";
  if (j.conditions_done > 0 && j.conditions_done < j.conditions_total)
    left = format_text(", about %.0f s left",
                       elapsed / j.conditions_done * (j.conditions_total - j.conditions_done));
  std::fprintf(stderr, "\r%s %d/%d conditions, %s, %.0f s%s   ",
               progress_bar(static_cast<size_t>(std::max(j.conditions_done, 0)),
                            static_cast<size_t>(std::max(j.conditions_total, 0)))
                   .c_str(),
               j.conditions_done, j.conditions_total, std::string(to_string(j.state)).c_str(), elapsed,
               left.c_str());
}

// Until the job is over: progress samples, and a status every 2 s (a sample lost, the server restarted).
jobs::JobInfo wait_over(client::JobQueue& q, jobs::JobInfo j) {
  const bool tty = isatty(STDERR_FILENO);
  auto watch = q.watch();
  watch->wait_matched(2);
  auto last_status = std::chrono::steady_clock::now();
  bool lost = false;
  while (!over(j.state)) {
    if (tty) show_progress(j);
    if (auto s = watch->next(0.5); s && s->id == j.id) j = *s;
    if (std::chrono::steady_clock::now() - last_status < std::chrono::seconds(2) && !over(j.state)) continue;
    last_status = std::chrono::steady_clock::now();
    const client::Reply r = q.status(j.id);
    if (r.status == RrsStatus::Ok && !r.jobs.empty()) {
      j = r.jobs.front();
      lost = false;
    } else if (!lost) {  // the job is in the store: it goes on when the server is back
      std::fprintf(stderr, "\nrds job: %s (%s); waiting for the server to come back\n", r.text.c_str(),
                   std::string(to_string(r.status)).c_str());
      lost = true;
    }
  }
  if (tty) show_progress(j), std::fprintf(stderr, "\n");
  return j;
}

nlohmann::json results_of(client::JobQueue& q, int64_t job) {
  auto text = q.read(job, "results.json");
  if (!text) return nullptr;
  return nlohmann::json::parse(*text, nullptr, false);
}

// The job's summary; its exit: 0 done with every run, 1 otherwise.
void summary(client::JobQueue& q, const jobs::JobInfo& j) {
  nlohmann::json out = job_json(j, q.server());
  size_t failed = 0;
  if (j.state == jobs::JobState::Done) {
    const nlohmann::json r = results_of(q, j.id);
    if (r.is_object()) {
      for (const auto& run : r["runs"]) failed += run.value("ok", false) ? 0 : 1;
      out["runs"] = r["runs"].size();
      out["runs_failed"] = failed;
      out["simulated_s"] = r["simulated_s"];
      out["wall_s"] = r["wall_s"];
    }
    out["result"] = "rds job result " + std::to_string(j.id) + " --out DIR";
  }
  print_json(out);
  if (j.state != jobs::JobState::Done)
    throw std::runtime_error("job " + std::to_string(j.id) + " " + std::string(to_string(j.state)) +
                             (j.error.empty() ? "" : ": " + j.error));
  if (failed > 0)
    throw std::runtime_error(std::to_string(failed) + " runs of job " + std::to_string(j.id) + " failed");
}

void run_submit(const JobArgs& a) {
  auto spec = iso::self_contained_spec(a.spec);
  if (!spec) throw UsageError(spec.error());
  Queue q = open_queue(a);
  // The job's name is the file's, as one line of UTF-8 (the server takes no other: a file name may be
  // any bytes but '/').
  const std::string name = one_line(std::filesystem::path(a.spec).filename().string(), 200);
  const client::Reply r = checked(q.queue->submit(*spec, name, a.priority), "JOB_SUBMIT");
  const jobs::JobInfo j = r.jobs.front();
  if (!a.wait) {
    print_json(job_json(j, q.queue->server()));
    return;
  }
  std::fprintf(stderr, "job %lld queued on %s: %d conditions\n", static_cast<long long>(j.id),
               q.queue->server().c_str(), j.conditions_total);
  summary(*q.queue, wait_over(*q.queue, j));
}

void run_list(const JobArgs& a) {
  Queue q = open_queue(a);
  const client::Reply r = checked(q.queue->list(a.all), "JOB_LIST");
  std::printf("%-6s %-10s %-12s %-8s %-20s %-22s %s\n", "JOB", "STATE", "CONDITIONS", "PRIORITY", "OWNER",
              "SUBMITTED", "NAME");
  for (const jobs::JobInfo& j : r.jobs)
    std::printf("%-6lld %-10s %-12s %-8d %-20s %-22s %s\n", static_cast<long long>(j.id),
                std::string(to_string(j.state)).c_str(),
                (std::to_string(j.conditions_done) + "/" + std::to_string(j.conditions_total)).c_str(),
                j.priority, one_line(j.owner, 20).c_str(), when(j.submitted).c_str(),
                one_line(j.name, 60).c_str());
}

void run_status(const JobArgs& a) {
  Queue q = open_queue(a);
  const client::Reply r = checked(q.queue->status(a.job), "JOB_STATUS");
  print_json(job_json(r.jobs.front(), q.queue->server()));
}

void run_cancel(const JobArgs& a) {
  Queue q = open_queue(a);
  const client::Reply r = checked(q.queue->cancel(a.job), "JOB_CANCEL");
  print_json(job_json(r.jobs.front(), q.queue->server()));
}

void run_delete(const JobArgs& a) {
  Queue q = open_queue(a);
  checked(q.queue->remove(a.job), "JOB_DELETE");
  print_json({{"job", a.job}, {"server", q.queue->server()}, {"deleted", true}});
}

void run_result(const JobArgs& a) {
  Queue q = open_queue(a);
  const jobs::JobInfo j = checked(q.queue->status(a.job), "JOB_STATUS").jobs.front();
  if (j.state != jobs::JobState::Done)
    throw std::runtime_error("job " + std::to_string(j.id) + " is " + std::string(to_string(j.state)) +
                             format_text(" (%d/%d conditions)", j.conditions_done, j.conditions_total) +
                             (j.error.empty() ? "" : ": " + j.error));
  const client::Reply listed = checked(q.queue->files(a.job), "JOB_FILES");
  std::filesystem::create_directories(a.out);
  size_t written = 0, traces = 0;
  int64_t bytes = 0;
  std::string results;
  for (const jobs::FileInfo& f : listed.files) {
    const bool own = f.condition < 0;
    if (!own && !a.traces) continue;
    // The names come from the server: written only below --out (no "..", no absolute path).
    const std::filesystem::path rel(f.name);
    if (rel.is_absolute() || f.name.find("..") != std::string::npos)
      throw std::runtime_error("job " + std::to_string(a.job) + ": the server named a file " +
                               quoted_value(f.name));
    auto data = q.queue->read(a.job, f.name);
    if (!data) throw std::runtime_error("job " + std::to_string(a.job) + ": " + f.name + ": " + data.error());
    const std::filesystem::path file = std::filesystem::path(a.out) / rel;
    std::filesystem::create_directories(file.parent_path());
    write_text_file(file.string(), "--out", *data);
    if (f.name == "results.json") results = *data;
    ++written, traces += own ? 0 : 1;
    bytes += f.size;
  }
  const nlohmann::json r = nlohmann::json::parse(results, nullptr, false);
  size_t failed = 0;
  if (r.is_object())
    for (const auto& run : r["runs"]) failed += run.value("ok", false) ? 0 : 1;
  print_json({{"job", a.job},
              {"results", a.out + "/results.json"},
              {"report", a.out + "/report.html"},
              {"files", written},
              {"trace_files", traces},
              {"bytes", bytes},
              {"runs", r.is_object() ? r["runs"].size() : 0},
              {"runs_failed", failed}});
}

CLI::App* job_command(CLI::App* job, const char* name, const char* help, JobArgs& a, bool with_id) {
  CLI::App* sub = job->add_subcommand(name, help);
  sub->add_option("--server", a.remote.server,
                  "the server (default auto: the one server with a job queue on the domain)");
  sub->add_option("--domain", a.remote.domain, "DDS domain id, 0..232 (default: $RDS_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232));
  sub->add_option("--discover", a.remote.wait_s, "how long to look for the server [s] (default 3)")
      ->check(CLI::Range(0.0, 600.0));
  add_secure_option(sub, a.remote);
  sub->add_option("--identity", a.identity,
                  "who you are to the queue: your jobs belong to it (default $RDS_IDENTITY, else user@host)");
  if (with_id) sub->add_option("ID", a.job, "the job's id")->required();
  return sub;
}

}  // namespace

void add_job_command(CLI::App& app) {
  CLI::App* job = app.add_subcommand("job", "ISO 9283 specs queued on an rds-server (docs/jobs.md)");
  job->require_subcommand(1);
  auto a = std::make_shared<JobArgs>();
  a->remote.server = "auto";
  CLI::App* submit =
      job_command(job, "submit", "queue a spec (its model file goes with it); prints the id", *a, false);
  submit->add_option("SPEC", a->spec, "ISO 9283 test spec (docs/iso9283.md)")->required();
  submit->add_option("--priority", a->priority, "higher runs first, -1000..1000 (default 0)");
  submit->add_flag("--wait", a->wait, "show its progress until it ends, then its summary");
  submit->callback([a] { run_submit(*a); });
  CLI::App* list = job_command(job, "list", "your jobs on the server (--all: everyone's)", *a, false);
  list->add_flag("--all", a->all, "every owner's jobs");
  list->callback([a] { run_list(*a); });
  job_command(job, "status", "a job's state and progress", *a, true)->callback([a] { run_status(*a); });
  job_command(job, "cancel", "stop a queued or running job (yours)", *a, true)->callback([a] {
    run_cancel(*a);
  });
  job_command(job, "delete", "remove an ended job and its files (yours)", *a, true)->callback([a] {
    run_delete(*a);
  });
  CLI::App* result = job_command(job, "result", "fetch a done job's results.json and report.html", *a, true);
  result->add_option("--out", a->out, "folder to write them to")->required();
  result->add_flag("--traces", a->traces, "the traces/ and programs/ of every run too");
  result->callback([a] { run_result(*a); });
}

}  // namespace rds::cli
