// The rds command line under mutated input, the way a fuzzer would feed it: seeded variants of the shipped
// models and programs (json_mutator.hpp) and of command-line flag values, each run through the REAL rds
// binary as a subprocess (posix_spawn, no shell: arguments with newlines pass unchanged) and held to the
// CLI's contract (README "The rds command line", docs/model-format.md "Errors", docs/program-format.md):
//
//  1. never a signal, never an exit code other than 0, 1 or 2, never over kRunLimitS (nor over
//     kMemoryLimitBytes resident);
//  2. exit 0: stdout is JSON without any null (nlohmann prints NaN and inf as null), every number finite;
//     no stderr line starts with "error:";
//  3. exit 1 or 2: stderr is exactly one line (after a trailing newline is stripped) that starts with
//     "error: ", names the mutated file (or, when a mutated model no longer fits the valid program, the
//     program it refuses) or the mutated flag (flag variants) and has at most kMaxErrorLine
//     characters; stdout, if any, is JSON without null;
//  4. rds plan exit 0: "ok" true, one entry per motion of the (mutated) program, in order, end_s >= start_s,
//     and every motion executed: at the CSV row t = end_s of a motion that is not a fly-by the command is at
//     its target (joints within 1e-6 rad, TCP position within 1e-6 m); a WAIT lasts [s, s + ipo_cycle_s];
//  5. rds simulate exit 0: "ok" true and cycle_time_s >= the plan's duration_s (same model and program).
//
// The mutated program is read back with nlohmann to know its motions. rds reads JSON with its own, stricter
// parser (duplicate keys and nesting deeper than 64 refused), so "rds exit 0 on text nlohmann refuses" is a
// violation (accepted-invalid) while the converse is not.
//
// Every violation is collected (a run counts once per class); each TEST fails once at the end with a count
// per class and up to kMaxExamples examples: command line, mutation, exit status, the first kExcerpt bytes
// of stdout and stderr. Environment: RDS_MUTATION_KEEP=DIR copies the files of the examples to DIR;
// RDS_MUTATION_SCALE=F runs F times the variants, without the time budget (a longer sweep by hand).
#include <gtest/gtest.h>

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/fixtures/build_paths.hpp"
#include "tests/mutation/json_mutator.hpp"

extern char** environ;

