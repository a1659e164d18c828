// The server's sessions: opening them (INITIALIZE), routing calls to their strands with the ownership and
// state checks, streaming mode, and closing them (TERMINATE, a client gone, shutdown).
#include <spdlog/spdlog.h>

#include <filesystem>

#include "idl/wire_convert.hpp"
#include "server/dispatch.hpp"
#include "server/hosted.hpp"
#include "server/server.hpp"
#include "sim/core/input_text.hpp"
#include "sim/model/load_model.hpp"

namespace rds::server {

void Server::route(wire::Call call) {
  if (call.service == rds_wire_INITIALIZE) return open_session(std::move(call));
  if (call.service == rds_wire_LIST_SESSIONS) return list_sessions(call);
  if (wire::job_service(call.service)) {  // on their own strand: the store's disk never holds the dispatcher
    return pool_->post(jobs_strand_, [this, call = std::move(call)] {
      wire::Reply reply = reply_to(call);
      reply.server_id = config_.server_id;
      try {
        job_call(call, reply);
      } catch (const std::exception& e) {
        reply.status = RrsStatus::InternalError;
        reply.text = std::string(wire::service_name(call.service)) + ": " + e.what();
      }
      send(reply);
    });
  }
  std::shared_ptr<Hosted> h;
  {
    std::lock_guard lock(sessions_mutex_);
    if (auto it = sessions_.find(call.session); it != sessions_.end()) h = it->second;
  }
  wire::Reply reply = reply_to(call);
  if (!h) {
    reply.status = RrsStatus::UnknownSession;
    reply.text = std::string(wire::service_name(call.service)) + ": no session " +
                 std::to_string(call.session) + " on server " + config_.server_id;
    return send(reply);
  }
  if (h->owner != call.client) {
    reply.status = RrsStatus::NotOwner;
    reply.text = std::string(wire::service_name(call.service)) + ": session " + std::to_string(call.session) +
                 " belongs to another client";
    return send(reply);
  }
  pool_->post(h->strand, [this, h, call = std::move(call)] { run_call(h, call); });
}

void Server::open_session(wire::Call call) {
  wire::Reply reply = reply_to(call);
  auto h = std::make_shared<Hosted>();
  {
    std::lock_guard lock(sessions_mutex_);
    if (static_cast<int>(sessions_.size()) >= config_.capacity) {
      reply.status = RrsStatus::ServerFull;
      reply.text = "INITIALIZE: server " + config_.server_id + " hosts " + std::to_string(sessions_.size()) +
                   " sessions, its capacity";
      return send(reply);
    }
    h->id = next_session_++;
    h->slot = take_slot();
    h->owner = call.client;
    h->identity = call.identity;
    sessions_[h->id] = h;  // the slot is taken now; given back if the session cannot be opened
  }
  pool_->post(h->strand, [this, h, call = std::move(call)] {
    wire::Reply r = reply_to(call);
    auto refuse = [&](RrsStatus st, const std::string& text) {
      {
        std::lock_guard lock(sessions_mutex_);
        sessions_.erase(h->id);
        free_slots_.push_back(h->slot);  // it never wrote a state sample
      }
      h->closed = true;
      r.status = st;
      r.code = static_cast<int32_t>(RcsCode::InvalidRequest);
      r.text = text;
      send(r);
    };
    if (stopping_) return refuse(RrsStatus::ShuttingDown, "the server is shutting down");
    h->outlet = outlet_of(h->identity);
    if (!h->outlet)
      return refuse(RrsStatus::InternalError, "INITIALIZE: the DDS writers for " + h->identity +
                                                  " could not be made (the log says why)");
    try {
      Expected<RobotModelPtr> model = Error{""};
      if (!call.model_json.empty() && !call.model_name.empty())
        return refuse(RrsStatus::InvalidArgument, "INITIALIZE: give model_name or model_json, not both");
      if (!call.model_json.empty()) {
        if (call.model_json.size() > wire::kMaxModelJsonBytes)
          return refuse(RrsStatus::InvalidArgument, "INITIALIZE: model_json is larger than 1 MiB");
        model = load_model_json(call.model_json, "machine data");
        if (!model) return refuse(RrsStatus::InvalidArgument, "INITIALIZE: " + model.error());
      } else {
        model = model_named(call.model_name);
        if (!model) return refuse(RrsStatus::UnknownModel, "INITIALIZE: " + model.error());
      }
      auto opened = Session::initialize(model.value(), call.options);
      if (!opened) return refuse(RrsStatus::InvalidArgument, opened.error());
      h->session = std::move(opened).value();
      {
        std::lock_guard lock(sessions_mutex_);  // LIST_SESSIONS reads it from the dispatcher (TSan found it)
        h->robot = model.value()->name;
      }
      r.session = h->id;
      r.rrs_version = Session::rrs_version;
      r.axes = model.value()->nq;
      r.robot = h->robot;
      send(r);
      spdlog::info("session {} opened: {} ({}) for client {}", h->id, h->robot,
                   to_string(call.options.dynamics), call.client.hex());
    } catch (const std::exception& e) {
      refuse(RrsStatus::InternalError, std::string("INITIALIZE: ") + e.what());
    }
  });
}

Expected<RobotModelPtr> Server::model_named(const std::string& name) {
  if (!plain_file_name(name))
    return Error{"model_name " + quoted_value(name) +
                 " is not a model name (letters, digits, '-', '_', '.')"};
  const std::filesystem::path path =
      std::filesystem::path(config_.models_dir) / (name.ends_with(".json") ? name : name + ".json");
  std::lock_guard lock(models_mutex_);  // machine data is immutable: one load per name
  if (auto it = models_.find(name); it != models_.end()) return it->second;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return Error{"no model \"" + name + "\" on server " + config_.server_id + " (models: " + [&] {
      std::string list;
      for (const std::string& m : model_names()) list += (list.empty() ? "" : ", ") + m;
      return list.empty() ? std::string("none") : list;
    }() + ")"};
  auto model = load_model_file(path.string());
  if (!model) return Error{model.error()};
  models_[name] = model.value();
  return model.value();
}

void Server::list_sessions(const wire::Call& call) {
  wire::Reply reply = reply_to(call);
  {
    std::lock_guard lock(sessions_mutex_);
    for (const auto& [id, h] : sessions_)
      if (!security_ || h->identity == call.identity)  // with security: the caller's own only
        reply.sessions.push_back(
            {id, h->owner, h->robot, h->mode.load(), h->elapsed_s.load(), h->steps.load(), h->missed.load()});
  }
  std::sort(reply.sessions.begin(), reply.sessions.end(),
            [](const wire::SessionInfo& a, const wire::SessionInfo& b) { return a.session < b.session; });
  if (reply.sessions.size() > 4096) reply.sessions.resize(4096);
  send(reply);
}

void Server::run_call(const std::shared_ptr<Hosted>& h, const wire::Call& call) {
  wire::Reply reply = reply_to(call);
  const char* service = wire::service_name(call.service);
  if (stopping_ || h->closed) {
    reply.status = stopping_ ? RrsStatus::ShuttingDown : RrsStatus::UnknownSession;
    reply.text =
        stopping_ ? "the server is shutting down" : std::string(service) + ": the session was closed";
    return send(reply);
  }
  if (!h->broken.empty() && call.service != rds_wire_TERMINATE) {
    reply.status = RrsStatus::InternalError;
    reply.text = h->broken;
    return send(reply);
  }
  const bool streaming = h->runner.has_value();
  if (streaming && call.service != rds_wire_STOP_STREAM && call.service != rds_wire_TERMINATE &&
      !read_only(call.service)) {
    reply.status = RrsStatus::Busy;
    reply.text = std::string(service) + ": the session is streaming a program (STOP_STREAM first)";
    return send(reply);
  }
  try {
    if (call.service == rds_wire_START_STREAM) {
      start_stream(h, call, reply);
    } else if (call.service == rds_wire_STOP_STREAM) {
      if (!streaming) {
        reply.status = RrsStatus::WrongState;
        reply.text = "STOP_STREAM: the session is not streaming";
      } else {
        h->runner.reset();  // the session stays where the stream left it (RESET to start again)
        h->mode = static_cast<int>(Mode::OnDemand);
      }
    } else {
      execute(*h->session, call, reply);
      // A step made: not "need more data", which makes none (its output repeats the last step's).
      const bool stepped = reply.status == RrsStatus::Ok || reply.status == RrsStatus::FinalStep;
      if (call.service == rds_wire_GET_NEXT_STEP && stepped) {
        h->steps++;
        h->elapsed_s = reply.step.elapsed_s;
        publish(*h, reply.step);
      }
      if (reply.status == RrsStatus::SimulationFailed) h->mode = static_cast<int>(Mode::Failed);
      if (call.service == rds_wire_RESET || call.service == rds_wire_SET_INITIAL_POSITION)
        if (reply.status == RrsStatus::Ok) h->mode = static_cast<int>(Mode::OnDemand);
    }
  } catch (const std::exception& e) {  // a bug or out of memory in one session: it is left broken
    h->broken =
        std::string(service) + ": the session failed inside the server (" + e.what() + "); TERMINATE it";
    h->mode = static_cast<int>(Mode::Failed);
    reply.status = RrsStatus::InternalError;
    reply.text = h->broken;
    spdlog::error("session {}: {}", h->id, h->broken);
  }
  if (call.service == rds_wire_TERMINATE) {
    close_session(h, "terminated by its client");  // the slot is free before the reply
    forget_state(*h);
  }
  send(reply);
}

void Server::start_stream(const std::shared_ptr<Hosted>& h, const wire::Call& call, wire::Reply& reply) {
  Session& s = *h->session;
  const double pace = call.pace < 0 ? config_.pace : call.pace;
  if (!valid_pace(pace)) {
    reply.status = RrsStatus::InvalidArgument;
    reply.text =
        "START_STREAM: pace must be 0 (as fast as possible), in [0.001, 1000] × real time, or < 0: the "
        "server's";
    return;
  }
  const uint64_t queued = s.messages_queued();
  auto started = ProgramRunner::start(s, call.program, call.setup, false);  // messages stay for GET_MESSAGE
  if (!started) {
    reply.status = RrsStatus::InvalidArgument;
    reply.text = "START_STREAM: " + started.error();
    const RcsMessage* m = s.message_since(queued);  // (the runner may have fetched it for its text)
    reply.code = static_cast<int32_t>(m ? m->code : RcsCode::InvalidRequest);
    return;
  }
  h->runner.emplace(std::move(started).value());
  h->stream_messages = s.messages_queued();
  h->pace = pace;
  h->mode = static_cast<int>(Mode::Streaming);
  spdlog::info("session {} streams {} motions ({})", h->id, call.program.motions.size(),
               pace == 0 ? std::string("as fast as possible") : "pace " + std::to_string(pace));
  if (pace == 0) return pool_->post(h->strand, [this, h] { stream_step(h); });
  h->due = on_pace_grid(Clock::now());
  pool_->post_at(h->due, h->strand, [this, h] { stream_step(h); });
}

void Server::stream_step(const std::shared_ptr<Hosted>& h) {
  if (stopping_ || h->closed || !h->runner) return;
  if (h->pace > 0) note_start_delay(Clock::now() - h->due);
  StepOutput& out = h->out;
  try {
    const bool more = h->runner->next(out);
    if (more) {
      h->steps++;
      h->elapsed_s = out.elapsed_s;
      publish(*h, out);
    } else {
      const RunResult r = h->runner->result();
      const int32_t status = r.ok ? 1 : !r.stopped.empty() ? -1000 : static_cast<int32_t>(r.status);
      h->mode = static_cast<int>(r.ok ? Mode::StreamDone : Mode::Failed);  // before a reader hears of the end
      h->runner.reset();
      // Why it failed: the runner's reason, or the session's message about it (which stays for GET_MESSAGE).
      const RcsMessage* cause =
          r.ok || !r.stopped.empty() ? nullptr : h->session->message_since(h->stream_messages);
      publish(*h, StepOutput{}, status, r.cycle_time_s, cause ? cause->text : r.stopped);  // the end: no step
      spdlog::info("session {} stream ended: {} after {:.3f} s simulated", h->id,
                   r.ok                ? std::string("every motion executed")
                   : r.stopped.empty() ? to_string(r.status)
                                       : r.stopped,
                   r.simulated_s);
      return;
    }
  } catch (const std::exception& e) {
    h->broken =
        std::string("streaming: the session failed inside the server (") + e.what() + "); TERMINATE it";
    h->mode = static_cast<int>(Mode::Failed);
    h->runner.reset();
    publish(*h, StepOutput{}, static_cast<int32_t>(RrsStatus::InternalError), 0, h->broken);
    spdlog::error("session {}: {}", h->id, h->broken);
    return;
  }
  if (h->pace == 0) return pool_->post(h->strand, [this, h] { stream_step(h); });
  const auto cycle = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(h->session->timing().ipo_cycle / h->pace));
  const auto now = Clock::now();
  h->due += cycle;     // the next step's deadline, on the stream's own clock (no drift)
  if (now > h->due) {  // this step finished after the next was due: a missed cycle
    h->missed++;
    missed_total_++;
    // On at the next slot of the stream's own clock rather than in a burst, and not at `now`: the streams
    // late in one stall would all come due together after it.
    h->due += cycle * ((now - h->due) / cycle + 1);
  }
  pool_->post_at(h->due, h->strand, [this, h] { stream_step(h); });
}

