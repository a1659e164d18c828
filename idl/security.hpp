#pragma once
// DDS Security for rds-server and its Cyclone clients (docs/security.md): the Cyclone configuration that
// loads the builtin plugins (authentication PKI-DH, access control with signed governance and permissions,
// AES-GCM crypto) with an identity's files (security_file.hpp).
#include <optional>
#include <string>

#include <dds/dds.h>

#include "idl/security_file.hpp"

namespace rds::wire {

// The Cyclone configuration of a domain: CYCLONEDDS_URI's (if set), then `extra` (a fragment), then with
// `security` the <Security> element for it.
std::string dds_config(const std::string& extra, const std::optional<Security>& security);

// A publisher or subscriber of `participant` in the partition of `partition` ("": the default partition).
dds_entity_t in_partition(dds_entity_t participant, const std::string& partition, bool publisher);

}  // namespace rds::wire
