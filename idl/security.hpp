#pragma once
// DDS Security for rds-server and its clients (docs/security.md): an identity's files, read from a small JSON
// file (`rds-server --secure FILE`, `rds --secure FILE`), and the Cyclone configuration that loads the
// builtin plugins (authentication PKI-DH, access control with signed governance and permissions, AES-GCM
// crypto) with them. scripts/make-pki.sh writes such files for a test PKI.
#include <optional>
#include <string>

#include <dds/dds.h>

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

// The Cyclone configuration of a domain: CYCLONEDDS_URI's (if set), then `extra` (a fragment), then with
// `security` the <Security> element for it.
std::string dds_config(const std::string& extra, const std::optional<Security>& security);

// A publisher or subscriber of `participant` in the partition of `partition` ("": the default partition).
dds_entity_t in_partition(dds_entity_t participant, const std::string& partition, bool publisher);

}  // namespace rds::wire
