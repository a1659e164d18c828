#include "server/server.hpp"

#include <malloc.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <thread>

#include "idl/wire_contract.hpp"
#include "idl/wire_convert.hpp"
#include "server/hosted.hpp"

namespace rds::server {

Server::Server(const ServerConfig& config) : config_(config) {}

Expected<std::unique_ptr<Server>> Server::create(const ServerConfig& config) {
  if (const std::string bad = check_config(config); !bad.empty()) return Error{bad};
  std::unique_ptr<Server> s(new Server(config));
  if (s->config_.server_id.empty()) {
    char host[64] = "rds";
    gethostname(host, sizeof host - 1);
    s->config_.server_id = std::string(host) + "-" + std::to_string(getpid());
  }
  if (s->config_.threads == 0) s->config_.threads = std::max(1u, std::thread::hardware_concurrency());
  if (const std::string bad = s->open_dds(); !bad.empty()) return Error{bad};
  s->pool_ = std::make_unique<WorkerPool>(s->config_.threads);
  if (const std::string bad = s->open_jobs(); !bad.empty()) return Error{bad};
  s->announce();
  return s;
}

Server::~Server() {
  stop();
  if (runner_) runner_->stop();
  if (pool_) pool_->stop();
}

std::string Server::open_dds() {
  // The domain with CYCLONEDDS_URI's configuration and the server's sample size limit; one that exists
  // already (another server in this process, a test's) is used as it is.
  if (!config_.secure.empty()) {
    auto security = wire::read_security_file(config_.secure);
    if (!security) return "--secure: " + security.error();
    security_ = std::move(security).value();
  }
  const dds_entity_t domain =
      dds_create_domain(config_.domain_id, wire::server_dds_config(security_).c_str());
  if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET)
    return dds::failure("creating the DDS domain", domain);
  if (domain > 0) domain_ = dds::Entity(domain);
  std::string bad = dds::make_into(dds_create_participant(config_.domain_id, nullptr, nullptr),
                                   security_ ? "creating the DDS participant with DDS Security (the Cyclone "
                                               "log above says why it was refused)"
                                             : "creating the DDS participant",
                                   participant_);
  if (!bad.empty()) return bad;
  auto topics = wire::make_topics(participant_.get());
  if (!topics) return topics.error();
  topics_ = std::move(topics).value();
  const dds_entity_t p = participant_.get();
  // With security the requests of every client, each in its own partition ("*" matches them all); the
  // announcement stays in the default partition, where every authenticated participant finds it.
  if (bad = dds::make_into(
          security_ ? wire::in_partition(p, "*", false) : dds_create_subscriber(p, nullptr, nullptr),
          "creating the request subscriber", request_subscriber_);
      !bad.empty())
    return bad;
  for (const auto& [h, what, into] :
       {std::tuple{dds_create_reader(request_subscriber_.get(), topics_.request.get(),
                                     wire::request_qos().get(), nullptr),
                   "creating the request reader", &request_reader_},
        std::tuple{dds_create_writer(p, topics_.announce.get(), wire::announce_qos().get(), nullptr),
                   "creating the announcement writer", &announce_writer_},
        std::tuple{dds_create_waitset(p), "creating the waitset", &waitset_},
        std::tuple{dds_create_guardcondition(p), "creating the stop guard", &stop_guard_}}) {
    if (bad = dds::make_into(h, what, *into); !bad.empty()) return bad;
  }
  if (!security_) {
    auto o = outlet("");
    if (!o) return o.error();
    default_outlet_ = o.value();
  }
  // Every sample state: valid requests, and the invalid samples that say a client's writer has gone.
  if (bad = dds::make_into(dds_create_readcondition(request_reader_.get(), DDS_ANY_STATE),
                           "creating the read condition", request_cond_);
      !bad.empty())
    return bad;
  for (const dds::Entity* e : {&request_cond_, &stop_guard_})
    if (const dds_return_t rc = dds_waitset_attach(waitset_.get(), e->get(), e->get()); rc < 0)
      return dds::failure("attaching to the waitset", rc);
  // With security, a client's request writer matching wakes the dispatcher too (admit_writers).
  if (security_) {
    dds_set_status_mask(request_reader_.get(), DDS_SUBSCRIPTION_MATCHED_STATUS);
    if (const dds_return_t rc = dds_waitset_attach(waitset_.get(), request_reader_.get(), 0); rc < 0)
      return dds::failure("attaching to the waitset", rc);
  }
  return {};
}