namespace {

using nlohmann::json;
using rds::mutation::BaseKind;
using rds::mutation::mix_seed;
using rds::mutation::Rng;
using rds::mutation::Variant;
using Clock = std::chrono::steady_clock;

// ---- budget (the ASan + UBSan -O1 build of scripts/test.sh; measured on the 2-core CI machine) ----
constexpr int kWorkers = 2;                         // concurrent rds processes per TEST
constexpr double kRunLimitS = 10;                   // wall clock per rds run, then SIGKILL: "hang"
constexpr double kOdeRunLimitS = 30;                // the same for the few runs with ODE dynamics
constexpr long long kMemoryLimitBytes = 3LL << 30;  // resident set per rds run, then SIGKILL: "memory"
// No new variant starts after this: a TEST takes 20–35 s on a sound engine, but every hang costs kRunLimitS,
// so on a broken one the budget bounds it (CTest's TIMEOUT is 300 s).
constexpr double kTestBudgetS = 75;

constexpr int kModelCheckVariants = 270;   // rds model check, over the three models
constexpr int kModelPlanVariants = 60;     // rds plan + simulate --dynamics none, puma560 and kr16
constexpr int kModelOdeEvery = 10;         // ... and --dynamics ode when the plan succeeded and i % this == 0
constexpr int kProgramPlanVariants = 180;  // rds plan --out, the two programs
constexpr int kProgramSimVariants = 60;    // rds plan + simulate --dynamics none
constexpr int kProgramOdeEvery = 10;       // ... and --dynamics ode as above
constexpr int kSimulateRefusedEvery = 4;   // simulate also every 4th variant the plan refused with exit 2
constexpr int kFlagVariants = 150;         // one flag value of a valid invocation mutated

constexpr uint64_t kSeedModelCheck = 0x6d6f64656c636b01ULL;
constexpr uint64_t kSeedModelPlan = 0x6d6f64656c706c02ULL;
constexpr uint64_t kSeedProgramPlan = 0x70726f67706c6e03ULL;
constexpr uint64_t kSeedProgramSim = 0x70726f6773696d04ULL;
constexpr uint64_t kSeedFlags = 0x666c616773303505ULL;

// ---- the contract ----
constexpr size_t kMaxErrorLine = 2000;  // characters (UTF-8 code points) of the one error line
constexpr size_t kExcerpt = 500;        // bytes of stdout / stderr in a failure message
constexpr size_t kMaxExamples = 20;     // examples printed per TEST
constexpr double kTimeTol = 1e-9;       // s
constexpr double kJointTol = 1e-6;      // rad
constexpr double kPositionTol = 1e-6;   // m
// The plan CSV prints t with 12 significant digits; a row "equals" end_s within kTimeTol + kCsvRelTol·|t|.
constexpr double kCsvRelTol = 1e-12;

enum class Violation {
  Signal,           // killed by a signal (no sanitizer report)
  Sanitizer,        // an AddressSanitizer / UBSan / LeakSanitizer report
  Hang,             // over the wall-clock limit
  Memory,           // over the memory limit
  BadExit,          // exit code not 0, 1, 2
  BadJson,          // stdout is not JSON (exit 0, or non-empty on exit 1/2)
  NullInOutput,     // a null in the JSON: a NaN or inf printed by nlohmann
  NonFinite,        // a non-finite number in the JSON or the CSV
  ErrorOnSuccess,   // exit 0 with an "error:" line on stderr
  ErrorLines,       // exit 1/2 and stderr is not exactly one line starting with "error: "
  ControlChars,     // the error line holds control characters (\r, ESC, NUL, ...)
  LongErrorLine,    // the error line is longer than kMaxErrorLine
  UnnamedFile,      // the error line names no input file
  UnnamedFlag,      // the error line does not name the mutated flag
  AcceptedInvalid,  // exit 0 on a file that is not JSON (nlohmann refuses it)
  NotOk,            // exit 0 with "ok" not true
  BadFields,        // exit 0 and a field the contract relies on is missing or of the wrong type
  MotionCount,      // plan: not one entry per motion, in order
  MotionOrder,      // plan: end_s < start_s
  MotionSkipped,    // plan: a motion did not reach its target at end_s (or no CSV row at end_s)
  WaitTime,         // plan: a WAIT not in [s, s + ipo_cycle_s]
  BadCsv,           // plan: the CSV is missing or its header or rows are malformed
  CycleTime,        // simulate: cycle_time_s < plan duration_s
  Spawn,            // the harness could not start rds
};

const char* violation_name(Violation v) {
  switch (v) {
    case Violation::Signal:
      return "signal";
    case Violation::Sanitizer:
      return "sanitizer";
    case Violation::Hang:
      return "hang";
    case Violation::Memory:
      return "memory";
    case Violation::BadExit:
      return "bad-exit";
    case Violation::BadJson:
      return "bad-json";
    case Violation::NullInOutput:
      return "null-in-output";
    case Violation::NonFinite:
      return "non-finite";
    case Violation::ErrorOnSuccess:
      return "error-on-success";
    case Violation::ErrorLines:
      return "error-lines";
    case Violation::ControlChars:
      return "control-chars-in-error";
    case Violation::LongErrorLine:
      return "long-error-line";
    case Violation::UnnamedFile:
      return "unnamed-file";
    case Violation::UnnamedFlag:
      return "unnamed-flag";
    case Violation::AcceptedInvalid:
      return "accepted-invalid";
    case Violation::NotOk:
      return "not-ok";
    case Violation::BadFields:
      return "bad-fields";
    case Violation::MotionCount:
      return "motion-count";
    case Violation::MotionOrder:
      return "motion-order";
    case Violation::MotionSkipped:
      return "motion-skipped";
    case Violation::WaitTime:
      return "wait-time";
    case Violation::BadCsv:
      return "bad-csv";
    case Violation::CycleTime:
      return "cycle-time";
    case Violation::Spawn:
      return "spawn";
  }
  return "?";
}

// ---- small helpers ----
const std::string kSource = rds::test::source_dir();
const std::string kCli = rds::test::programs().cli;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Bytes as a reader can see them: control characters escaped, cut at `max` bytes.
std::string printable(const std::string& s, size_t max = kExcerpt) {
  std::string out;
  for (size_t i = 0; i < s.size() && i < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (s.size() > max) out += "...(" + std::to_string(s.size()) + " bytes)";
  return out;
}

// One argument as bash reads it back.
std::string shell_quote(const std::string& a) {
  if (!a.empty() &&
      a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./,:=+-") ==
          std::string::npos)
    return a;
  bool control = false;
  for (unsigned char c : a) control |= c < 0x20 || c == 0x7f;
  if (!control) {
    std::string out = "'";
    for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
  }
  std::string out = "$'";
  for (unsigned char c : a) {
    if (c == '\'' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "'";
}

std::string command_line(const std::vector<std::string>& args) {
  std::string out = kCli;
  for (const std::string& a : args) {
    out += " ";
    if (a.size() > 200) {
      out += shell_quote(a.substr(0, 40)) + "...(" + std::to_string(a.size()) + " chars)";
    } else {
      out += shell_quote(a);
    }
  }
  return out;
}

std::vector<std::string> split_lines(std::string s) {
  if (!s.empty() && s.back() == '\n') s.pop_back();
  std::vector<std::string> lines;
  size_t start = 0;
  while (true) {
    const size_t nl = s.find('\n', start);
    lines.push_back(s.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return lines;
}

bool has_sanitizer_report(const std::string& err) {
  return err.find("ERROR: AddressSanitizer") != std::string::npos ||
         err.find("ERROR: LeakSanitizer") != std::string::npos ||
         err.find("runtime error:") != std::string::npos ||
         err.find("ERROR: UndefinedBehaviorSanitizer") != std::string::npos;
}

std::string sanitizer_headline(const std::string& err) {
  for (const char* key : {"ERROR: AddressSanitizer", "ERROR: LeakSanitizer",
                          "runtime error:", "ERROR: UndefinedBehaviorSanitizer"}) {
    const size_t at = err.find(key);
    if (at == std::string::npos) continue;
    const size_t line_start = err.rfind('\n', at);
    const size_t from = line_start == std::string::npos ? 0 : line_start + 1;
    return err.substr(from, err.find('\n', at) - from);
  }
  return "";
}

// ---- running rds ----

// The environment of every rds child: ours, with sanitizer options that turn every report into an abort
// (a signal, not an exit code that could pass for 1 or 2) unless the caller chose otherwise.
const std::vector<char*>& child_environment() {
  static std::vector<std::string> storage;
  static std::vector<char*> env = [] {
    bool asan = false, ubsan = false;
    for (char** e = environ; *e; ++e) {
      asan |= std::strncmp(*e, "ASAN_OPTIONS=", 13) == 0;
      ubsan |= std::strncmp(*e, "UBSAN_OPTIONS=", 14) == 0;
      storage.emplace_back(*e);
    }
    if (!asan) storage.emplace_back("ASAN_OPTIONS=detect_leaks=1:abort_on_error=1");
    if (!ubsan) storage.emplace_back("UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:abort_on_error=1");
    std::vector<char*> out;
    for (std::string& s : storage) out.push_back(s.data());
    out.push_back(nullptr);
    return out;
  }();
  return env;
}

struct RdsRun {
  std::vector<std::string> args;
  bool spawned = false, timed_out = false, over_memory = false;
  int exit_code = -1;  // when exited
  int signal = 0;      // when killed by a signal (not by us)
  double seconds = 0;
  double cpu_s = 0;  // user + system time of the child
  std::string out, err;
};

long long resident_bytes(pid_t pid) {
  std::ifstream statm("/proc/" + std::to_string(pid) + "/statm");
  long long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * sysconf(_SC_PAGESIZE);
}

RdsRun run_rds(const std::vector<std::string>& args, const std::string& stem, double limit_s) {
  RdsRun r;
  r.args = args;
  const std::string out_path = stem + ".stdout", err_path = stem + ".stderr";
  std::vector<std::string> argv_storage = {kCli};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const auto t0 = Clock::now();
  const int rc = posix_spawn(&pid, kCli.c_str(), &fa, nullptr, argv.data(), child_environment().data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    r.err = std::string("posix_spawn: ") + std::strerror(rc);
    return r;
  }
  r.spawned = true;
  int status = 0;
  struct rusage usage {};
  auto nap = std::chrono::microseconds(500);
  auto last_memory_check = t0;
  while (true) {
    const pid_t w = wait4(pid, &status, WNOHANG, &usage);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) {  // cannot happen for our own child; never report it as an exit 0
      r.spawned = false;
      r.err = std::string("wait4: ") + std::strerror(errno);
      return r;
    }
    const auto now = Clock::now();
    const bool over_time = std::chrono::duration<double>(now - t0).count() > limit_s;
    bool over_memory = false;
    if (now - last_memory_check > std::chrono::milliseconds(20)) {
      last_memory_check = now;
      over_memory = resident_bytes(pid) > kMemoryLimitBytes;
    }
    if (over_time || over_memory) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &usage);
      r.timed_out = over_time;
      r.over_memory = over_memory;
      break;
    }
    std::this_thread::sleep_for(nap);
    nap = std::min(nap * 2, std::chrono::microseconds(8000));
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.cpu_s = usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
            1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  if (!r.timed_out && !r.over_memory) {
    if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  }
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  std::remove(out_path.c_str());
  std::remove(err_path.c_str());
  return r;
}

// ---- collecting violations ----

class Findings {
 public:
  void add(Violation v, const RdsRun& r, const std::string& mutation, const std::string& detail,
           const std::vector<std::pair<std::string, std::string>>& files = {}) {
    std::ostringstream os;
    os << "[" << violation_name(v) << "] " << detail << "\n    command:  " << command_line(r.args)
       << "\n    mutation: " << printable(mutation, 600) << "\n    status:   ";
    if (!r.spawned)
      os << "not started";
    else if (r.timed_out)
      os << "killed after " << r.seconds << " s (time limit)";
    else if (r.over_memory)
      os << "killed after " << r.seconds << " s (memory limit)";
    else if (r.signal)
      os << "signal " << r.signal << " (" << strsignal(r.signal) << ")";
    else
      os << "exit " << r.exit_code;
    os << ", " << r.seconds << " s\n    stdout:   " << printable(r.out)
       << "\n    stderr:   " << printable(r.err);
    std::lock_guard<std::mutex> lock(mu_);
    ++counts_[v];
    auto& list = examples_[v];
    if (list.size() < 4) {
      std::string text = os.str();
      if (const char* keep = std::getenv("RDS_MUTATION_KEEP"); keep && *keep) {
        std::filesystem::create_directories(keep);
        for (const auto& [path, name] : files) {
          const std::string kept = std::string(keep) + "/" + name;
          std::error_code ec;
          std::filesystem::copy_file(path, kept, std::filesystem::copy_options::overwrite_existing, ec);
          text += "\n    kept:     " + path + " -> " + kept;
        }
      }
      list.push_back(text);
    }
  }

  size_t total() const {
    size_t n = 0;
    for (const auto& [v, c] : counts_) n += c;
    return n;
  }

  std::string summary() const {
    std::ostringstream os;
    os << total() << " contract violations:";
    for (const auto& [v, c] : counts_) os << " " << violation_name(v) << " " << c << ";";
    os << "\n";
    // Up to kMaxExamples, round robin over the classes so each shows.
    size_t shown = 0;
    for (size_t round = 0; shown < kMaxExamples; ++round) {
      bool any = false;
      for (const auto& [v, list] : examples_) {
        if (round < list.size() && shown < kMaxExamples) {
          os << list[round] << "\n";
          ++shown;
          any = true;
        }
      }
      if (!any) break;
    }
    return os.str();
  }

 private:
  mutable std::mutex mu_;
  std::map<Violation, size_t> counts_;
  std::map<Violation, std::vector<std::string>> examples_;
};

// ---- checking one run ----

// What the error line must name.
struct Naming {
  std::string primary;    // the mutated file's path or the mutated flag
  std::string secondary;  // another input file of the command, which the error may name instead
  bool flag = false;
};

// Walks the JSON: the first null or non-finite number, as a JSON pointer.
std::optional<std::string> find_null(const json& j, const std::string& at = "") {
  if (j.is_null()) return at.empty() ? "/" : at;
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    return (at.empty() ? "/" : at) + " (non-finite)";
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (auto p = find_null(it.value(), at + "/" + it.key())) return p;
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i)
      if (auto p = find_null(j[i], at + "/" + std::to_string(i))) return p;
  }
  return std::nullopt;
}

struct Checked {
  bool ok_run = false;  // the run itself kept the contract's first rule
  std::optional<json> out;
};

using Report = std::function<void(Violation, const std::string&)>;

// Rules 1–3, for every run.
Checked check_common(const RdsRun& r, const Naming& naming, const Report& report) {
  Checked c;
  if (!r.spawned) return report(Violation::Spawn, r.err), c;
  if (r.timed_out) return report(Violation::Hang, "no exit within the time limit"), c;
  if (r.over_memory) return report(Violation::Memory, "resident memory over the limit"), c;
  if (has_sanitizer_report(r.err)) return report(Violation::Sanitizer, sanitizer_headline(r.err)), c;
  if (r.signal) return report(Violation::Signal, std::string("killed by ") + strsignal(r.signal)), c;
  if (r.exit_code < 0 || r.exit_code > 2)
    return report(Violation::BadExit, "exit code " + std::to_string(r.exit_code)), c;
  c.ok_run = true;
  const std::vector<std::string> lines = split_lines(r.err);
  if (r.exit_code == 0) {
    json j = json::parse(r.out, nullptr, false);
    if (j.is_discarded()) {
      report(Violation::BadJson, "exit 0 and stdout is not JSON");
    } else {
      if (auto p = find_null(j))
        report(p->find("non-finite") != std::string::npos ? Violation::NonFinite : Violation::NullInOutput,
               "exit 0 and the output has null at " + *p);
      c.out = std::move(j);
    }
    for (const std::string& l : lines)
      if (l.rfind("error:", 0) == 0) {
        report(Violation::ErrorOnSuccess, "exit 0 with an error line");
        break;
      }
    return c;
  }
  // exit 1 or 2
  if (lines.size() != 1 || lines[0].rfind("error: ", 0) != 0)
    report(Violation::ErrorLines, "exit " + std::to_string(r.exit_code) + " and stderr has " +
                                      std::to_string(lines.size()) +
                                      " lines (one \"error: ...\" line expected)");
  std::string line;  // the error line: the first that starts with "error:", else the first
  for (const std::string& l : lines)
    if (l.rfind("error:", 0) == 0) {
      line = l;
      break;
    }
  if (line.empty() && !lines.empty()) line = lines[0];
  size_t characters = 0;  // UTF-8 code points
  for (unsigned char ch : line) characters += (ch & 0xc0) != 0x80;
  if (characters > kMaxErrorLine)
    report(Violation::LongErrorLine, "the error line has " + std::to_string(characters) + " characters");
  for (unsigned char ch : line)
    if ((ch < 0x20 && ch != '\t') || ch == 0x7f) {
      report(Violation::ControlChars, "the error line holds control characters");
      break;
    }
  if (!naming.primary.empty() && line.find(naming.primary) == std::string::npos) {
    if (naming.flag)
      report(Violation::UnnamedFlag,
             "exit " + std::to_string(r.exit_code) + ": the error does not name " + naming.primary);
    else if (!naming.secondary.empty() && line.find(naming.secondary) != std::string::npos)
      ;  // a model mutated so that the (valid) program no longer fits it: the program is what is refused
    else
      report(Violation::UnnamedFile,
             "exit " + std::to_string(r.exit_code) + ": the error names no input file");
  }
  if (!r.out.empty()) {
    json j = json::parse(r.out, nullptr, false);
    if (j.is_discarded()) {
      report(Violation::BadJson, "exit " + std::to_string(r.exit_code) + " and stdout is not JSON");
    } else {
      if (auto p = find_null(j)) report(Violation::NullInOutput, "stdout has null at " + *p);
      c.out = std::move(j);
    }
  }
  return c;
}

// A motion of the (mutated) program as the checks need it; what cannot be read is left empty.
struct ProgramMotion {
  std::string type;
  std::optional<std::vector<double>> joints_deg;
  std::optional<std::array<double, 3>> xyz_m;
  std::optional<double> wait_s;
};

std::optional<std::vector<double>> numbers(const json& j) {
  if (!j.is_array()) return std::nullopt;
  std::vector<double> v;
  for (const json& x : j) {
    if (!x.is_number()) return std::nullopt;
    v.push_back(x.get<double>());
  }
  return v;
}

// nullopt: the text is not a program nlohmann can read with a motions array.
std::optional<std::vector<ProgramMotion>> read_motions(const std::string& text) {
  const json p = json::parse(text, nullptr, false);
  if (p.is_discarded() || !p.is_object() || !p.contains("motions") || !p["motions"].is_array())
    return std::nullopt;
  std::vector<ProgramMotion> out;
  for (const json& m : p["motions"]) {
    ProgramMotion pm;
    if (m.is_object()) {
      if (m.contains("type") && m["type"].is_string()) pm.type = m["type"].get<std::string>();
      if (m.contains("joints_deg")) pm.joints_deg = numbers(m["joints_deg"]);
      if (m.contains("pose") && m["pose"].is_object() && m["pose"].contains("xyz_m")) {
        const auto v = numbers(m["pose"]["xyz_m"]);
        if (v && v->size() == 3) pm.xyz_m = std::array<double, 3>{(*v)[0], (*v)[1], (*v)[2]};
      }
      if (m.contains("s") && m["s"].is_number()) pm.wait_s = m["s"].get<double>();
    }
    out.push_back(pm);
  }
  return out;
}

struct Csv {
  int n = 0;
  std::vector<std::vector<double>> rows;  // t, q_cmd1..n, qd_cmd1..n, qdd_cmd1..n, x, y, z, A, B, C, motion
};

std::string csv_header(int n) {
  std::string h = "t";
  for (const char* name : {"q_cmd", "qd_cmd", "qdd_cmd"})
    for (int i = 1; i <= n; ++i) h += std::string(",") + name + std::to_string(i);
  return h + ",x,y,z,A,B,C,motion";
}

std::optional<Csv> read_csv(const std::string& path, const Report& report) {
  std::ifstream in(path);
  if (!in) return report(Violation::BadCsv, "no CSV at " + path), std::nullopt;
  std::string line;
  std::getline(in, line);
  Csv csv;
  for (size_t at = 0; (at = line.find(",q_cmd", at)) != std::string::npos; ++at) ++csv.n;
  if (csv.n == 0 || line != csv_header(csv.n))
    return report(Violation::BadCsv, "unexpected CSV header: " + printable(line, 200)), std::nullopt;
  const size_t cols = 1 + 3 * static_cast<size_t>(csv.n) + 7;
  bool non_finite = false;
  while (std::getline(in, line)) {
    std::vector<double> row;
    const char* p = line.c_str();
    while (*p) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p) return report(Violation::BadCsv, "CSV row: " + printable(line, 200)), std::nullopt;
      non_finite |= !std::isfinite(v);
      row.push_back(v);
      p = end;
      if (*p == ',') ++p;
    }
    if (row.size() != cols)
      return report(Violation::BadCsv, "CSV row with " + std::to_string(row.size()) + " fields, expected " +
                                           std::to_string(cols)),
             std::nullopt;
    csv.rows.push_back(std::move(row));
  }
  if (non_finite) report(Violation::NonFinite, "the CSV has nan or inf");
  return csv;
}

