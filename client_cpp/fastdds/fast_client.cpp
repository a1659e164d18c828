#include "client_cpp/fastdds/fast_client.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <thread>

#include "rdsPubSubTypes.h"
#include "sim/rcs/messages.hpp"

namespace rds::fastdds {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using Clock = std::chrono::steady_clock;

namespace {

Duration_t seconds(double s) {
  return Duration_t(s);
}

Duration_t nanoseconds(int64_t ns) {
  return Duration_t(static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000));
}

// Every reader's and writer's history: Fast DDS preallocates each slot at the type's maximum serialized size
// by default, megabytes for a Reply (sequence<JobFile, 10010>, ...); allocate per sample instead.
constexpr auto kMemory = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;

// The QoS of idl/endpoints.cpp, as a Fast DDS reader or writer must ask or offer it to match rds-server's.
dds::DataReaderQos reader_qos(bool transient_local, int32_t depth) {
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.endpoint().history_memory_policy = kMemory;
  return q;
}

dds::DataWriterQos request_qos() {
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = seconds(1);
  q.durability().kind = dds::VOLATILE_DURABILITY_QOS;  // (Fast DDS's writer default is transient-local)
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = wire::kCallWindow;
  // The server's request reader asks for this lease; Fast DDS offers an infinite one by default, which is
  // incompatible: the two would never match.
  q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = nanoseconds(wire::kLivelinessLeaseNs);
  q.liveliness().announcement_period = nanoseconds(wire::kLivelinessLeaseNs / 3);
  q.writer_data_lifecycle().autodispose_unregistered_instances = false;
  // A HEARTBEAT among the fragments of the writer's first fragmented sample (over ~64 KiB: a model document
  // sent inline) makes Cyclone 0.10.2's volatile reader skip that sample (docs/wire.md); without
  // piggybacked heartbeats the sample is whole before the first HEARTBEAT.
  q.reliable_writer_qos().disable_heartbeat_piggyback = true;
  q.endpoint().history_memory_policy = kMemory;
  return q;
}

// Fast DDS's names for the builtin security plugins and their files (the DDS Security spec's, 9.3.1, 9.4.1).
void add_security(const wire::Security& s, dds::DomainParticipantQos& q) {
  auto& p = q.properties().properties();
  auto file = [](const std::string& path) { return "file://" + path; };  // (absolute: file:///...)
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(s.identity_ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(s.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(s.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(s.permissions_ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(s.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(s.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

dds::DomainParticipantQos participant_qos(const ParticipantOptions& t) {
  dds::DomainParticipantQos q = dds::PARTICIPANT_QOS_DEFAULT;
  q.name("rds-fastdds");
  // UDPv4 on the one interface only, no shared-memory transport (Cyclone cannot use Fast DDS's).
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back(t.interface);
  // Discovery goes to the unicast ports of participant indices 0..15 on each peer: Cyclone with
  // ParticipantIndex auto (multicast off) takes the lowest free index per host.
  udp->maxInitialPeersRange = 16;
  q.transport().user_transports.push_back(udp);
  q.transport().use_builtin_transports = false;
  for (const std::string& peer : t.peers) {
    eprosima::fastrtps::rtps::Locator_t l;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(l, peer);
    q.wire_protocol().builtin.initialPeersList.push_back(l);
  }
  // A lost client is reclaimed by the server's request liveliness (1.5 s); the participant's own lease need
  // not be as short, but Fast DDS's default (20 s, announced every 3 s) makes discovery slow to settle.
  q.wire_protocol().builtin.discovery_config.leaseDuration = seconds(10);
  q.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = seconds(1);
  if (t.security) add_security(*t.security, q);
  return q;
}

ServerSeen seen(const fw::Announcement& a) {
  ServerSeen s{a.server_id().c_str(), a.version().c_str(), {}, a.sessions(), a.capacity(), a.pid(),
               a.shutting_down()};
  for (const auto& m : a.models()) s.models.push_back(m.c_str());
  return s;
}

}  // namespace

struct Client::Impl {
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber *subscriber = nullptr, *announce_subscriber = nullptr;
  dds::DataWriter* request = nullptr;
  dds::DataReader *reply = nullptr, *state = nullptr, *announce = nullptr;
  wire::ClientId id;
  int64_t seq = 0;
  std::map<std::string, ServerSeen> servers;  // by id: announced and alive
  std::vector<fw::State> state_samples;       // taken, not yet asked for

  ~Impl() {
    if (!participant) return;
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
  std::optional<std::string> make(int domain, const ParticipantOptions& t);
  void read_announcements();
  bool matched() const;
};

std::optional<std::string> Client::Impl::make(int domain, const ParticipantOptions& t) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  participant = factory->create_participant(domain, participant_qos(t));
  if (!participant)
    return "Fast DDS refused a participant on domain " + std::to_string(domain) + " (interface " +
           t.interface +
           (t.security ? ", identity " + t.security->identity + ": Fast DDS's log above says why" : "") + ")";
  uint8_t guid[16];
  std::memcpy(guid, participant->guid().guidPrefix.value, 12);
  std::memcpy(guid + 12, participant->guid().entityId.value, 4);
  id = wire::client_id(guid);
  // The type names fastddsgen gives ("rds::wire::Request", ...) are Cyclone's: the topics match by name.
  dds::TypeSupport request_type(new fw::RequestPubSubType()), reply_type(new fw::ReplyPubSubType()),
      state_type(new fw::StatePubSubType()), announce_type(new fw::AnnouncementPubSubType());
  for (dds::TypeSupport* ts : {&request_type, &reply_type, &state_type, &announce_type})
    if (ts->register_type(participant) != ReturnCode_t::RETCODE_OK)
      return "Fast DDS refused the type " + ts->get_type_name();
  auto topic = [&](const char* name, const dds::TypeSupport& ts) {
    return participant->create_topic(name, ts.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  };
  dds::Topic* request_topic = topic(wire::kRequestTopic, request_type);
  dds::Topic* reply_topic = topic(wire::kReplyTopic, reply_type);
  dds::Topic* state_topic = topic(wire::kStateTopic, state_type);
  dds::Topic* announce_topic = topic(wire::kAnnounceTopic, announce_type);
  if (!request_topic || !reply_topic || !state_topic || !announce_topic) return "Fast DDS refused a topic";
  // With security the RRS topics are in the partition of the identity's name (its permissions grant that one
  // alone), the announcement in the default partition.
  dds::PublisherQos pq = dds::PUBLISHER_QOS_DEFAULT;
  dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
  if (t.security) {
    pq.partition().push_back(t.security->identity.c_str());
    sq.partition().push_back(t.security->identity.c_str());
  }
  publisher = participant->create_publisher(pq);
  subscriber = participant->create_subscriber(sq);
  announce_subscriber = t.security ? participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT) : subscriber;
  if (!publisher || !subscriber || !announce_subscriber) return "Fast DDS refused a publisher or subscriber";
  // Every reply and state sample of the topic reaches this client (a content filter would drop the union
  // replies that take `default`, Fast DDS 2.9): it keeps its own by client id, server and session.
  // (Refused with security when the identity's permissions do not grant the topic in its partition.)
  const std::string refused =
      t.security ? " (do the permissions of " + t.security->identity + " grant it?)" : "";
  if (!(reply = subscriber->create_datareader(reply_topic, reader_qos(false, wire::kCallWindow))))
    return "Fast DDS refused a reader of " + std::string(wire::kReplyTopic) + refused;
  if (!(state = subscriber->create_datareader(state_topic, reader_qos(false, wire::kStateDepth))))
    return "Fast DDS refused a reader of " + std::string(wire::kStateTopic) + refused;
  // Depth 2: a stopping server's last announcement ("shutting down") beside its disposal.
  if (!(announce = announce_subscriber->create_datareader(announce_topic, reader_qos(true, 2))))
    return "Fast DDS refused a reader of " + std::string(wire::kAnnounceTopic) + refused;
  if (!(request = publisher->create_datawriter(request_topic, request_qos())))
    return "Fast DDS refused a writer of " + std::string(wire::kRequestTopic) + refused;
  return std::nullopt;
}

void Client::Impl::read_announcements() {
  fw::Announcement a;
  dds::SampleInfo info;
  while (announce->take_next_sample(&a, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data && info.instance_state == dds::ALIVE_INSTANCE_STATE && !a.shutting_down()) {
      servers[a.server_id().c_str()] = seen(a);
    } else if (info.valid_data) {
      servers.erase(a.server_id().c_str());
    } else {  // disposed or no writer: the key's server is gone
      fw::Announcement key;
      if (announce->get_key_value(&key, info.instance_handle) == ReturnCode_t::RETCODE_OK)
        servers.erase(key.server_id().c_str());
    }
  }
}

bool Client::Impl::matched() const {
  dds::PublicationMatchedStatus p;
  dds::SubscriptionMatchedStatus s;
  return request->get_publication_matched_status(p) == ReturnCode_t::RETCODE_OK &&
         reply->get_subscription_matched_status(s) == ReturnCode_t::RETCODE_OK && p.current_count > 0 &&
         s.current_count > 0;
}

Client::Client(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Client::~Client() = default;

Expected<std::unique_ptr<Client>> Client::connect(int domain, const ParticipantOptions& options) {
  if (domain < 0 || domain > 232)
    return Error{"the DDS domain id must be in [0, 232] (got " + std::to_string(domain) + ")"};
  auto impl = std::make_unique<Impl>();
  if (auto bad = impl->make(domain, options)) return Error{*bad};
  return std::unique_ptr<Client>(new Client(std::move(impl)));
}

wire::ClientId Client::id() const {
  return impl_->id;
}

std::vector<ServerSeen> Client::servers(double wait_s) {
  const auto until = Clock::now() + std::chrono::duration<double>(wait_s);
  while (Clock::now() < until) {
    impl_->announce->wait_for_unread_message(seconds(0.1));
    impl_->read_announcements();
  }
  impl_->read_announcements();
  std::vector<ServerSeen> out;
  for (const auto& [id, s] : impl_->servers) out.push_back(s);
  return out;
}

std::optional<ServerSeen> Client::wait_for_server(const std::string& id, double timeout_s) {
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    impl_->read_announcements();
    for (const auto& [name, s] : impl_->servers)
      if ((id == "auto" ? s.sessions < s.capacity && wire::other_wire(name, s.version).empty()
                        : name == id) &&
          impl_->matched())
        return s;
    if (Clock::now() >= until) return std::nullopt;
    impl_->announce->wait_for_unread_message(seconds(0.05));
  }
}

bool Client::wait_state_matched(double timeout_s) {
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  for (dds::SubscriptionMatchedStatus s;; std::this_thread::sleep_for(std::chrono::milliseconds(10))) {
    if (impl_->state->get_subscription_matched_status(s) == ReturnCode_t::RETCODE_OK && s.current_count > 0)
      return true;
    if (Clock::now() >= until) return false;
  }
}

Reply Client::call(const std::string& server, uint64_t session, const fw::CallArgs& args, const char* service,
                   double timeout_s) {
  fw::Request r;
  r.client_hi(impl_->id.hi);
  r.client_lo(impl_->id.lo);
  r.seq(++impl_->seq);
  r.server_id(server);
  r.session(session);
  r.call(args);
  Reply out;
  if (!impl_->request->write(&r)) {
    out.status = RrsStatus::Timeout;
    out.text = std::string(service) + ": Fast DDS could not write the request (its history is full)";
    return out;
  }
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  fw::Reply got;
  dds::SampleInfo info;
  for (;;) {
    while (impl_->reply->take_next_sample(&got, &info) == ReturnCode_t::RETCODE_OK) {
      // Another client's reply, or a late one to a call of this client's that timed out: not this one.
      if (!info.valid_data || got.client_hi() != impl_->id.hi || got.client_lo() != impl_->id.lo ||
          got.seq() != r.seq())
        continue;
      out.status = static_cast<RrsStatus>(got.status());
      out.code = got.code();
      out.text = got.text().c_str();
      out.session = got.session();
      out.result = got.result();
      return out;
    }
    const double left = std::chrono::duration<double>(until - Clock::now()).count();
    if (left <= 0) break;
    impl_->reply->wait_for_unread_message(seconds(std::min(left, 0.1)));
  }
  impl_->read_announcements();
  const bool gone = !impl_->servers.count(server);
  out.status = gone ? RrsStatus::ServerLost : RrsStatus::Timeout;
  out.text = std::string(service) + ": no reply from server " + server + " within " +
             format_text("%g s", timeout_s) + (gone ? " (the server is gone)" : "");
  return out;
}

std::vector<StateStep> Client::take_state(const std::string& server, uint64_t session) {
  std::vector<StateStep> out;
  fw::State s;
  dds::SampleInfo info;
  while (impl_->state->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    // Keyed by (server, slot): a slot is another session once this one has closed.
    if (!info.valid_data || s.server_id() != server || s.session() != session) continue;
    out.push_back(
        {s.step(), from_fast(s.output()), s.stream_status(), s.cycle_time_s(), s.stopped().c_str()});
  }
  return out;
}

bool Client::wait_state(double timeout_s) {
  return impl_->state->wait_for_unread_message(seconds(timeout_s));
}

Reply Port::call(const fw::CallArgs& args, const char* service) {
  Reply r = c_.call(server_, session_, args, service, timeout_s_);
  // A session's own failure queued a message (the runner fetches it); the server's or the client's do not.
  failure_ = static_cast<int>(r.status) <= -100 ? r.text : "";
  return r;
}

namespace {
fw::CallArgs service(int32_t id) {
  fw::CallArgs a;
  a.none(0);
  a._d(id);  // (the services without arguments share the default member)
  return a;
}
}  // namespace

RrsStatus Port::set_payload(const Payload& p) {
  fw::CallArgs a;
  a.payload(to_fast(p));
  return call(a, "SET_PAYLOAD_PARAMETER").status;
}

RrsStatus Port::select_point_accuracy(PointAccuracy accuracy) {
  fw::CallArgs a;
  a.selection(static_cast<int32_t>(accuracy));
  a._d(fw::SELECT_POINT_ACCURACY);
  return call(a, "SELECT_POINT_ACCURACY").status;
}

RrsStatus Port::set_initial_position(const VecX& q) {
  fw::CallArgs a;
  a.joints(to_fast(q));
  a._d(fw::SET_INITIAL_POSITION);
  return call(a, "SET_INITIAL_POSITION").status;
}

RrsStatus Port::set_next_target(const MotionSpec& m) {
  fw::CallArgs a;
  a.motion(to_fast(m));
  return call(a, "SET_MOTION").status;
}

RrsStatus Port::finish_program() {
  return call(service(fw::FINISH_PROGRAM), "FINISH_PROGRAM").status;
}

RrsStatus Port::get_next_step(StepOutput& out) {
  Reply r = call(service(fw::GET_NEXT_STEP), "GET_NEXT_STEP");
  // (Fast DDS's union getters throw for another member than the discriminator's: look first.)
  if (static_cast<int>(r.status) >= 0 && r.result._d() == fw::GET_NEXT_STEP) out = from_fast(r.result.step());
  return r.status;
}

std::optional<RcsMessage> Port::get_message() {
  Reply r = call(service(fw::GET_MESSAGE), "GET_MESSAGE");
  if (static_cast<int>(r.status) < 0 || r.result._d() != fw::GET_MESSAGE || r.result.message().severity() < 0)
    return std::nullopt;
  return from_fast(r.result.message());
}

}  // namespace rds::fastdds
