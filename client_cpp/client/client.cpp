#include "client_cpp/client/client.hpp"

#include <algorithm>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

#include "idl/endpoints.hpp"
#include "idl/wire_convert.hpp"

namespace rds::client {
namespace {

using Clock = std::chrono::steady_clock;

// Replies and state samples are filtered where they arrive (Cyclone's reader-side topic filter on this
// client's own topic entity): a client's cache holds only its own.
bool own_reply(const void* sample, void* arg) {
  const auto* r = static_cast<const rds_wire_Reply*>(sample);
  const auto* id = static_cast<const dds::Guid*>(arg);
  return r->client_hi == id->hi && r->client_lo == id->lo;
}

struct StateKey {
  std::string server;
  uint64_t session;
};
bool own_state(const void* sample, void* arg) {
  const auto* s = static_cast<const rds_wire_State*>(sample);
  const auto* want = static_cast<const StateKey*>(arg);
  return s->session == want->session && want->server == s->server_id;
}

ServerInfo info_of(const rds_wire_Announcement& a) {
  ServerInfo s;
  s.id = a.server_id;
  s.version = a.version;
  for (uint32_t k = 0; k < a.models._length; ++k) s.models.emplace_back(a.models._buffer[k]);
  s.sessions = a.sessions, s.capacity = a.capacity, s.threads = a.threads;
  s.load = a.load;
  s.address_hints = a.address_hints;
  s.pid = a.pid;
  s.missed = a.missed;
  s.job_workers = a.job_workers;
  return s;
}

Reply failed(RrsStatus status, std::string text) {
  Reply r;
  r.status = status;
  r.text = std::move(text);
  return r;
}

}  // namespace

struct Client::Impl {
  ClientOptions options;
  dds::Entity domain;  // with security (first made, last deleted)
  dds::Entity participant, publisher, subscriber, reply_topic, request_writer, reply_reader, announce_reader,
      announce_cond, waitset, stop_guard;
  wire::Topics topics;
  dds::Guid id;
  std::thread receiver;
  mutable std::mutex mutex;
  std::condition_variable changed;          // the announcements changed
  std::map<std::string, ServerInfo> alive;  // by server id
  std::map<std::string, bool> lost;         // servers seen gone (true: lost, false: withdrawn at shutdown)
  struct Pending {
    std::string server;
    std::promise<Reply> promise;
  };
  std::map<int64_t, Pending> pending;
  int64_t next_seq = 1;
  bool stopping = false;

