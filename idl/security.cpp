#include "idl/security.hpp"

#include <cstdlib>

namespace rds::wire {
namespace {

// XML text: the paths go into an element's content.
std::string xml_escaped(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

}  // namespace

std::string dds_config(const std::string& extra, const std::optional<Security>& security) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  std::string c = (uri && *uri ? std::string(uri) + "," : std::string()) + extra;
  if (!security) return c;
  auto file = [](const std::string& p) { return "file:" + xml_escaped(p); };
  // The builtin plugins by their default names (Debian: libdds_security_{auth,ac,crypto}.so).
  return c + "<Security><Authentication><IdentityCA>" + file(security->identity_ca) +
         "</IdentityCA><IdentityCertificate>" + file(security->certificate) +
         "</IdentityCertificate><PrivateKey>" + file(security->private_key) +
         "</PrivateKey></Authentication><AccessControl><PermissionsCA>" + file(security->permissions_ca) +
         "</PermissionsCA><Governance>" + file(security->governance) + "</Governance><Permissions>" +
         file(security->permissions) + "</Permissions></AccessControl></Security>";
}

dds_entity_t in_partition(dds_entity_t participant, const std::string& partition, bool publisher) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition1(q, partition.c_str());
  const dds_entity_t e = publisher ? dds_create_publisher(participant, q, nullptr)
                                   : dds_create_subscriber(participant, q, nullptr);
  dds_delete_qos(q);
  return e;
}

}  // namespace rds::wire