double number_or_nan(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

// Rule 4 on a plan that exited 0. Returns duration_s (NaN when it cannot be had).
double check_plan(const json& out, const std::optional<std::vector<ProgramMotion>>& program,
                  const std::string& csv_path, const Report& report) {
  if (!out.is_object() || !out.contains("ok") || out["ok"] != true) {
    report(Violation::NotOk, "plan exit 0 without \"ok\": true");
    return NAN;
  }
  const double duration = number_or_nan(out, "duration_s"), ipo = number_or_nan(out, "ipo_cycle_s");
  if (!std::isfinite(duration) || !std::isfinite(ipo) || !out.contains("motions") ||
      !out["motions"].is_array()) {
    report(Violation::BadFields, "plan output without duration_s, ipo_cycle_s or motions");
    return NAN;
  }
  if (!program) {
    report(Violation::AcceptedInvalid, "plan exit 0 on a program nlohmann cannot read as one");
    return duration;
  }
  const json& motions = out["motions"];
  if (motions.size() != program->size()) {
    report(Violation::MotionCount, std::to_string(motions.size()) + " motions in the plan, the program has " +
                                       std::to_string(program->size()));
    return duration;
  }
  const std::optional<Csv> csv = csv_path.empty() ? std::nullopt : read_csv(csv_path, report);
  for (size_t i = 0; i < motions.size(); ++i) {
    const json& m = motions[i];
    const ProgramMotion& pm = (*program)[i];
    const std::string where = "motion " + std::to_string(i + 1) + " (" + pm.type + ")";
    const double start = number_or_nan(m, "start_s"), end = number_or_nan(m, "end_s");
    if (!m.is_object() || !m.contains("index") || m["index"] != i + 1 || !m.contains("type") ||
        m["type"] != pm.type) {
      report(Violation::MotionCount, where + ": plan entry " + m.dump() + " out of order");
      return duration;
    }
    if (!std::isfinite(start) || !std::isfinite(end) || !m.contains("flyby") || !m["flyby"].is_boolean()) {
      report(Violation::BadFields, where + ": no start_s, end_s or flyby");
      continue;
    }
    if (end < start) report(Violation::MotionOrder, where + ": end_s " + m["end_s"].dump() + " < start_s");
    if (pm.type == "WAIT" && pm.wait_s) {
      const double s = *pm.wait_s, held = end - start;
      if (held < s - kTimeTol || held > s + ipo + kTimeTol)
        report(Violation::WaitTime,
               where + ": held " + std::to_string(held) + " s for s = " + json(s).dump());
      continue;
    }
    if (m["flyby"] == true || !csv || (!pm.joints_deg && !pm.xyz_m)) continue;
    // The row at end_s.
    const auto& rows = csv->rows;
    auto it = std::lower_bound(rows.begin(), rows.end(), end,
                               [](const std::vector<double>& row, double t) { return row[0] < t; });
    const std::vector<double>* best = nullptr;
    for (auto c : {it, it == rows.begin() ? it : it - 1})
      if (c != rows.end() && (!best || std::abs((*c)[0] - end) < std::abs((*best)[0] - end))) best = &*c;
    if (!best || std::abs((*best)[0] - end) > kTimeTol + kCsvRelTol * std::abs(end)) {
      report(Violation::MotionSkipped, where + ": no CSV row at end_s = " + m["end_s"].dump());
      continue;
    }
    const std::vector<double>& row = *best;
    if (pm.joints_deg && static_cast<int>(pm.joints_deg->size()) == csv->n) {
      for (int k = 0; k < csv->n; ++k) {
        const double target = (*pm.joints_deg)[k] * M_PI / 180;
        if (!(std::abs(row[1 + k] - target) <= kJointTol)) {
          report(Violation::MotionSkipped, where + ": at end_s = " + m["end_s"].dump() + " A" +
                                               std::to_string(k + 1) + " is " + json(row[1 + k]).dump() +
                                               " rad, the target " + json(target).dump());
          break;
        }
      }
    } else if (pm.xyz_m) {
      const size_t x = 1 + 3 * static_cast<size_t>(csv->n);
      for (int k = 0; k < 3; ++k)
        if (!(std::abs(row[x + k] - (*pm.xyz_m)[k]) <= kPositionTol)) {
          report(Violation::MotionSkipped, where + ": at end_s = " + m["end_s"].dump() + " the TCP is at [" +
                                               json(row[x]).dump() + ", " + json(row[x + 1]).dump() + ", " +
                                               json(row[x + 2]).dump() + "], the target " +
                                               json(*pm.xyz_m).dump());
          break;
        }
    }
  }
  return duration;
}

// Rule 5 on a simulate that exited 0.
void check_simulate(const json& out, double plan_duration, const Report& report) {
  if (!out.is_object() || !out.contains("ok") || out["ok"] != true) {
    report(Violation::NotOk, "simulate exit 0 without \"ok\": true");
    return;
  }
  const double cycle = number_or_nan(out, "cycle_time_s");
  if (!std::isfinite(cycle)) {
    report(Violation::BadFields, "simulate output without cycle_time_s");
    return;
  }
  if (std::isfinite(plan_duration) && cycle < plan_duration - kTimeTol)
    report(Violation::CycleTime,
           "cycle_time_s " + json(cycle).dump() + " < the plan's duration_s " + json(plan_duration).dump());
}

// ---- the sweep ----

struct Base {
  std::string model, program;  // absolute paths; program empty: none
  BaseKind kind;
  std::string text;  // of the file that is mutated
};

std::string path_of(const char* rel) {
  return kSource + "/" + rel;
}

const std::string kPuma = path_of("models/puma560.json");
const std::string kKr16 = path_of("models/kr16.json");
const std::string kPlanar = path_of("models/planar2.json");
const std::string kPumaProgram = path_of("models/programs/puma_corner.json");
const std::string kKr16Program = path_of("models/programs/kr16_pick_place.json");

// A TEST's scratch directory, its workers and its summary.
class Sweep {
 public:
  explicit Sweep(const std::string& name) : name_(name) {
    std::string tmp = ::testing::TempDir();
    if (!tmp.empty() && tmp.back() == '/') tmp.pop_back();
    dir_ = tmp + "/rds_mutation_" + name + "_" + std::to_string(getpid());
    std::filesystem::create_directories(dir_);
  }
  ~Sweep() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  const std::string& dir() const { return dir_; }
  Findings& findings() { return findings_; }

  // Runs job(i, worker) for i = 0..count-1 on kWorkers threads, until the budget is used up. The count is
  // multiplied by RDS_MUTATION_SCALE (default 1; e.g. 10 for a longer sweep by hand, 0.1 for a quick one).
  void run(int count, const std::function<void(int, int)>& job) {
    if (const char* scale = std::getenv("RDS_MUTATION_SCALE"); scale && *scale)
      count = std::max(1, static_cast<int>(std::lround(count * std::atof(scale))));
    const double budget = std::getenv("RDS_MUTATION_SCALE") ? 1e9 : kTestBudgetS;
    const auto t0 = Clock::now();
    std::atomic<int> next{0};
    std::vector<std::thread> threads;
    for (int w = 0; w < kWorkers; ++w)
      threads.emplace_back([&, w] {
        while (true) {
          if (std::chrono::duration<double>(Clock::now() - t0).count() > budget) return;
          const int i = next++;
          if (i >= count) return;
          job(i, w);
          ++done_;
        }
      });
    for (std::thread& t : threads) t.join();
    seconds_ = std::chrono::duration<double>(Clock::now() - t0).count();
    planned_ = count;
  }

  // One run with its checks; `files` are (path, name) of the inputs to keep for an example.
  RdsRun exec(const std::vector<std::string>& args, int worker, double limit_s) {
    const RdsRun r = run_rds(args, dir_ + "/w" + std::to_string(worker), limit_s);
    ++runs_;
    ++by_exit_[r.spawned && !r.timed_out && !r.over_memory && !r.signal && r.exit_code >= 0 &&
                       r.exit_code <= 2
                   ? r.exit_code
                   : 3];
    run_seconds_ += r.seconds;
    if (r.timed_out || r.over_memory) {
      ++killed_;
      killed_seconds_ += r.seconds;
    } else {
      cpu_seconds_ += r.cpu_s;
      std::lock_guard<std::mutex> lock(slowest_mu_);
      if (r.seconds > slowest_s_) slowest_s_ = r.seconds, slowest_ = command_line(r.args);
    }
    return r;
  }

  void print_summary() {
    const int kept = runs_ - killed_;
    std::printf(
        "[ mutation ] %s: %d of %d variants, %d rds runs in %.1f s wall (%d workers), %zu violations; per "
        "run "
        "%.3f s wall, %.3f s wall / %.3f s CPU without the %d runs killed at a limit (%.1f s CPU in all)\n",
        name_.c_str(), done_.load(), planned_, runs_.load(), seconds_, kWorkers, findings_.total(),
        runs_ ? run_seconds_.load() / runs_.load() : 0.0,
        kept ? (run_seconds_.load() - killed_seconds_.load()) / kept : 0.0,
        kept ? cpu_seconds_.load() / kept : 0.0, killed_.load(), cpu_seconds_.load());
    std::printf("[ mutation ] %s: exit 0: %d, exit 1: %d, exit 2: %d, killed or other: %d\n", name_.c_str(),
                by_exit_[0].load(), by_exit_[1].load(), by_exit_[2].load(), by_exit_[3].load());
    std::printf("[ mutation ] %s: slowest run %.2f s: %s\n", name_.c_str(), slowest_s_,
                printable(slowest_, 300).c_str());
    if (done_ < planned_)
      std::printf("[ mutation ] %s: the time budget (%.0f s) ran out after %d variants\n", name_.c_str(),
                  kTestBudgetS, done_.load());
    std::fflush(stdout);
  }

  void expect_clean() {
    print_summary();
    EXPECT_EQ(findings_.total(), 0u) << findings_.summary();
  }

 private:
  std::string name_, dir_;
  Findings findings_;
  std::atomic<int> done_{0}, runs_{0}, killed_{0};
  std::array<std::atomic<int>, 4> by_exit_{};  // exit 0, 1, 2, anything else
  std::mutex slowest_mu_;
  double slowest_s_ = 0;  // the slowest run that was not killed: the margin to kRunLimitS
  std::string slowest_;
  std::atomic<double> run_seconds_{0}, killed_seconds_{0}, cpu_seconds_{0};
  int planned_ = 0;
  double seconds_ = 0;
};

Report reporter(Findings& f, const RdsRun& r, const std::string& mutation,
                const std::vector<std::pair<std::string, std::string>>& files) {
  // A run counts once per class (a flood of 2000 skipped motions is one finding, with the first as detail).
  auto seen = std::make_shared<std::vector<Violation>>();
  return [&f, &r, mutation, files, seen](Violation v, const std::string& detail) {
    if (std::find(seen->begin(), seen->end(), v) != seen->end()) return;
    seen->push_back(v);
    f.add(v, r, mutation, detail, files);
  };
}

// Base file texts, read once.
const std::string& text_of(const std::string& path) {
  static std::mutex mu;
  static std::map<std::string, std::string> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(path);
  if (it == cache.end()) it = cache.emplace(path, slurp(path)).first;
  return it->second;
}

std::string stem_of(const std::string& path) {
  const std::string f = path.substr(path.rfind('/') + 1);
  return f.substr(0, f.rfind('.'));
}

struct PlanOutcome {
  int exit_code = -1;     // -1: no exit (signal, hang)
  double duration = NAN;  // duration_s of a plan that exited 0
};

// rds plan --out with rules 1–4.
PlanOutcome plan_and_check(Sweep& sweep, int worker, const std::string& model, const std::string& program,
                           const std::string& program_text, const Naming& naming, const std::string& mutation,
                           const std::vector<std::pair<std::string, std::string>>& files) {
  const std::string csv = sweep.dir() + "/w" + std::to_string(worker) + "_plan.csv";
  const RdsRun r =
      sweep.exec({"plan", "--model", model, "--program", program, "--out", csv}, worker, kRunLimitS);
  const Report report = reporter(sweep.findings(), r, mutation, files);
  const Checked c = check_common(r, naming, report);
  PlanOutcome p;
  if (c.ok_run) p.exit_code = r.exit_code;
  if (c.ok_run && r.exit_code == 0 && c.out)
    p.duration = check_plan(*c.out, read_motions(program_text), csv, report);
  std::remove(csv.c_str());
  return p;
}

// rds simulate with rules 1–3 and 5.
void simulate_and_check(Sweep& sweep, int worker, const std::string& model, const std::string& program,
                        const std::string& dynamics, double plan_duration, const Naming& naming,
                        const std::string& mutation,
                        const std::vector<std::pair<std::string, std::string>>& files) {
  const RdsRun r = sweep.exec({"simulate", "--model", model, "--program", program, "--dynamics", dynamics},
                              worker, dynamics == "none" ? kRunLimitS : kOdeRunLimitS);
  const Report report = reporter(sweep.findings(), r, mutation, files);
  const Checked c = check_common(r, naming, report);
  if (c.ok_run && r.exit_code == 0 && c.out) check_simulate(*c.out, plan_duration, report);
}

std::string describe(uint64_t seed, const Variant& v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "seed 0x%016llx: ", static_cast<unsigned long long>(seed));
  return buf + v.description;
}

