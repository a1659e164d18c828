#pragma once
// A thin C++ layer over the Cyclone DDS C API (there is no C++ binding in Debian): entities deleted by their
// owner, QoS built in one expression, loaned takes copied out before the loan goes back, and every failure
// as text ("creating the request reader: Precondition not met"). Nothing here knows RDS's types.
#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "sim/core/expected.hpp"

namespace rds::dds {

// "<doing>: <Cyclone's reason>" for a negative return code.
std::string failure(const char* doing, dds_return_t rc);

// An entity (participant, topic, reader, writer, condition, waitset) deleted with its owner.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& o) noexcept : handle_(std::exchange(o.handle_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) reset(std::exchange(o.handle_, 0));
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { reset(); }
  void reset(dds_entity_t handle = 0) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = handle;
  }
  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }

 private:
  dds_entity_t handle_ = 0;
};

// The entity, or the failure naming what was being made.
Expected<Entity> made(dds_entity_t handle, const char* doing);
// The same into `into`: "" when made, else the failure.
std::string make_into(dds_entity_t handle, const char* doing, Entity& into);

// QoS in one expression: Qos().reliable().keep_last(8).transient_local().
class Qos {
 public:
  Qos() : q_(dds_create_qos()) {}
  ~Qos() {
    if (q_) dds_delete_qos(q_);
  }
  Qos(Qos&& o) noexcept : q_(std::exchange(o.q_, nullptr)) {}
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  Qos& reliable(dds_duration_t max_blocking = DDS_SECS(1)) {
    dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, max_blocking);
    return *this;
  }
  Qos& best_effort() {
    dds_qset_reliability(q_, DDS_RELIABILITY_BEST_EFFORT, 0);
    return *this;
  }
  Qos& keep_last(int32_t depth) {
    dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, depth);
    return *this;
  }
  Qos& keep_all() {
    dds_qset_history(q_, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
    return *this;
  }
  Qos& volatile_() {
    dds_qset_durability(q_, DDS_DURABILITY_VOLATILE);
    return *this;
  }
  Qos& transient_local() {
    dds_qset_durability(q_, DDS_DURABILITY_TRANSIENT_LOCAL);
    return *this;
  }
  Qos& liveliness(dds_duration_t lease) {
    dds_qset_liveliness(q_, DDS_LIVELINESS_AUTOMATIC, lease);
    return *this;
  }
  // A deleted writer unregisters its instances instead of disposing them (a client's request instance goes
  // NOT_ALIVE_NO_WRITERS when the client leaves, which the server watches).
  Qos& no_autodispose() {
    dds_qset_writer_data_lifecycle(q_, false);
    return *this;
  }
  Qos& resource_limits(int32_t samples, int32_t instances, int32_t per_instance) {
    dds_qset_resource_limits(q_, samples, instances, per_instance);
    return *this;
  }
  const dds_qos_t* get() const { return q_; }

 private:
  dds_qos_t* q_;
};

// A 16-byte GUID as two numbers (the client id on the wire).
struct Guid {
  uint64_t hi = 0, lo = 0;
  bool operator==(const Guid&) const = default;
  bool operator<(const Guid& o) const { return hi != o.hi ? hi < o.hi : lo < o.lo; }
  std::string hex() const;
};
Guid guid_of(const dds_guid_t& g);
Expected<Guid> guid_of(dds_entity_t entity);

// Takes up to `max` samples (loaned) from a reader or condition and calls f(const T&, const
// dds_sample_info_t&) on each before the loan is returned. The count taken, or a negative return code.
template <class T, class F>
int take_each(dds_entity_t from, F&& f, int max = 64) {
  void* buf[64] = {};
  dds_sample_info_t info[64];
  if (max > 64) max = 64;
  const dds_return_t n = dds_take(from, buf, info, static_cast<size_t>(max), static_cast<uint32_t>(max));
  if (n < 0) return n;
  for (int k = 0; k < n; ++k) f(*static_cast<const T*>(buf[k]), info[k]);
  dds_return_loan(from, buf, n);
  return n;
}

// Waits for the first valid sample on `cond` (a read condition attached to `waitset`) for at most timeout_s
// and hands it to f; false when none came.
template <class T, class F>
bool take_one(dds_entity_t cond, dds_entity_t waitset, double timeout_s, F&& f) {
  const dds_time_t until = dds_time() + static_cast<dds_duration_t>(timeout_s * 1e9);
  for (;;) {
    bool got = false;
    take_each<T>(
        cond,
        [&](const T& sample, const dds_sample_info_t& info) {
          if (info.valid_data) f(sample), got = true;
        },
        1);
    if (got) return true;
    const dds_time_t now = dds_time();
    if (now >= until) return false;
    dds_attach_t t;
    dds_waitset_wait(waitset, &t, 1, until - now);
  }
}

// Until a writer has matched `reader` (samples written before are not seen), at most timeout_s.
bool wait_matched(dds_entity_t reader, double timeout_s);

// A reader whose samples are filtered where they arrive (on a topic entity of its own, so its cache holds
// only what passes `filter(sample, arg)`; `arg` must outlive it), with a read condition on a waitset for
// take_one. Declared in the order they must go. `subscriber`: a subscriber, or a participant (its default).
struct FilteredReader {
  // The filter runs on Cyclone's receive thread. Deleting the reader waits for a running one, but inside
  // libddsc, where ThreadSanitizer cannot see it: the filter also holds this mutex, which the destructor
  // takes once the reader is gone, so that what `arg` points to is freed after the last filter call in a
  // way TSan sees too (it reported the race in the DDS Security tests).
  struct Guard {
    dds_topic_filter_arg_fn filter;
    void* arg;
    std::mutex mutex;
  };
  std::unique_ptr<Guard> guard;
  Entity topic, reader, cond, waitset;
  FilteredReader() = default;
  FilteredReader(const FilteredReader&) = delete;
  FilteredReader& operator=(const FilteredReader&) = delete;
  ~FilteredReader();
  void open(dds_entity_t subscriber, const dds_topic_descriptor_t* type, const char* topic_name,
            dds_topic_filter_arg_fn filter, void* arg, const dds_qos_t* qos);
  template <class T, class F>
  bool take_one(double timeout_s, F&& f) {
    return dds::take_one<T>(cond.get(), waitset.get(), timeout_s, std::forward<F>(f));
  }
  bool wait_matched(double timeout_s) { return dds::wait_matched(reader.get(), timeout_s); }
};

}  // namespace rds::dds
