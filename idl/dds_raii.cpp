#include "idl/dds_raii.hpp"
#include "idl/wire_contract.hpp"

#include <cstdio>
#include <cstring>

namespace rds::dds {

std::string failure(const char* doing, dds_return_t rc) {
  return std::string(doing) + ": " + dds_strretcode(rc);
}

Expected<Entity> made(dds_entity_t handle, const char* doing) {
  if (handle < 0) return Error{failure(doing, handle)};
  return Entity(handle);
}

std::string make_into(dds_entity_t handle, const char* doing, Entity& into) {
  if (handle < 0) return failure(doing, handle);
  into = Entity(handle);
  return {};
}

std::string Guid::hex() const {
  char text[40];
  std::snprintf(text, sizeof text, "%016llx%016llx", static_cast<unsigned long long>(hi),
                static_cast<unsigned long long>(lo));
  return text;
}

Guid guid_of(const dds_guid_t& g) {
  const wire::ClientId id = wire::client_id(g.v);
  return {id.hi, id.lo};
}

Expected<Guid> guid_of(dds_entity_t entity) {
  dds_guid_t g;
  if (const dds_return_t rc = dds_get_guid(entity, &g); rc < 0) return Error{failure("reading a GUID", rc)};
  return guid_of(g);
}

FilteredReader::~FilteredReader() {
  waitset.reset();
  cond.reset();
  reader.reset();
  topic.reset();
  if (guard) {
    std::lock_guard lock(guard->mutex);  // after the last filter call
  }
}

void FilteredReader::open(dds_entity_t subscriber, const dds_topic_descriptor_t* type, const char* topic_name,
                          dds_topic_filter_arg_fn filter, void* arg, const dds_qos_t* qos) {
  const dds_entity_t participant = dds_get_participant(subscriber);
  topic.reset(dds_create_topic(participant, type, topic_name, nullptr, nullptr));
  guard.reset(new Guard{filter, arg, {}});
  dds_set_topic_filter_and_arg(
      topic.get(),
      [](const void* sample, void* g) {
        Guard& guarded = *static_cast<Guard*>(g);
        std::lock_guard lock(guarded.mutex);
        return guarded.filter(sample, guarded.arg);
      },
      guard.get());
  reader.reset(dds_create_reader(subscriber, topic.get(), qos, nullptr));
  cond.reset(dds_create_readcondition(reader.get(), DDS_ANY_STATE));
  waitset.reset(dds_create_waitset(participant));
  dds_waitset_attach(waitset.get(), cond.get(), 0);
}

bool wait_matched(dds_entity_t reader, double timeout_s) {
  const dds_time_t until = dds_time() + static_cast<dds_duration_t>(timeout_s * 1e9);
  for (;;) {
    dds_subscription_matched_status_t m;
    if (dds_get_subscription_matched_status(reader, &m) == 0 && m.current_count > 0) return true;
    if (dds_time() >= until) return false;
    dds_sleepfor(DDS_MSECS(5));
  }
}

}  // namespace rds::dds
