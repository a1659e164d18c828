#pragma once
// The wire harness's input: up to kMaxCalls request samples in CDR (with their 4-byte encapsulation header,
// as they travel), each preceded by its length as 2 bytes, little-endian; a length past the end takes the
// rest. And its seed corpus: request sequences a client sends (fuzz_wire.cpp).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

struct ddsi_sertype;

namespace rds::fuzz {

inline constexpr size_t kMaxCalls = 16;

std::vector<std::string_view> split_records(const uint8_t* data, size_t size);

// A request's session number as the input gives it, on the sessions the input has opened: 0 stays 0 (none),
// k ≥ 1 is the ((k − 1) mod n)-th opened session, or k itself while none is open (an unknown session).
uint64_t session_for(uint64_t k, const std::vector<uint64_t>& opened);

// Writes DIR/<scenario>.bin for every scenario (serialised with the request type's own serialiser).
void write_wire_seeds(const std::string& dir, const ddsi_sertype* request_type);

}  // namespace rds::fuzz