// A mutated file in the sweep's directory; removed when it goes out of scope.
struct VariantFile {
  std::string path, keep_name;
  VariantFile(const Sweep& sweep, const std::string& test, const std::string& base, int i, const Variant& v)
      : path(sweep.dir() + "/" + stem_of(base) + "_v" + std::to_string(i) + ".json"),
        keep_name(test + "_" + stem_of(base) + "_v" + std::to_string(i) + ".json") {
    write_file(path, v.text);
  }
  ~VariantFile() { std::remove(path.c_str()); }
  std::vector<std::pair<std::string, std::string>> files() const { return {{path, keep_name}}; }
};

struct Pair {
  std::string model, program;
};
const std::vector<Pair> kPairs = {{kPuma, kPumaProgram}, {kKr16, kKr16Program}};

TEST(Mutation, ModelVariantsModelCheck) {
  Sweep sweep("ModelVariantsModelCheck");
  const std::vector<std::string> models = {kPuma, kKr16, kPlanar};
  sweep.run(kModelCheckVariants, [&](int i, int w) {
    const std::string& base = models[i % models.size()];
    const uint64_t seed = mix_seed(mix_seed(kSeedModelCheck, i % models.size()), i / models.size());
    const Variant v = rds::mutation::mutate(seed, text_of(base), BaseKind::Model);
    const VariantFile file(sweep, "check", base, i, v);
    const std::string mutation = describe(seed, v);
    const RdsRun r = sweep.exec({"model", "check", file.path}, w, kRunLimitS);
    const Report report = reporter(sweep.findings(), r, mutation, file.files());
    const Checked c = check_common(r, {file.path, "", false}, report);
    if (!c.ok_run || r.exit_code != 0) return;
    if (json::parse(v.text, nullptr, false).is_discarded())
      report(Violation::AcceptedInvalid, "model check exit 0 on a file nlohmann cannot parse");
    if (c.out && (!c.out->is_object() || !c.out->contains("ok") || (*c.out)["ok"] != true))
      report(Violation::NotOk, "model check exit 0 without \"ok\": true");
  });
  sweep.expect_clean();
}

