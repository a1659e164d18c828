#include "server/server_config.hpp"

#include "sim/core/input_text.hpp"
#include "sim/model/json_reader.hpp"

namespace rds::server {

Expected<ServerConfig> read_config_file(const std::string& path, ServerConfig c) {
  auto text = read_text_file(path, 1 << 20, "config file");
  if (!text) return Error{text.error()};
  try {
    const nlohmann::json doc = parse_json_text(*text, path);
    const JsonNode root(doc, "");
    root.only_keys({"domain_id", "server_id", "capacity", "threads", "models_dir", "pace", "reclaim_s",
                    "load_log_s", "log_level", "address_hints", "data_dir", "job_workers", "job_lease_s",
                    "job_yield_load", "secure"});
    if (auto v = root.find("domain_id")) c.domain_id = static_cast<int>(v->integer(0, 232));
    if (auto v = root.find("server_id")) c.server_id = v->string();
    if (auto v = root.find("capacity")) c.capacity = static_cast<int>(v->integer(1, 100000));
    if (auto v = root.find("threads")) c.threads = static_cast<int>(v->integer(0, 1024));
    if (auto v = root.find("models_dir")) c.models_dir = v->string();
    if (auto v = root.find("pace")) c.pace = v->number();
    if (auto v = root.find("reclaim_s")) c.reclaim_s = v->number();
    if (auto v = root.find("load_log_s")) c.load_log_s = v->number();
    if (auto v = root.find("log_level")) c.log_level = v->string();
    if (auto v = root.find("address_hints")) c.address_hints = v->string();
    if (auto v = root.find("data_dir")) c.data_dir = v->string();
    if (auto v = root.find("job_workers")) c.job_workers = static_cast<int>(v->integer(0, 256));
    if (auto v = root.find("job_lease_s")) c.job_lease_s = v->number();
    if (auto v = root.find("job_yield_load")) c.job_yield_load = v->number();
    if (auto v = root.find("secure")) c.secure = v->string();
  } catch (const JsonError& e) {
    return Error{located_message(path, e)};
  }
  return c;
}

std::string check_config(const ServerConfig& c) {
  if (c.domain_id < 0 || c.domain_id > 232) return "--domain: must be in [0, 232]";
  if (c.server_id.size() > 64) return "--server-id: at most 64 bytes";
  for (const char ch : c.server_id)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.'))
      return "--server-id: letters, digits, '-', '_' and '.' only";
  if (c.capacity < 1 || c.capacity > 100000) return "--capacity: must be in [1, 100000]";
  if (c.threads < 0 || c.threads > 1024) return "--threads: must be in [0, 1024] (0: one per core)";
  if (!valid_pace(c.pace)) return "--pace: must be 0 (as fast as possible) or in [0.001, 1000]";
  if (!(c.reclaim_s > 0) || c.reclaim_s > 1e6) return "--reclaim: must be in (0, 1e6] s";
  if (!(c.load_log_s >= 0) || c.load_log_s > 1e6) return "--load-log: must be in [0, 1e6] s";
  if (c.job_workers < 0 || c.job_workers > 256) return "--job-workers: must be in [0, 256]";
  if (!(c.job_lease_s >= 1) || c.job_lease_s > 3600) return "--job-lease: must be in [1, 3600] s";
  if (!(c.job_yield_load > 0) || c.job_yield_load > 1) return "--job-yield-load: must be in (0, 1]";
  for (const char* level : {"trace", "debug", "info", "warn", "error"})
    if (c.log_level == level) return {};
  return "--log-level: trace, debug, info, warn or error";
}

}  // namespace rds::server