void Server::stop() {
  if (stopping_.exchange(true)) return;
  if (stop_guard_) dds_set_guardcondition(stop_guard_.get(), true);
}

void Server::run() {
  spdlog::info("rds-server {} serving on domain {}: {} sessions at most, {} worker threads, models from {}",
               config_.server_id, config_.domain_id, config_.capacity, config_.threads, config_.models_dir);
  if (store_)
    spdlog::info("job queue in {}/jobs.sqlite: {} job workers", config_.data_dir,
                 runner_ ? config_.job_workers : 0);
  last_periodic_ = last_load_log_ = Clock::now();
  // At most 16 batches of 64 before the periodic work gets its turn: a flood of requests cannot starve the
  // announcement and the reclaim (nor keep a shutdown waiting).
  auto take_requests = [this] {
    for (int batch = 0; batch < 16; ++batch)
      if (dds::take_each<rds_wire_Request>(
              request_cond_.get(),
              [this](const rds_wire_Request& r, const dds_sample_info_t& info) { dispatch(r, info); }) <= 0)
        break;
  };
  while (!stopping_) {
    dds_attach_t triggered[2];
    dds_waitset_wait(waitset_.get(), triggered, 2, DDS_MSECS(100));
    if (security_) admit_writers();
    take_requests();
    if (Clock::now() - last_periodic_ >= std::chrono::seconds(1)) periodic();
  }
  // Shutting down: the announcement goes, what is queued is answered "server shutting down" (the strands'
  // tasks see stopping_), then every session is terminated.
  announce(true);
  take_requests();
  if (runner_)
    runner_->stop();  // running conditions end at their next IPO step; the jobs go back to the queue
  pool_->stop();
  std::vector<std::shared_ptr<Hosted>> all;
  {
    std::lock_guard lock(sessions_mutex_);
    for (auto& [id, h] : sessions_) all.push_back(h);
    sessions_.clear();
  }
  for (const auto& h : all) {
    if (h->session) h->session->terminate();
    h->closed = true;
  }
  spdlog::info("rds-server {} stopped: {} sessions terminated", config_.server_id, all.size());
}

void Server::dispatch(const rds_wire_Request& r, const dds_sample_info_t& info) {
  const dds::Guid client{r.client_hi, r.client_lo};
  if (!info.valid_data) {  // the client's writer is gone (closed, or its liveliness lost)
    if (info.instance_state != DDS_ALIVE_INSTANCE_STATE) {
      reclaim(client, false);
      last_seen_.erase(client);
      std::erase_if(senders_, [&](const auto& s) { return s.second.participant == client; });
    }
    return;
  }
  if (config_.server_id != r.server_id) return;  // for another server on the domain
  // A request in another client's name is dropped: the client id it carries must be its writer's participant
  // (with security, one that authenticated), or a client could drive another's sessions by copying its id.
  const Sender* from = sender_of(info.publication_handle);
  if (!from || from->refused) return;
  if (from->participant != client) {
    if (!from->warned)
      spdlog::warn("participant {} sent requests in the name of client {}: dropped", from->participant.hex(),
                   client.hex());
    from->warned = true;
    return;
  }
  if (security_ && !admit(*from)) return;
  last_seen_[client] = Clock::now();
  // A request after its writer went away: it is back (a lease that lapsed and came back). Only this thread
  // changes left_, so it may look without the lock.
  if (!left_.empty()) {
    std::lock_guard lock(matched_mutex_);
    left_.erase(client);
  }
  wire::Call call;
  const Problem bad = wire::decode(r, call);
  if (security_) call.identity = from->identity;  // who asks is who authenticated, whatever the payload says
  if (stopping_ || bad) {
    wire::Reply reply = reply_to(call);
    reply.status = stopping_ ? RrsStatus::ShuttingDown : RrsStatus::BadRequest;
    reply.text = stopping_ ? "the server is shutting down" : bad->text();
    send(reply);
    return;
  }
  route(std::move(call));
}