TEST(Mutation, ModelVariantsPlanAndSimulate) {
  Sweep sweep("ModelVariantsPlanAndSimulate");
  sweep.run(kModelPlanVariants, [&](int i, int w) {
    const Pair& base = kPairs[i % kPairs.size()];
    const uint64_t seed = mix_seed(mix_seed(kSeedModelPlan, i % kPairs.size()), i / kPairs.size());
    const Variant v = rds::mutation::mutate(seed, text_of(base.model), BaseKind::Model);
    const VariantFile file(sweep, "modelplan", base.model, i, v);
    const std::string mutation = describe(seed, v);
    const Naming naming{file.path, base.program, false};
    const PlanOutcome plan = plan_and_check(sweep, w, file.path, base.program, text_of(base.program), naming,
                                            mutation, file.files());
    if (plan.exit_code != 2 || i % kSimulateRefusedEvery == 0)
      simulate_and_check(sweep, w, file.path, base.program, "none", plan.duration, naming, mutation,
                         file.files());
    if (plan.exit_code == 0 && i % kModelOdeEvery == 0)
      simulate_and_check(sweep, w, file.path, base.program, "ode", plan.duration, naming, mutation,
                         file.files());
  });
  sweep.expect_clean();
}

TEST(Mutation, ProgramVariantsPlan) {
  Sweep sweep("ProgramVariantsPlan");
  sweep.run(kProgramPlanVariants, [&](int i, int w) {
    const Pair& base = kPairs[i % kPairs.size()];
    const uint64_t seed = mix_seed(mix_seed(kSeedProgramPlan, i % kPairs.size()), i / kPairs.size());
    const Variant v = rds::mutation::mutate(seed, text_of(base.program), BaseKind::Program);
    const VariantFile file(sweep, "programplan", base.program, i, v);
    plan_and_check(sweep, w, base.model, file.path, v.text, {file.path, base.model, false}, describe(seed, v),
                   file.files());
  });
  sweep.expect_clean();
}