// The closed session's instance of the state topic is unregistered (on its strand, after its last sample:
// the writer lets go of its history and readers see the instance end), then its slot is free for the next
// session. Cyclone 0.10.2 keeps every key a writer has written even after the unregister (the writer
// history's instance index does not release its key-map entry, ~250 B: fixed upstream in 0.11), so a key per
// session made a server that opens and closes sessions for days grow by that much per session (the soak
// found it with heaptrack); with the slot as the key the keys are as many as sessions hosted at once.
void Server::forget_state(const Hosted& h) {
  if (h.state_seq > 0 && h.outlet) {  // it wrote a state sample
    rds_wire_State key{};
    wire::copy_text(key.server_id, config_.server_id);
    key.slot = h.slot;
    dds_unregister_instance(h.outlet->state.get(), &key);
  }
  std::lock_guard lock(sessions_mutex_);
  free_slots_.push_back(h.slot);
}

uint32_t Server::take_slot() {
  if (free_slots_.empty()) return next_slot_++;
  const uint32_t slot = free_slots_.back();
  free_slots_.pop_back();
  return slot;
}

void Server::close_session(const std::shared_ptr<Hosted>& h, const char* why) {
  {
    std::lock_guard lock(sessions_mutex_);
    sessions_.erase(h->id);
  }
  h->closed = true;
  spdlog::info("session {} closed ({}): {} steps, {:.3f} s simulated", h->id, why, h->steps.load(),
               h->elapsed_s.load());
}

