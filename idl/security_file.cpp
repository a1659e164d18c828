#include "idl/security_file.hpp"

#include <unistd.h>

#include <filesystem>

#include "sim/core/input_text.hpp"
#include "sim/model/json_reader.hpp"

namespace rds::wire {
namespace {

namespace fs = std::filesystem;

// A partition name of its own: no wildcard (* ? [ ]), nothing a permissions document would read otherwise.
void check_identity(const JsonNode& node, const std::string& id) {
  if (id.empty() || id.size() > 64) node.fail("must be 1 to 64 bytes");
  for (const char ch : id)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.'))
      node.fail("letters, digits, '-', '_' and '.' only (it is the client's DDS partition)");
}

std::string readable_file(const JsonNode& node, const fs::path& dir) {
  const std::string given = node.string();
  if (given.empty()) node.fail("an empty path");
  const fs::path p = fs::path(given).is_absolute() ? fs::path(given) : dir / given;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec) || access(p.c_str(), R_OK) != 0)
    node.fail(p.string() + " is not a readable file");
  return fs::absolute(p, ec).lexically_normal().string();
}

}  // namespace

Expected<Security> read_security_file(const std::string& path) {
  auto text = read_text_file(path, 1 << 16, "security file");
  if (!text) return Error{text.error()};
  Security s;
  try {
    const nlohmann::json doc = parse_json_text(*text, path);
    const JsonNode root(doc, "");
    root.only_keys({"format", "identity", "identity_ca", "certificate", "private_key", "permissions_ca",
                    "governance", "permissions"});
    if (const JsonNode f = root.at("format"); f.string() != "rds-security/1")
      f.fail("must be \"rds-security/1\"");
    const JsonNode id = root.at("identity");
    s.identity = id.string();
    check_identity(id, s.identity);
    const fs::path dir = fs::path(path).parent_path();
    s.identity_ca = readable_file(root.at("identity_ca"), dir);
    s.certificate = readable_file(root.at("certificate"), dir);
    s.private_key = readable_file(root.at("private_key"), dir);
    s.permissions_ca = readable_file(root.at("permissions_ca"), dir);
    s.governance = readable_file(root.at("governance"), dir);
    s.permissions = readable_file(root.at("permissions"), dir);
  } catch (const JsonError& e) {
    return Error{located_message(path, e)};
  }
  return s;
}

}  // namespace rds::wire
