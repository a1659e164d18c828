#pragma once
// One service call run on its session, as the in-process API runs it (docs/rrs-services.md): the session's
// status, and after a failure the message that failure queued (its code and text, left queued for
// GET_MESSAGE as in process).
#include "idl/calls.hpp"

namespace rds::server {

// The session services (everything but INITIALIZE, LIST_SESSIONS and the stream services, which the host
// runs). `reply` comes with its correlation fields filled.
void execute(Session& s, const wire::Call& c, wire::Reply& reply);

// Whether a service only reads (may run while the session streams).
bool read_only(int32_t service);

}  // namespace rds::server
