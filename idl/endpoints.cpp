#include "idl/endpoints.hpp"

#include <cstdlib>

namespace rds::wire {

std::string server_dds_config(const std::optional<Security>& security) {
  return dds_config(
      "<Internal><MaxSampleSize>" + std::to_string(kMaxSampleBytes) + "B</MaxSampleSize></Internal>",
      security);
}

Expected<Topics> make_topics(dds_entity_t participant) {
  struct Spec {
    dds::Entity Topics::*field;
    const dds_topic_descriptor_t* type;
    const char* name;
  };
  const Spec specs[] = {{&Topics::request, &rds_wire_Request_desc, kRequestTopic},
                        {&Topics::reply, &rds_wire_Reply_desc, kReplyTopic},
                        {&Topics::state, &rds_wire_State_desc, kStateTopic},
                        {&Topics::announce, &rds_wire_Announcement_desc, kAnnounceTopic},
                        {&Topics::job, &rds_wire_JobStatus_desc, kJobTopic}};
  Topics t;
  for (const Spec& s : specs) {
    auto topic = dds::made(dds_create_topic(participant, s.type, s.name, nullptr, nullptr), s.name);
    if (!topic) return Error{"creating the topic " + topic.error()};
    t.*s.field = std::move(topic).value();
  }
  return t;
}

const dds::Qos& request_qos() {
  static const dds::Qos q = std::move(
      dds::Qos().reliable().keep_last(kCallWindow).volatile_().liveliness(kLivelinessLease).no_autodispose());
  return q;
}

const dds::Qos& reply_qos() {
  static const dds::Qos q = std::move(
      dds::Qos().reliable().keep_last(kCallWindow).volatile_().liveliness(kLivelinessLease).no_autodispose());
  return q;
}

const dds::Qos& state_qos() {
  static const dds::Qos q =
      std::move(dds::Qos().reliable().keep_last(kStateDepth).volatile_().no_autodispose());
  return q;
}

const dds::Qos& job_qos() {
  static const dds::Qos q = std::move(dds::Qos().reliable().keep_last(1).volatile_());
  return q;
}

const dds::Qos& announce_qos() {
  static const dds::Qos q =
      std::move(dds::Qos().reliable().keep_last(1).transient_local().liveliness(kLivelinessLease));
  return q;
}

}  // namespace rds::wire
