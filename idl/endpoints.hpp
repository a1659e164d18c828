#pragma once
// The five topics of the wire and the QoS of each endpoint (docs/wire.md "Topics and QoS"): the one place
// both rds-server and the client library take them from, so their QoS always match.
#include "idl/dds_raii.hpp"
#include "idl/rds.h"
#include "idl/security.hpp"
#include "idl/wire_contract.hpp"

#include <string>

namespace rds::wire {

// (the vendor-neutral figures: wire_contract.hpp)
inline constexpr dds_duration_t kLivelinessLease = kLivelinessLeaseNs;
// [bytes] The largest sample rds-server takes: a spec of JOB_SPEC_MAX and 64 KiB for the rest of its request
// (every other valid request, and every reply, is smaller). Cyclone drops a larger one at its first fragment,
// before anything is allocated for it, and tells the writer it is gone (docs/reliability.md "Faults").
inline constexpr uint32_t kMaxSampleBytes = rds_wire_JOB_SPEC_MAX + (64u << 10);
// The Cyclone configuration of rds-server's domain: CYCLONEDDS_URI's (if set) with kMaxSampleBytes, and
// with `security` its DDS Security.
std::string server_dds_config(const std::optional<Security>& security);

struct Topics {
  dds::Entity request, reply, state, announce, job;
};
Expected<Topics> make_topics(dds_entity_t participant);

// Requests: reliable, in order per client (keyed by client), kCallWindow deep; the writer's liveliness tells
// the server when a client has gone; unregister, not dispose, when a client closes.
const dds::Qos& request_qos();
// Replies: the same, kCallWindow deep; the server's liveliness tells clients it has gone.
const dds::Qos& reply_qos();
// State stream: reliable keep-last kStateDepth per session, volatile (a viewer sees from when it joined).
const dds::Qos& state_qos();
// Job progress: reliable keep-last 1 per job, volatile (a watcher asks JOB_STATUS first, then follows).
const dds::Qos& job_qos();
// Announcement: reliable, transient-local keep-last 1 per server (a client joining later gets it), with
// liveliness: a server that dies drops out of the clients' lists.
const dds::Qos& announce_qos();

}  // namespace rds::wire