wire::Reply Server::reply_to(const wire::Call& call) const {
  wire::Reply r;
  r.client = call.client;
  r.seq = call.seq;
  r.session = call.session;
  r.service = call.service;
  return r;
}

bool Server::reader_matched(const dds::Guid& client, dds_entity_t reply_writer) {
  {
    std::lock_guard lock(matched_mutex_);
    if (matched_.count(client)) return true;
  }
  dds_instance_handle_t handles[256];
  const dds_return_t n = dds_get_matched_subscriptions(reply_writer, handles, 256);
  bool found = false;
  std::lock_guard lock(matched_mutex_);
  for (dds_return_t k = 0; k < std::min<dds_return_t>(n, 256); ++k) {
    dds_builtintopic_endpoint_t* e = dds_get_matched_subscription_data(reply_writer, handles[k]);
    if (!e) continue;
    const dds::Guid g = dds::guid_of(e->participant_key);  // a client is its participant
    matched_.insert(g);
    found |= g == client;
    dds_builtintopic_free_endpoint(e);
  }
  return found;
}

void Server::send(const wire::Reply& reply) {
  // A reply written before this writer has matched the client's reader would be lost (dds.md §2.3): wait a
  // little for the match, as a new client's first request can arrive before it — once: a client whose reader
  // never matches (a broken or hostile one) must not cost 100 ms per request.
  {
    std::lock_guard lock(matched_mutex_);
    if (left_.count(reply.client)) return;  // gone, and its reader with it (its instance is unregistered)
  }
  Outlet* o = client_outlet(reply.client);
  if (!o) return;  // (with security: a client that never sent a request through dispatch)
  const dds_entity_t writer = o->reply.get();
  if (!reader_matched(reply.client, writer)) {
    bool wait = false;
    {
      std::lock_guard lock(matched_mutex_);
      wait = unmatched_.insert(reply.client).second;
    }
    for (int k = 0; wait && k < 20 && !reader_matched(reply.client, writer); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  wire::EncodedReply e;
  wire::encode(reply, e);
  if (const dds_return_t rc = dds_write(writer, &e.sample); rc < 0)
    spdlog::warn("reply {} to client {}: {}", reply.seq, reply.client.hex(), dds_strretcode(rc));
}

void Server::publish(Hosted& h, const StepOutput& out, int32_t stream_status, double cycle_time,
                     const std::string& stopped) {
  ++h.state_seq;  // counted also when nobody listens: a viewer that comes later sees the steps it missed
  // Nobody subscribed (volatile: no late joiner would get the sample either): no sample. Serialising one
  // costs about as much as a kinematic-only step (docs/PERFORMANCE.md).
  dds_publication_matched_status_t matched;
  const dds_entity_t writer = h.outlet->state.get();
  if (dds_get_publication_matched_status(writer, &matched) == 0 && matched.current_count == 0) return;
  rds_wire_State s{};
  wire::copy_text(s.server_id, config_.server_id);
  s.slot = h.slot;
  s.session = h.id;
  s.step = h.state_seq;
  wire::to_wire(out, s.output);
  s.stream_status = stream_status;
  s.cycle_time_s = cycle_time;
  wire::copy_text(s.stopped, stopped);
  dds_write(writer, &s);
}

void Server::Worst::note(int64_t v) {
  for (int64_t worst = ns; v > worst;)
    if (ns.compare_exchange_weak(worst, v)) break;
}

void Server::note_start_delay(Clock::duration delay) {
  const int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(delay).count();
  worst_start_load_.note(ns);
  worst_start_second_.note(ns);
}

std::vector<std::string> Server::model_names() const {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& f : std::filesystem::directory_iterator(config_.models_dir, ec))
    if (f.path().extension() == ".json") names.push_back(f.path().stem().string());
  std::sort(names.begin(), names.end());
  if (names.size() > 256) names.resize(256);
  return names;
}

void Server::announce(bool withdraw) {
  const std::vector<std::string> models = model_names();
  std::vector<std::array<char, 129>> names(models.size());  // the IDL's string<128>
  for (size_t k = 0; k < models.size(); ++k) {
    const size_t n = std::min<size_t>(models[k].size(), 128);
    models[k].copy(names[k].data(), n);
    names[k][n] = '\0';
  }
  rds_wire_Announcement a{};
  wire::copy_text(a.server_id, config_.server_id);
  wire::copy_text(a.version, "rds-server 0.4 (RRS-I over DDS, " + std::string(wire::kWireVersion) + ")");
  a.models._maximum = a.models._length = static_cast<uint32_t>(names.size());
  a.models._buffer = reinterpret_cast<char(*)[129]>(names.data());
  {
    std::lock_guard lock(sessions_mutex_);
    a.sessions = static_cast<int32_t>(sessions_.size());
  }
  a.capacity = config_.capacity;
  a.load = load_;
  a.threads = config_.threads;
  wire::copy_text(a.address_hints, config_.address_hints);
  a.pid = getpid();
  a.missed = missed_total_;
  a.shutting_down = withdraw;
  a.job_workers = !store_ ? -1 : runner_ ? config_.job_workers : 0;
  if (withdraw) {  // said first, then disposed: a client tells a shutdown from a lost server
    dds_write(announce_writer_.get(), &a);
    dds_writedispose(announce_writer_.get(), &a);
  } else {
    dds_write(announce_writer_.get(), &a);
  }
}

void Server::periodic() {
  const auto now = Clock::now();
  load_ = pool_->take_load();
  announce();
  // The free memory of every malloc arena back to the system: the server's threads (workers, Cyclone's) each
  // allocate in an arena of their own and free what others allocated, and without this each arena would keep
  // its high-water mark; the resident set then follows what is in use (docs/reliability.md "Load").
  malloc_trim(0);
  // Clients silent for reclaim_s lose their on-demand sessions (a streaming session is in use).
  for (auto it = last_seen_.begin(); it != last_seen_.end();) {
    if (std::chrono::duration<double>(now - it->second).count() <= config_.reclaim_s) {
      ++it;
    } else if (reclaim(it->first, true)) {
      it->second = now;  // it has a stream running: looked at again one reclaim time later
      ++it;
    } else {
      it = last_seen_.erase(it);
    }
  }
  // Late paced steps are warned of once a second at most, with how late the worst one started: when they
  // come, and whether the server was waiting (a start long after due) or computing (a start on time).
  const double worst_ms = worst_start_second_.take_ms();
  if (const uint64_t late = missed_total_; late > late_reported_) {
    spdlog::warn("{} paced steps late in the last second; the latest started {:.2f} ms after it was due",
                 late - late_reported_, worst_ms);
    late_reported_ = late;
  }
  if (config_.load_log_s > 0 &&
      std::chrono::duration<double>(now - last_load_log_).count() >= config_.load_log_s) {
    last_load_log_ = now;
    size_t open = 0, streaming = 0;
    {
      std::lock_guard lock(sessions_mutex_);
      open = sessions_.size();
      for (auto& [id, h] : sessions_) streaming += h->mode == static_cast<int>(Mode::Streaming);
    }
    const double worst_line_ms = worst_start_load_.take_ms();
    spdlog::info(
        "load: {} sessions ({} streaming) of {}, workers {:.0f} % busy, {} paced steps late in all{}", open,
        streaming, config_.capacity, 100 * load_.load(), missed_total_.load(),
        worst_line_ms > 0 ? fmt::format(", the latest paced step since the last line started {:.2f} ms "
                                        "after it was due",
                                        worst_line_ms)
                          : std::string());
  }
  {
    std::lock_guard lock(matched_mutex_);  // a client that left a minute ago has no call queued any more
    std::erase_if(left_, [&](const auto& e) { return now - e.second > std::chrono::seconds(60); });
  }
  last_periodic_ = now;
}

}  // namespace rds::server