TEST(Mutation, ProgramVariantsSimulate) {
  Sweep sweep("ProgramVariantsSimulate");
  sweep.run(kProgramSimVariants, [&](int i, int w) {
    const Pair& base = kPairs[i % kPairs.size()];
    const uint64_t seed = mix_seed(mix_seed(kSeedProgramSim, i % kPairs.size()), i / kPairs.size());
    const Variant v = rds::mutation::mutate(seed, text_of(base.program), BaseKind::Program);
    const VariantFile file(sweep, "programsim", base.program, i, v);
    const std::string mutation = describe(seed, v);
    const Naming naming{file.path, base.model, false};
    const PlanOutcome plan =
        plan_and_check(sweep, w, base.model, file.path, v.text, naming, mutation, file.files());
    if (plan.exit_code != 2 || i % kSimulateRefusedEvery == 0)
      simulate_and_check(sweep, w, base.model, file.path, "none", plan.duration, naming, mutation,
                         file.files());
    if (plan.exit_code == 0 && i % kProgramOdeEvery == 0)
      simulate_and_check(sweep, w, base.model, file.path, "ode", plan.duration, naming, mutation,
                         file.files());
  });
  sweep.expect_clean();
}

// ---- flag variants ----

enum class FlagType { Number, Integer, Vector, Choice, Path };

