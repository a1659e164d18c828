// Who sent a request and where the answers to it go (docs/security.md): the participant behind a request
// writer and, with DDS Security, the partition it writes in (the authenticated identity); the writers of
// replies, state streams and job progress in the partition of each identity (an outlet).
#include <spdlog/spdlog.h>

#include <cstring>

#include "server/hosted.hpp"
#include "server/server.hpp"

namespace rds::server {

Expected<Outlet*> Server::outlet(const std::string& identity) {
  std::lock_guard lock(outlets_mutex_);
  if (auto it = outlets_.find(identity); it != outlets_.end()) return it->second.get();
  auto o = std::make_unique<Outlet>();
  const std::string of = identity.empty() ? "" : " of " + identity;
  std::string bad = dds::make_into(wire::in_partition(participant_.get(), identity, true),
                                   ("creating the publisher" + of).c_str(), o->publisher);
  const dds_entity_t pub = o->publisher.get();
  for (const auto& [h, what, into] :
       {std::tuple{dds_create_writer(pub, topics_.reply.get(), wire::reply_qos().get(), nullptr),
                   "the reply writer", &o->reply},
        std::tuple{dds_create_writer(pub, topics_.state.get(), wire::state_qos().get(), nullptr),
                   "the state writer", &o->state},
        std::tuple{dds_create_writer(pub, topics_.job.get(), wire::job_qos().get(), nullptr),
                   "the job writer", &o->job}})
    if (bad.empty()) bad = dds::make_into(h, (std::string("creating ") + what + of).c_str(), *into);
  if (!bad.empty()) return Error{bad};
  return outlets_.emplace(identity, std::move(o)).first->second.get();
}

Outlet* Server::outlet_of(const std::string& identity) {
  if (!security_) return default_outlet_;
  auto o = outlet(identity);
  if (!o) spdlog::error("the DDS writers of {}: {}", identity, o.error());
  return o ? o.value() : nullptr;
}

Outlet* Server::client_outlet(const dds::Guid& client) {
  if (!security_) return default_outlet_;
  std::lock_guard lock(matched_mutex_);
  auto it = client_outlets_.find(client);
  return it == client_outlets_.end() ? nullptr : it->second;
}

const Server::Sender* Server::sender_of(dds_instance_handle_t writer) {
  if (auto it = senders_.find(writer); it != senders_.end()) return &it->second;
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(request_reader_.get(), writer);
  if (!e) return nullptr;  // gone already
  Sender s{dds::guid_of(e->participant_key), {}, false};
  if (security_) {  // the one partition its permissions let it write in: its identity
    uint32_t n = 0;
    char** names = nullptr;
    if (dds_qget_partition(e->qos, &n, &names)) {
      if (n == 1 && names[0][0] && !std::strpbrk(names[0], "*?[]")) s.identity = names[0];
      for (uint32_t k = 0; k < n; ++k) dds_free(names[k]);
      dds_free(names);
    }
    if (s.identity.empty()) {
      s.refused = true;
      spdlog::warn(
          "participant {}: its request writer is not in exactly one partition (its identity): its "
          "requests are dropped",
          s.participant.hex());
    }
  }
  dds_builtintopic_free_endpoint(e);
  return &senders_.emplace(writer, std::move(s)).first->second;
}

bool Server::admit(const Sender& s) {
  std::lock_guard lock(matched_mutex_);
  if (client_outlets_.count(s.participant)) return true;
  auto o = outlet(s.identity);
  if (!o) {
    spdlog::error("client {} ({}): {}", s.participant.hex(), s.identity, o.error());
    return false;
  }
  client_outlets_[s.participant] = o.value();
  return true;
}

void Server::admit_writers() {
  uint32_t status = 0;
  if (dds_take_status(request_reader_.get(), &status, DDS_SUBSCRIPTION_MATCHED_STATUS) < 0 || !status) return;
  dds_instance_handle_t handles[1024];
  const dds_return_t n = dds_get_matched_publications(request_reader_.get(), handles, 1024);
  for (dds_return_t k = 0; k < std::min<dds_return_t>(n, 1024); ++k)
    if (const Sender* s = sender_of(handles[k]); s && !s->refused) admit(*s);
}

}  // namespace rds::server
