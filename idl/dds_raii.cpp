#include "idl/dds_raii.hpp"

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
  Guid id;
  for (int k = 0; k < 8; ++k) {
    id.hi = id.hi << 8 | g.v[k];
    id.lo = id.lo << 8 | g.v[8 + k];
  }
  return id;
}

Expected<Guid> guid_of(dds_entity_t entity) {
  dds_guid_t g;
  if (const dds_return_t rc = dds_get_guid(entity, &g); rc < 0) return Error{failure("reading a GUID", rc)};
  return guid_of(g);
}

}  // namespace rds::dds