struct Flag {
  std::string name, value;
  FlagType type;
};

struct Invocation {
  std::vector<std::string> head;  // subcommand and the options that are not mutated
  std::vector<Flag> flags;        // mutated one at a time
  std::vector<std::string> switches;
  double limit_s = kRunLimitS;
};

// Besides these, every number flag gets " V", "V ", "+V", "V\n" of its own value V (not of 1: a 1 % override
// is valid and 100x the work, a flaky "hang").
const std::vector<std::string> kFlagNumbers = {
    "nan", "-nan",  "inf", "-inf", "1e-300",          "5e-324", "1e300", "1e308",  "-5",  "0",
    "-0",  "0x1p3", "",    "1,2",  "\nerror: forged", "1e999",  "NaN",   "1e-320", "0x10"};
const std::vector<std::string> kFlagIntegers = {
    "1.5", "2147483648", "-2147483649", "4294967303", "9007199254740993", "8", "-1", "64"};
const std::vector<std::string> kFlagChoices = {"",    "SMOOTH",  " smooth", "smooth ", "x\nerror: forged",
                                               "nan", "\x1b[31m"};

std::vector<Invocation> flag_invocations(const std::string& dir) {
  const std::string z6 = "0,0,0,0,0,0", qn = "0,0.785398,3.14159,0,0.785398,0";
  const std::string csv = dir + "/flag.csv", svg = dir + "/flag.svg";
  using F = FlagType;
  return {
      {{"plan", "--model", kPuma, "--program", kPumaProgram},
       {{"--override", "50", F::Number}, {"--planner", "smooth", F::Choice}, {"--out", csv, F::Path}},
       {}},
      {{"plan", "--model", kKr16, "--program", kKr16Program},
       {{"--override", "100", F::Number},
        {"--planner", "ramp", F::Choice},
        {"--out", csv, F::Path},
        {"--svg", svg, F::Path}},
       {"--strict"}},
      {{"simulate", "--model", kPuma, "--program", kPumaProgram},
       {{"--dynamics", "none", F::Choice},
        {"--substep", "0.001", F::Number},
        {"--payload-kg", "1", F::Number},
        {"--settle", "0.5", F::Number},
        {"--point-accuracy", "ipo", F::Choice},
        {"--planner", "smooth", F::Choice},
        {"--max-time", "3600", F::Number},
        {"--out", csv, F::Path},
        {"--svg", svg, F::Path}},
       {}},
      {{"swing", "--model", kPuma},
       {{"--q0", z6, F::Vector},
        {"--qd0", z6, F::Vector},
        {"--tau", z6, F::Vector},
        {"--duration", "0.1", F::Number},
        {"--backend", "reference", F::Choice},
        {"--dt", "0.001", F::Number},
        {"--max-steps", "10000000", F::Number},
        {"--gravity", "0,0,-9.81", F::Vector},
        {"--out", csv, F::Path}},
       {}},
      {{"swing", "--model", kPuma, "--backend", "ode"},
       {{"--q0", z6, F::Vector},
        {"--duration", "0.1", F::Number},
        {"--ode-step", "0.00025", F::Number},
        {"--dt", "0.001", F::Number}},
       {"--no-friction"}},
      {{"id", "--model", kPuma},
       {{"--q", qn, F::Vector},
        {"--qd", z6, F::Vector},
        {"--qdd", z6, F::Vector},
        {"--fext", z6, F::Vector},
        {"--gravity", "0,0,-9.81", F::Vector}},
       {}},
      {{"id", "--model", kPuma},
       {{"--q", z6, F::Vector}, {"--fext-tcp", "1,2,3,0.1,0.2,0.3", F::Vector}},
       {"--no-armature"}},
      {{"fd", "--model", kPuma},
       {{"--q", z6, F::Vector},
        {"--qd", z6, F::Vector},
        {"--tau", z6, F::Vector},
        {"--backend", "ode", F::Choice},
        {"--fext", z6, F::Vector}},
       {}},
      {{"fd", "--model", kPuma}, {{"--q", qn, F::Vector}, {"--tau", z6, F::Vector}}, {"--no-friction"}},
      {{"fk", "--model", kPuma}, {{"--q", z6, F::Vector}}, {}},
      {{"fk", "--model", kKr16}, {{"--pose", "tool_down", F::Choice}}, {}},
      {{"ik", "--model", kPuma},
       {{"--position", "0.5,0,0.4", F::Vector},
        {"--abc-deg", "0,90,0", F::Vector},
        {"--status", "2", F::Integer},
        {"--turn", "34", F::Integer},
        {"--seed", z6, F::Vector}},
       {}},
      {{"ik", "--model", kKr16},
       {{"--position", "0.9,0,0.6", F::Vector}, {"--abc-deg", "180,0,180", F::Vector}},
       {"--all"}},
      {{"design", "--model", kPuma},
       {{"--zeta", "0.5", F::Number},
        {"--nT", "10", F::Number},
        {"--sp", "10", F::Number},
        {"--axis", "2", F::Integer},
        {"--inertia", "home", F::Choice}},
       {}},
      {{"mass", "--model", kPuma}, {{"--q", z6, F::Vector}, {"--gravity", "0,0,-9.81", F::Vector}}, {}},
      {{"jacobian", "--model", kPuma}, {{"--q", qn, F::Vector}}, {"--flange"}},
      {{"mass", "--model", kKr16}, {{"--pose", "home", F::Choice}}, {"--no-armature"}},
      {{"demo", "--model", kPuma}, {{"--pose", "qn", F::Choice}}, {}},
  };
}

