#pragma once
// What every RDS endpoint must agree on beside the types of idl/rds.idl, whatever its DDS vendor: the topic
// names, the QoS figures (docs/wire.md "Topics and QoS") and the client id. Cyclone's endpoints
// (endpoints.hpp) and the Fast DDS client (client_cpp/fastdds) both take them from here; nothing in this
// header depends on a DDS implementation.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "sim/core/input_text.hpp"

namespace rds::wire {

inline constexpr const char* kRequestTopic = "rds_request";
inline constexpr const char* kReplyTopic = "rds_reply";
inline constexpr const char* kStateTopic = "rds_state";
inline constexpr const char* kAnnounceTopic = "rds_announce";
inline constexpr const char* kJobTopic = "rds_job";

// [ns] How long a writer counts as alive without a sign of life: a client or server that dies (SIGKILL) is
// noticed this long after its last heartbeat. The server's request reader asks for this lease: a request
// writer must offer it or less (liveliness AUTOMATIC), else the two do not match.
inline constexpr int64_t kLivelinessLeaseNs = 1'500'000'000;
// Requests or replies one client may have in flight per direction (its window).
inline constexpr int32_t kCallWindow = 256;
// The state stream keeps this many steps per session for a slow reader (a gap in State.step shows a loss).
inline constexpr int32_t kStateDepth = 64;
// [bytes] INITIALIZE's model document (the server refuses a larger one by its reply).
inline constexpr size_t kMaxModelJsonBytes = 1 << 20;

// The layout of idl/rds.idl's types, named at the end of a server's Announcement.version ("rds-server 0.4
// (RRS-I over DDS, rds-wire/2)"). Every type is @final, so endpoints of two layouts cannot talk: a request of
// another layout is refused by the reader's deserialiser and never answered. A client checks it before its
// first call instead of timing out. 2: PlannerSettings.lookahead_depth (2026-12-18).
inline constexpr std::string_view kWireVersion = "rds-wire/2";
// "" when a server announcing `version` speaks kWireVersion; else why `server` cannot be used.
inline std::string other_wire(const std::string& server, std::string_view version) {
  const size_t at = version.rfind("rds-wire/");
  const std::string_view theirs =
      at == std::string_view::npos ? "" : version.substr(at, version.find_first_of("), ", at) - at);
  if (theirs == kWireVersion) return "";
  return "server " + server + " speaks " + (theirs.empty() ? "no rds-wire version" : quoted_value(theirs)) +
         " (its version " + quoted_value(version) + "), this client " + std::string(kWireVersion) +
         ": build both from the same idl/rds.idl";
}

// The client id a request carries (Request.client_hi, client_lo): the 16 bytes of its writer's participant
// GUID (prefix, then entity id) as two big-endian numbers. The server drops a request whose id is not the
// participant that wrote it.
struct ClientId {
  uint64_t hi = 0, lo = 0;
};
inline ClientId client_id(const uint8_t (&guid)[16]) {
  ClientId id;
  for (int k = 0; k < 8; ++k) {
    id.hi = id.hi << 8 | guid[k];
    id.lo = id.lo << 8 | guid[8 + k];
  }
  return id;
}

}  // namespace rds::wire