bool Server::reclaim(const dds::Guid& client, bool idle) {
  const char* why = idle ? "no request for the reclaim time" : "the client left";
  std::vector<std::shared_ptr<Hosted>> owned;
  bool streaming = false;
  {
    std::lock_guard lock(sessions_mutex_);
    for (const auto& [id, h] : sessions_) {
      if (h->owner != client) continue;
      if (idle && h->mode == static_cast<int>(Mode::Streaming))
        streaming = true;  // in use: the server is running it
      else
        owned.push_back(h);
    }
  }
  if (!streaming) {
    std::lock_guard lock(matched_mutex_);
    matched_.erase(client);
    unmatched_.erase(client);
    if (!idle) left_[client] = Clock::now();  // no more replies to it (send)
  }
  if (!idle) {  // its instance of the reply topic goes (the writer would keep one per client ever served)
    rds_wire_Reply key{};
    key.client_hi = client.hi, key.client_lo = client.lo;
    if (Outlet* o = client_outlet(client)) dds_unregister_instance(o->reply.get(), &key);
    std::lock_guard lock(matched_mutex_);
    client_outlets_.erase(client);
  }
  for (const auto& h : owned) {
    close_session(h, why);
    pool_->post(h->strand, [this, h] {
      if (h->session) h->session->terminate();
      h->runner.reset();
      forget_state(*h);
    });
  }
  if (!owned.empty())
    spdlog::warn("client {}: {} session(s) reclaimed ({})", client.hex(), owned.size(), why);
  return streaming;
}

}  // namespace rds::server