// One mutated value for `f`; what it is, for the description.
std::string mutated_value(Rng& rng, const Flag& f, const std::string& dir) {
  const std::string long_text(10'000, rng.chance(50) ? '1' : 'x');
  switch (f.type) {
    case FlagType::Number:
      if (rng.chance(8)) return long_text;
      if (rng.chance(20))
        return rng.pick(
            std::vector<std::string>{" " + f.value, f.value + " ", "+" + f.value, f.value + "\n"});
      return rng.pick(kFlagNumbers);
    case FlagType::Integer:
      if (rng.chance(8)) return long_text;
      return rng.chance(50) ? rng.pick(kFlagIntegers) : rng.pick(kFlagNumbers);
    case FlagType::Choice:
      if (rng.chance(10)) return long_text;
      return rng.chance(70) ? rng.pick(kFlagChoices) : rng.pick(kFlagNumbers);
    case FlagType::Path:
      return rng.pick(std::vector<std::string>{"", dir, "/nonexistent_rds_dir/x.out",
                                               dir + "/a\nerror: b.out", dir + "/"});
    case FlagType::Vector: {
      std::vector<std::string> parts;
      std::stringstream ss(f.value);
      for (std::string p; std::getline(ss, p, ',');) parts.push_back(p);
      const uint64_t how = rng.below(10);
      if (how < 5) {  // one component
        parts[rng.below(parts.size())] = rng.pick(kFlagNumbers);
      } else if (how < 7) {  // the whole value
        return rng.chance(10) ? long_text : rng.pick(kFlagNumbers);
      } else if (how == 7) {  // one too few or one too many
        if (rng.chance(50) && parts.size() > 1)
          parts.pop_back();
        else
          parts.push_back("0");
      } else {  // malformed lists
        std::string joined;
        for (size_t i = 0; i < parts.size(); ++i) joined += (i ? "," : "") + parts[i];
        return rng.pick(std::vector<std::string>{joined + ",", "," + joined, ",", joined + ",,0",
                                                 std::string(joined).replace(joined.find(','), 1, ";"),
                                                 std::string(joined).replace(joined.find(','), 1, ", ")});
      }
      std::string joined;
      for (size_t i = 0; i < parts.size(); ++i) joined += (i ? "," : "") + parts[i];
      return joined;
    }
  }
  return f.value;
}

TEST(Mutation, FlagVariants) {
  Sweep sweep("FlagVariants");
  const std::vector<Invocation> invocations = flag_invocations(sweep.dir());
  // The plan duration of the base program, for rule 5 on the simulate invocation.
  double base_duration = NAN;
  {
    const RdsRun r = sweep.exec({"plan", "--model", kPuma, "--program", kPumaProgram}, 0, kRunLimitS);
    const json j = json::parse(r.out, nullptr, false);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    base_duration = number_or_nan(j, "duration_s");
  }
  // Every invocation unmutated must succeed, or a mutation's error proves nothing (two at a time).
  {
    std::atomic<size_t> next{0};
    std::vector<std::thread> threads;
    std::mutex mu;
    for (int w = 0; w < kWorkers; ++w)
      threads.emplace_back([&, w] {
        for (size_t i; (i = next++) < invocations.size();) {
          const Invocation& inv = invocations[i];
          std::vector<std::string> args = inv.head;
          for (const Flag& f : inv.flags) {
            args.push_back(f.name);
            args.push_back(f.value.rfind(sweep.dir() + "/flag.", 0) == 0
                               ? sweep.dir() + "/w" + std::to_string(w) + "_" +
                                     f.value.substr(sweep.dir().size() + 1)
                               : f.value);
          }
          args.insert(args.end(), inv.switches.begin(), inv.switches.end());
          const RdsRun r = sweep.exec(args, w, inv.limit_s);
          std::lock_guard<std::mutex> lock(mu);
          EXPECT_EQ(r.exit_code, 0) << command_line(args) << "\n" << printable(r.err);
        }
      });
    for (std::thread& t : threads) t.join();
  }
  for (const char* ext : {"/flag.csv", "/flag.svg"}) std::remove((sweep.dir() + ext).c_str());
  const auto base_program = read_motions(text_of(kPumaProgram));
  const auto kr16_program = read_motions(text_of(kKr16Program));
  sweep.run(kFlagVariants, [&](int i, int w) {
    const Invocation& inv = invocations[i % invocations.size()];
    const uint64_t seed = mix_seed(kSeedFlags, i);
    Rng rng(seed);
    const size_t k = rng.below(inv.flags.size());
    const Flag& flag = inv.flags[k];
    // Each worker writes its own outputs.
    const std::string own = sweep.dir() + "/w" + std::to_string(w) + "_";
    auto own_path = [&](std::string v) {
      const std::string marker = sweep.dir() + "/flag.";
      if (v.rfind(marker, 0) == 0) v = own + "flag." + v.substr(marker.size());
      return v;
    };
    const std::string value = own_path(mutated_value(rng, flag, sweep.dir()));
    std::vector<std::string> args = inv.head;
    std::string csv;
    for (size_t f = 0; f < inv.flags.size(); ++f) {
      args.push_back(inv.flags[f].name);
      args.push_back(f == k ? value : own_path(inv.flags[f].value));
      if (f != k && inv.flags[f].name == "--out") csv = own_path(inv.flags[f].value);
    }
    args.insert(args.end(), inv.switches.begin(), inv.switches.end());
    const std::string mutation = "seed " + std::to_string(seed) + ": " + flag.name + " " +
                                 printable(flag.value, 60) + " -> " + printable(value, 60);
    const RdsRun r = sweep.exec(args, w, inv.limit_s);
    const Report report = reporter(sweep.findings(), r, mutation, {});
    const Checked c = check_common(r, {flag.name, "", true}, report);
    if (c.ok_run && r.exit_code == 0 && c.out) {
      if (inv.head[0] == "plan")
        check_plan(*c.out, inv.head[2] == kPuma ? base_program : kr16_program, csv, report);
      else if (inv.head[0] == "simulate")
        check_simulate(*c.out, base_duration, report);
    }
    for (const char* ext : {"flag.csv", "flag.svg"}) std::remove((own + ext).c_str());
  });
  sweep.expect_clean();
}

// ---- the mutator itself ----

TEST(JsonMutator, SplitMix64IsTheReferenceSequence) {
  Rng r(0);  // splitmix64's published first outputs for state 0
  EXPECT_EQ(r.next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(r.next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(r.next(), 0x06c45d188009454fULL);
}

TEST(JsonMutator, SameSeedSameVariantAndEveryKindApplies) {
  for (const std::string& base : {kPuma, kKr16, kPlanar, kPumaProgram, kKr16Program}) {
    const BaseKind kind = base.find("/programs/") != std::string::npos ? BaseKind::Program : BaseKind::Model;
    for (uint64_t s = 0; s < 20; ++s) {
      const Variant a = rds::mutation::mutate(s, text_of(base), kind),
                    b = rds::mutation::mutate(s, text_of(base), kind);
      EXPECT_EQ(a.text, b.text) << base << " seed " << s;
      EXPECT_EQ(a.description, b.description);
      EXPECT_LT(a.text.size(), 2'000'000u) << a.description;
    }
    for (int k = 0; k < rds::mutation::kMutationKindCount; ++k) {
      const auto what = static_cast<rds::mutation::MutationKind>(k);
      const bool model_only = what == rds::mutation::MutationKind::JointCount;
      const bool program_only = k >= static_cast<int>(rds::mutation::MutationKind::MotionFlood);
      if ((kind == BaseKind::Program && model_only) || (kind == BaseKind::Model && program_only)) continue;
      const Variant v = rds::mutation::mutate_with(7, text_of(base), kind, what);
      EXPECT_EQ(v.description.find("not applicable"), std::string::npos) << base << ": " << v.description;
      EXPECT_LT(v.text.size(), 2'000'000u) << v.description;
      EXPECT_NE(v.text, json::parse(text_of(base)).dump(2) + "\n") << v.description;
    }
  }
}

}  // namespace
