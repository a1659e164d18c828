#pragma once
// The test PKI of scripts/make-pki.sh (docs/security.md), made once per test program in /tmp and removed at
// its end: the CAs, the identities server, client_a, client_b, norrs (no RRS permission) and intruder
// (another CA), each with its rds-security/1 file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/fixtures/build_paths.hpp"

namespace rds::test {

inline const std::string& pki() {
  struct Dir {
    std::string path = "/tmp/rds-test-pki-" + std::to_string(getpid());
    Dir() {
      const std::string cmd = rds::test::source_dir() + "/scripts/make-pki.sh " + path + " >/dev/null";
      EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
    ~Dir() { std::filesystem::remove_all(path); }
  };
  static const Dir dir;
  return dir.path;
}

// An identity's file ("client_a" → .../client_a.json).
inline std::string identity(const std::string& name) {
  return pki() + "/" + name + ".json";
}

}  // namespace rds::test
