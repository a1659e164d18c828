#pragma once
// The session API's values (sim/session/session_types.hpp) to and from their wire form (idl/rds.idl). A
// value put on the wire points into the C++ value it came from (joint vectors are not copied): the source
// must live until the sample is written. A value read from the wire is copied; enumerations out of range are
// a FieldProblem naming the field, every other check (sizes, NaN, ranges) is the session's own.
#include "idl/rds.h"
#include "sim/core/field_problem.hpp"
#include "sim/session/program_runner.hpp"
#include "sim/session/session_types.hpp"

namespace rds::wire {

void to_wire(const VecX& v, rds_wire_Joints& w);  // points into v
VecX from_wire(const rds_wire_Joints& w);
void to_wire(const Iso3& X, rds_wire_Transform& w);
Iso3 from_wire(const rds_wire_Transform& w);

void to_wire(const Target& t, rds_wire_TargetSpec& w);
Target from_wire(const rds_wire_TargetSpec& w);
void to_wire(const Approx& a, rds_wire_ApproxSpec& w);
Approx from_wire(const rds_wire_ApproxSpec& w);
void to_wire(const MotionSpec& m, rds_wire_MotionSpec& w);
Problem from_wire(const rds_wire_MotionSpec& w, MotionSpec& m);
void to_wire(const SessionOptions& o, rds_wire_SessionOptions& w);
Problem from_wire(const rds_wire_SessionOptions& w, SessionOptions& o);
void to_wire(const Payload& p, rds_wire_PayloadSpec& w);
Payload from_wire(const rds_wire_PayloadSpec& w);
void to_wire(const RunSetup& s, rds_wire_RunSetup& w);
Problem from_wire(const rds_wire_RunSetup& w, RunSetup& s);

void to_wire(const StepOutput& o, rds_wire_StepOutput& w);
StepOutput from_wire(const rds_wire_StepOutput& w);
void to_wire(const RcsMessage& m, rds_wire_RcsMessage& w);
RcsMessage from_wire(const rds_wire_RcsMessage& w);

// A bounded string field: text cut to fit (at a character boundary), always terminated.
template <size_t N>
void copy_text(char (&field)[N], const std::string& text) {
  size_t n = std::min(text.size(), N - 1);
  while (n > 0 && n < text.size() && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  text.copy(field, n);
  field[n] = '\0';
}

}  // namespace rds::wire
