#pragma once
// An identity for DDS Security (docs/security.md), read from a small JSON file (`rds-server --secure FILE`,
// `rds --secure FILE`, `rds-fastdds --secure FILE`): its name and the files of its PKI. Nothing here depends
// on a DDS implementation: idl/security.hpp gives it to Cyclone, client_cpp/fastdds to Fast DDS.
// scripts/make-pki.sh writes such files for a test PKI.
#include <string>

#include "sim/core/expected.hpp"

namespace rds::wire {

struct Security {
  // The identity's name. A client's DDS partition: with security every client reads and writes the RRS and
  // job topics in the partition of its name only, and its permissions document grants it that partition
  // alone; so the partition a request arrives in is the authenticated identity that sent it (the owner of
  // its sessions and jobs). Letters, digits, '_', '-' and '.' (no partition wildcards).
  std::string identity;
  // Absolute paths (the file's relative ones resolved against its directory).
  std::string identity_ca, certificate, private_key, permissions_ca, governance, permissions;
};

// The file's identity and paths; "<file>: <pointer>: <what>" for a bad key, value or a file that is missing.
Expected<Security> read_security_file(const std::string& path);

}  // namespace rds::wire
