#pragma once
// Runs the rds command line (or another of RDS's programs) as a user does: a real process from the source
// folder, stdout and stderr kept.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/fixtures/build_paths.hpp"

namespace {

struct CliRun {
  int exit_code;
  std::string out, err;
  nlohmann::json json() const { return nlohmann::json::parse(out); }
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `program` (an absolute path) with `args`, run from the source folder.
inline CliRun run_program(const std::string& program, const std::string& args) {
  // Unique per process and call: CTest runs the tests of this binary in parallel processes.
  static int calls = 0;
  const std::string stem =
      ::testing::TempDir() + "/rds_cli_" + std::to_string(getpid()) + "_" + std::to_string(++calls);
  const std::string out = stem + ".out", err = stem + ".err";
  const std::string cmd =
      "cd " + rds::test::source_dir() + " && " + program + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

inline CliRun rds(const std::string& args) {
  return run_program(rds::test::programs().cli, args);
}

}  // namespace