  std::string open();
  void take_replies(dds_entity_t reader);
  void receive();
  void server_gone(const std::string& server, bool lost_liveliness);
};

std::string Client::Impl::open() {
  std::optional<wire::Security> security;
  if (!options.secure.empty()) {
    auto s = wire::read_security_file(options.secure);
    if (!s) return s.error();
    security = std::move(s).value();
    const dds_entity_t d = dds_create_domain(options.domain_id, wire::dds_config("", security).c_str());
    if (d == DDS_RETCODE_PRECONDITION_NOT_MET)
      return "DDS domain " + std::to_string(options.domain_id) +
             " is open in this process already: with DDS Security a process has one identity per domain "
             "(Cyclone 0.10)";
    if (d < 0) return dds::failure("creating the DDS domain with DDS Security", d);
    domain = dds::Entity(d);
  }
  std::string bad =
      dds::make_into(dds_create_participant(options.domain_id, nullptr, nullptr),
                     security ? "creating the DDS participant with DDS Security (the Cyclone log "
                                "says why it was refused)"
                              : "creating the DDS participant",
                     participant);
  if (!bad.empty()) return bad;
  // With security the RRS and job topics in this identity's partition, the one its permissions grant it.
  const std::string partition = security ? security->identity : "";
  if (bad = dds::make_into(wire::in_partition(participant.get(), partition, true), "creating the publisher",
                           publisher);
      !bad.empty())
    return bad;
  if (bad = dds::make_into(wire::in_partition(participant.get(), partition, false), "creating the subscriber",
                           subscriber);
      !bad.empty())
    return bad;
  auto guid = dds::guid_of(participant.get());
  if (!guid) return guid.error();
  id = guid.value();
  auto t = wire::make_topics(participant.get());
  if (!t) return t.error();
  topics = std::move(t).value();
  // A topic entity of our own for the replies, filtered to this client before the reader is made on it.
  if (bad = dds::make_into(
          dds_create_topic(participant.get(), &rds_wire_Reply_desc, wire::kReplyTopic, nullptr, nullptr),
          "creating the reply topic", reply_topic);
      !bad.empty())
    return bad;
  dds_set_topic_filter_and_arg(reply_topic.get(), own_reply, &id);
  const dds_entity_t p = participant.get();
  // Replies are taken in a data-available listener, on Cyclone's receive thread: it only hands each reply to
  // the promise its caller waits on, so a call's reply wakes the caller directly (no thread in between —
  // one wake-up less per call). Announcements, which may need more work, go through the receiver thread.
  std::unique_ptr<dds_listener_t, decltype(&dds_delete_listener)> replies_listener(dds_create_listener(this),
                                                                                   &dds_delete_listener);
  dds_lset_data_available(replies_listener.get(),
                          [](dds_entity_t r, void* impl) { static_cast<Impl*>(impl)->take_replies(r); });
  for (const auto& [h, what, into] :
       {std::tuple{
            dds_create_writer(publisher.get(), topics.request.get(), wire::request_qos().get(), nullptr),
            "creating the request writer", &request_writer},
        std::tuple{dds_create_reader(subscriber.get(), reply_topic.get(), wire::reply_qos().get(),
                                     replies_listener.get()),
                   "creating the reply reader", &reply_reader},
        std::tuple{dds_create_reader(p, topics.announce.get(), wire::announce_qos().get(), nullptr),
                   "creating the announcement reader", &announce_reader},
        std::tuple{dds_create_waitset(p), "creating the waitset", &waitset},
        std::tuple{dds_create_guardcondition(p), "creating the stop guard", &stop_guard}}) {
    if (bad = dds::make_into(h, what, *into); !bad.empty()) return bad;
  }
  if (bad = dds::make_into(dds_create_readcondition(announce_reader.get(), DDS_ANY_STATE),
                           "creating a read condition", announce_cond);
      !bad.empty())
    return bad;
  for (const dds::Entity* e : {&announce_cond, &stop_guard})
    if (const dds_return_t rc = dds_waitset_attach(waitset.get(), e->get(), e->get()); rc < 0)
      return dds::failure("attaching to the waitset", rc);
  receiver = std::thread([this] { receive(); });
  return {};
}

void Client::Impl::server_gone(const std::string& server, bool lost_liveliness) {
  std::vector<std::promise<Reply>> failing;
  {
    std::lock_guard lock(mutex);
    alive.erase(server);
    lost[server] = lost_liveliness;
    for (auto it = pending.begin(); it != pending.end();) {
      if (it->second.server == server) {
        failing.push_back(std::move(it->second.promise));
        it = pending.erase(it);
      } else {
        ++it;
      }
    }
  }
  changed.notify_all();
  for (auto& p : failing)
    p.set_value(lost_liveliness ? failed(RrsStatus::ServerLost,
                                         "server " + server + " went away (its liveliness was lost)")
                                : failed(RrsStatus::ShuttingDown, "server " + server + " shut down"));
}

void Client::Impl::take_replies(dds_entity_t reader) {
  while (dds::take_each<rds_wire_Reply>(reader, [this](const rds_wire_Reply& w, const dds_sample_info_t& i) {
           if (!i.valid_data) return;
           Reply r = wire::decode(w);
           std::unique_lock lock(mutex);
           auto it = pending.find(r.seq);
           if (it == pending.end()) return;  // timed out meanwhile
           std::promise<Reply> p = std::move(it->second.promise);
           pending.erase(it);
           lock.unlock();
           p.set_value(std::move(r));
         }) > 0) {
  }
}

void Client::Impl::receive() {
  for (;;) {
    dds_attach_t triggered[2];
    dds_waitset_wait(waitset.get(), triggered, 2, DDS_MSECS(200));
    {
      std::lock_guard lock(mutex);
      if (stopping) return;
    }
    std::vector<std::pair<std::string, bool>> gone;
    dds::take_each<rds_wire_Announcement>(
        announce_cond.get(), [&](const rds_wire_Announcement& a, const dds_sample_info_t& i) {
          if (i.valid_data && a.shutting_down) {
            gone.emplace_back(a.server_id, false);
          } else if (i.valid_data && i.instance_state == DDS_ALIVE_INSTANCE_STATE) {
            std::lock_guard lock(mutex);
            alive[a.server_id] = info_of(a);
            lost.erase(a.server_id);
            changed.notify_all();
          } else if (i.instance_state != DDS_ALIVE_INSTANCE_STATE) {
            std::lock_guard lock(mutex);  // not alive without saying it stops: lost (its lease ran out)
            const bool said =
                lost.count(a.server_id) ||
                std::any_of(gone.begin(), gone.end(), [&](const auto& g) { return g.first == a.server_id; });
            if (!said) gone.emplace_back(a.server_id, true);
          }
        });
    for (const auto& [server, lost_liveliness] : gone) server_gone(server, lost_liveliness);
  }
}

Client::Client(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Expected<std::unique_ptr<Client>> Client::connect(const ClientOptions& options) {
  if (options.domain_id < 0 || options.domain_id > 232) return Error{"domain id must be in [0, 232]"};
  if (!(options.timeout_s > 0) || options.timeout_s > 3600) return Error{"timeout must be in (0, 3600] s"};
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  if (const std::string bad = impl->open(); !bad.empty()) return Error{bad};
  return std::unique_ptr<Client>(new Client(std::move(impl)));
}

Client::~Client() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  dds_set_guardcondition(impl_->stop_guard.get(), true);
  if (impl_->receiver.joinable()) impl_->receiver.join();
  impl_->reply_reader.reset();  // its listener done (Cyclone waits for a running one) before what it touches
  for (auto& [seq, p] : impl_->pending)
    p.promise.set_value(failed(RrsStatus::ServerLost, "the client closed"));
}

const dds::Guid& Client::id() const {
  return impl_->id;
}
double Client::default_timeout() const {
  return impl_->options.timeout_s;
}
dds_entity_t Client::participant() const {
  return impl_->participant.get();
}
dds_entity_t Client::subscriber() const {
  return impl_->subscriber.get();
}

std::vector<ServerInfo> Client::servers() const {
  std::lock_guard lock(impl_->mutex);
  std::vector<ServerInfo> all;
  for (const auto& [id, s] : impl_->alive) all.push_back(s);
  return all;
}

std::optional<ServerInfo> Client::pick_server(const std::string& id) const {
  std::lock_guard lock(impl_->mutex);
  if (id != "auto") {
    auto it = impl_->alive.find(id);
    return it == impl_->alive.end() ? std::nullopt : std::optional(it->second);
  }
  const ServerInfo* best = nullptr;
  for (const auto& [name, s] : impl_->alive) {
    const int free = s.capacity - s.sessions;
    if (free <= 0 || !wire::other_wire(name, s.version).empty()) continue;  // (one it cannot talk to)
    if (!best || free > best->capacity - best->sessions ||
        (free == best->capacity - best->sessions && s.load < best->load))
      best = &s;
  }
  return best ? std::optional(*best) : std::nullopt;
}

std::optional<ServerInfo> Client::wait_for_server(const std::string& id, double timeout_s) {
  const auto until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  std::unique_lock lock(impl_->mutex);
  for (;;) {
    lock.unlock();
    auto found = pick_server(id);
    // The server's reply writer must have matched our reader too, else the first reply could be lost.
    if (found) {
      dds_subscription_matched_status_t m;
      dds_get_subscription_matched_status(impl_->reply_reader.get(), &m);
      dds_publication_matched_status_t w;
      dds_get_publication_matched_status(impl_->request_writer.get(), &w);
      if (m.current_count > 0 && w.current_count > 0) return found;
    }
    lock.lock();
    if (impl_->changed.wait_until(lock, std::min(until, Clock::now() + std::chrono::milliseconds(20))) ==
            std::cv_status::timeout &&
        Clock::now() >= until)
      return std::nullopt;
  }
}

std::future<Reply> Client::call_async(const std::string& server, Call call) {
  return start(server, call);
}

std::future<Reply> Client::start(const std::string& server, Call& call) {
  std::promise<Reply> promise;
  std::future<Reply> future = promise.get_future();
  {
    std::lock_guard lock(impl_->mutex);
    call.seq = impl_->next_seq++;
    call.client = impl_->id;
    call.server_id = server;
    if (auto it = impl_->lost.find(server); it != impl_->lost.end() && !impl_->alive.count(server)) {
      promise.set_value(failed(it->second ? RrsStatus::ServerLost : RrsStatus::ShuttingDown,
                               "server " + server + (it->second ? " went away" : " shut down")));
      return future;
    }
    impl_->pending[call.seq] = {server, std::move(promise)};
  }
  wire::EncodedCall e;
  wire::encode(call, e);
  if (const dds_return_t rc = dds_write(impl_->request_writer.get(), &e.sample); rc < 0) {
    std::lock_guard lock(impl_->mutex);
    auto it = impl_->pending.find(call.seq);
    if (it != impl_->pending.end()) {
      it->second.promise.set_value(failed(RrsStatus::ServerLost, dds::failure("sending the request", rc)));
      impl_->pending.erase(it);
    }
  }
  return future;
}

Reply Client::call(const std::string& server, Call call, double timeout_s) {
  if (timeout_s < 0) timeout_s = impl_->options.timeout_s;
  std::future<Reply> f = start(server, call);
  if (f.wait_for(std::chrono::duration<double>(timeout_s)) == std::future_status::ready) return f.get();
  std::unique_lock lock(impl_->mutex);
  if (impl_->pending.erase(call.seq) == 0) {  // the reply came just now
    lock.unlock();
    return f.get();
  }
  const bool gone = !impl_->alive.count(server);
  return failed(gone ? RrsStatus::ServerLost : RrsStatus::Timeout,
                std::string(wire::service_name(call.service)) + ": no reply from server " + server +
                    " within " + format_text("%g s", timeout_s) + (gone ? " (the server is gone)" : ""));
}

std::pair<Reply, std::unique_ptr<RemoteSession>> Client::open(const std::string& server, const Open& o,
                                                              double timeout_s) {
  const std::optional<ServerInfo> picked = pick_server(server);
  if (!picked)
    return {
        failed(RrsStatus::NoServer, server == "auto" ? "INITIALIZE: no server with free capacity discovered"
                                                     : "INITIALIZE: no server " + server + " discovered"),
        nullptr};
  if (const std::string why = wire::other_wire(picked->id, picked->version); !why.empty())
    return {failed(RrsStatus::NoServer, "INITIALIZE: " + why), nullptr};
  Call c;
  c.service = rds_wire_INITIALIZE;
  c.model_name = o.model_name;
  c.model_json = o.model_json;
  c.options = o.options;
  Reply r = call(picked->id, std::move(c), timeout_s);
  if (r.status != RrsStatus::Ok) return {std::move(r), nullptr};
  auto s = std::make_unique<RemoteSession>(*this, picked->id, r.session, r.axes);
  return {std::move(r), std::move(s)};
}

Reply Client::list_sessions(const std::string& server, double timeout_s) {
  Call c;
  c.service = rds_wire_LIST_SESSIONS;
  return call(server, std::move(c), timeout_s);
}

struct StateSubscription::Impl {
  StateKey key;
  dds::FilteredReader r;
};

StateSubscription::~StateSubscription() = default;

std::unique_ptr<StateSubscription> Client::subscribe(const std::string& server, uint64_t session) {
  std::unique_ptr<StateSubscription> s(new StateSubscription);
  s->impl_ = std::make_unique<StateSubscription::Impl>();
  s->impl_->key = {server, session};
  s->impl_->r.open(impl_->subscriber.get(), &rds_wire_State_desc, wire::kStateTopic, own_state,
                   &s->impl_->key, wire::state_qos().get());
  return s;
}

std::optional<StateSample> StateSubscription::next(double timeout_s) {
  std::optional<StateSample> got;
  impl_->r.take_one<rds_wire_State>(timeout_s, [&](const rds_wire_State& w) {
    got =
        StateSample{w.session, w.step, wire::from_wire(w.output), w.stream_status, w.cycle_time_s, w.stopped};
  });
  return got;
}

bool StateSubscription::wait_matched(double timeout_s) {
  return impl_->r.wait_matched(timeout_s);
}

}  // namespace rds::client
