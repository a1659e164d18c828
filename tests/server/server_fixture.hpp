#pragma once
// Real rds-server processes for the tests: each fixture claims a DDS domain of its own (a lock file per
// domain, so test processes running in parallel never share one), runs rds-server as a child on it with a
// loopback-only Cyclone configuration, and stops it by its pid (SIGTERM, then SIGKILL if it hangs).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "client_cpp/client/client.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/fixtures/dds_loopback.hpp"

namespace rds::test {

inline double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The Puma 560 pose the server tests start from [rad].
inline VecX puma_start() {
  return (VecX(6) << 10, 50, -135, 15, 40, -15).finished() * kDegToRad;
}

// A process's resident set [bytes] (/proc/<pid>/statm's second field, in pages).
inline double rss_bytes(pid_t pid) {
  std::ifstream statm("/proc/" + std::to_string(pid) + "/statm");
  double size = 0, resident = 0;
  statm >> size >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// A domain id in [100, 230) no other test process holds; the lock goes with the process.
class DomainLock {
 public:
  DomainLock() {
    setenv("CYCLONEDDS_URI", kLoopbackConfig, 1);
    for (int attempt = 0; attempt < 400; ++attempt) {
      const int d = 100 + static_cast<int>((getpid() + attempt) % 130);
      path_ = "/tmp/rds-test-domain-" + std::to_string(d) + ".lock";
      fd_ = open(path_.c_str(), O_CREAT | O_RDWR, 0600);
      if (fd_ >= 0 && lockf(fd_, F_TLOCK, 0) == 0) {
        domain_ = d;
        return;
      }
      if (fd_ >= 0) close(fd_);
    }
    ADD_FAILURE() << "no free DDS domain for the test";
  }
  ~DomainLock() {
    if (fd_ >= 0) close(fd_);  // (the lock is released with it)
  }
  int domain() const { return domain_; }

 private:
  std::string path_;
  int fd_ = -1;
  int domain_ = 0;
};

// fork + exec with everything built before the fork (this process has DDS threads: the child may only exec).
// The child is killed when the thread that made it ends: a test that crashes (a sanitizer's abort) leaves no
// server behind, which would hold CTest's output pipe open and keep it waiting.
inline pid_t spawn(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // (the parent was gone before the line above)
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

class ServerProcess {
 public:
  ServerProcess(int domain, const std::string& id, std::vector<std::string> extra = {}) : id_(id) {
    std::vector<std::string> args = {rds::test::programs().server,
                                     "--domain",
                                     std::to_string(domain),
                                     "--server-id",
                                     id,
                                     "--models",
                                     rds::test::source_dir() + "/models",
                                     "--log-level",
                                     "warn"};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = spawn(args);
  }
  ~ServerProcess() { stop(); }
  pid_t pid() const { return pid_; }
  const std::string& id() const { return id_; }
  // SIGTERM; the exit status (-1: it had to be killed after `grace_s`).
  int stop(double grace_s = 5) {
    if (pid_ <= 0) return status_;
    kill(pid_, SIGTERM);
    status_ = wait_exit(grace_s);
    return status_;
  }
  void kill_hard() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  double last_stop_s() const { return stop_s_; }

 private:
  int wait_exit(double grace_s) {
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        stop_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      if (std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(grace_s)) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        pid_ = -1;
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  std::string id_;
  pid_t pid_ = -1;
  int status_ = 0;
  double stop_s_ = 0;
};

// A domain, one server on it, and a client that has discovered it.
class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<ServerProcess>(domain_.domain(), "rds-test", server_args());
    client_ = connect();
    ASSERT_TRUE(client_);
  }
  virtual std::vector<std::string> server_args() const { return {}; }
  std::unique_ptr<client::Client> connect(double timeout_s = 10) {
    auto c = client::Client::connect({domain_.domain(), timeout_s, {}});
    EXPECT_TRUE(c.ok()) << c.error();
    if (!c.ok()) return nullptr;
    EXPECT_TRUE(c.value()->wait_for_server(server_->id(), 20)) << "server not discovered";
    return std::move(c).value();
  }
  client::Client::Open model(const std::string& name, DynamicsBackend dynamics = DynamicsBackend::Ode) const {
    client::Client::Open o;
    o.model_name = name;
    o.options.dynamics = dynamics;
    return o;
  }
  DomainLock domain_;
  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<client::Client> client_;
};

}  // namespace rds::test
