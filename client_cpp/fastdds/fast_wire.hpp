#pragma once
// The session API's values (sim/session/session_types.hpp) to and from the Fast DDS form of the wire types,
// the C++ classes fastddsgen generates from idl/rds.idl (namespace rds::wire, header "rds.h"). The same
// mapping as idl/wire_convert.hpp does for Cyclone's C types: the two must agree field by field, and the
// interop test (tests/server/server_fastdds_test.cpp) fails where they do not (the traces would differ).
#include "rds.h"
#include "sim/session/program_runner.hpp"
#include "sim/session/session_types.hpp"

namespace rds::fastdds {

namespace fw = rds::wire;  // the generated classes

std::vector<double> to_fast(const VecX& v);
VecX from_fast(const std::vector<double>& v);
fw::Transform to_fast(const Iso3& X);
Iso3 from_fast(const fw::Transform& w);

fw::TargetSpec to_fast(const Target& t);
fw::MotionSpec to_fast(const MotionSpec& m);
fw::SessionOptions to_fast(const SessionOptions& o);
fw::PayloadSpec to_fast(const Payload& p);
fw::RunSetup to_fast(const RunSetup& s);
// START_STREAM's arguments: the program from its start pose, run as `setup` says at `pace` × real time.
fw::StreamArgs stream_args(const Program& program, const RunSetup& setup, double pace);

StepOutput from_fast(const fw::StepOutput& w);
RcsMessage from_fast(const fw::RcsMessage& w);

}  // namespace rds::fastdds
