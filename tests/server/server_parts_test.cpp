// The server's parts without DDS: the worker pool's strands (one task of a session at a time, in order;
// sessions in parallel; timed tasks on time) and the configuration (file, flags, ranges).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "idl/security.hpp"
#include "server/server_config.hpp"
#include "server/worker_pool.hpp"

namespace rds::server {
namespace {

TEST(WorkerPool, AStrandRunsItsTasksOneAtATimeInOrderAndStrandsRunInParallel) {
  WorkerPool pool(2);
  constexpr int kStrands = 8, kTasks = 200;
  std::vector<std::shared_ptr<Strand>> strands;
  std::vector<std::vector<int>> order(kStrands);
  std::vector<std::atomic<int>> inside(kStrands);
  std::atomic<int> overlap{0}, parallel{0}, running{0};
  for (int s = 0; s < kStrands; ++s) strands.push_back(std::make_shared<Strand>());
  for (int k = 0; k < kTasks; ++k)
    for (int s = 0; s < kStrands; ++s)
      pool.post(strands[s], [&, s, k] {
        if (inside[s]++ != 0) overlap++;  // two tasks of one strand at once: never
        if (running++ > 0) parallel++;    // tasks of different strands at once: yes, on two workers
        order[s].push_back(k);            // (only this strand's tasks touch order[s])
        std::this_thread::sleep_for(std::chrono::microseconds(20));  // long enough to overlap
        running--;
        inside[s]--;
      });
  pool.stop();  // runs everything queued, then joins
  EXPECT_EQ(overlap, 0);
  EXPECT_GT(parallel, 0);
  for (int s = 0; s < kStrands; ++s) {
    ASSERT_EQ(order[s].size(), static_cast<size_t>(kTasks));
    for (int k = 0; k < kTasks; ++k) EXPECT_EQ(order[s][k], k);
  }
  EXPECT_LE(pool.take_load(), 1.0);
}

TEST(WorkerPool, ATimedTaskRunsWhenDueNotBefore) {
  WorkerPool pool(1);
  auto strand = std::make_shared<Strand>();
  std::atomic<bool> done{false};
  Clock::time_point ran;
  const auto due = Clock::now() + std::chrono::milliseconds(30);
  pool.post_at(due, strand, [&] {
    ran = Clock::now();
    done = true;
  });
  while (!done) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_GE(ran, due);
  EXPECT_LT(ran - due, std::chrono::milliseconds(20));
}

// How late a task ran after `due` [ms].
double late_ms(Clock::time_point ran, Clock::time_point due) {
  return std::chrono::duration<double, std::milli>(ran - due).count();
}

TEST(WorkerPool, TimedTasksDueTogetherAllRunOnTimeOnEveryWorker) {
  WorkerPool pool(2);
  constexpr int kStrands = 40;
  std::vector<std::shared_ptr<Strand>> strands;
  std::vector<Clock::time_point> ran(kStrands);
  std::atomic<int> done{0};
  const auto due = on_pace_grid(Clock::now() + std::chrono::milliseconds(20));
  for (int k = 0; k < kStrands; ++k) {
    strands.push_back(std::make_shared<Strand>());
    pool.post_at(due, strands[k], [&, k] {
      ran[k] = Clock::now();
      done++;
    });
  }
  while (done < kStrands) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  for (int k = 0; k < kStrands; ++k) {
    EXPECT_GE(ran[k], due) << k;
    EXPECT_LT(late_ms(ran[k], due), 15) << k;
  }
}

// The worker that keeps the time takes a due task that runs long: the idle worker must take over the
// timekeeping, so the next timed task runs when due, not when the long one ends.
TEST(WorkerPool, TheIdleWorkerTakesOverTheTimekeepingWhenTheTimekeeperRunsALongTask) {
  WorkerPool pool(2);
  auto long_strand = std::make_shared<Strand>(), timed_strand = std::make_shared<Strand>();
  std::atomic<bool> done{false};
  Clock::time_point ran;
  const auto t0 = Clock::now();
  pool.post_at(t0 + std::chrono::milliseconds(5), long_strand,
               [] { std::this_thread::sleep_for(std::chrono::milliseconds(150)); });
  const auto due = t0 + std::chrono::milliseconds(40);
  pool.post_at(due, timed_strand, [&] {
    ran = Clock::now();
    done = true;
  });
  while (!done) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_GE(ran, due);
  EXPECT_LT(late_ms(ran, due), 60);  // (the long task ends 115 ms after `due`)
}

// Every worker busy: a task that falls due runs as soon as the first worker is free.
TEST(WorkerPool, ATaskDueWhileEveryWorkerIsBusyRunsWhenTheFirstIsFree) {
  WorkerPool pool(2);
  auto a = std::make_shared<Strand>(), b = std::make_shared<Strand>(), c = std::make_shared<Strand>();
  std::atomic<bool> done{false};
  Clock::time_point ran;
  const auto t0 = Clock::now();
  pool.post_at(t0 + std::chrono::milliseconds(20), c, [&] {
    ran = Clock::now();
    done = true;
  });
  for (const auto& s : {a, b})
    pool.post(s, [] { std::this_thread::sleep_for(std::chrono::milliseconds(60)); });
  while (!done) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_GE(late_ms(ran, t0), 55);  // not before a worker was free
  EXPECT_LT(late_ms(ran, t0), 110);
}

TEST(WorkerPool, ThePaceGridIsTheFirstMillisecondAtOrAfter) {
  const auto t = Clock::now();
  const auto g = on_pace_grid(t);
  EXPECT_GE(g, t);
  EXPECT_LT(g - t, kPaceGrid);
  EXPECT_EQ(g.time_since_epoch() % kPaceGrid, Clock::duration::zero());
  EXPECT_EQ(on_pace_grid(g), g);
  EXPECT_EQ(on_pace_grid(g + Clock::duration(1)), g + kPaceGrid);
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ServerConfig, TheFileSetsWhatItNamesAndRefusesUnknownKeysAndBadValuesByPointer) {
  ServerConfig base;
  auto c = read_config_file(write("good.json", R"({"domain_id": 7, "capacity": 200, "reclaim_s": 300,
                                                   "server_id": "cell1", "log_level": "warn"})"),
                            base);
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_EQ(c->domain_id, 7);
  EXPECT_EQ(c->capacity, 200);
  EXPECT_EQ(c->reclaim_s, 300);
  EXPECT_EQ(c->server_id, "cell1");
  EXPECT_EQ(c->threads, base.threads);  // not named: unchanged
  EXPECT_EQ(check_config(*c), "");
  const std::string unknown = write("unknown.json", R"({"capacity": 3, "colour": 1})");
  auto u = read_config_file(unknown, base);
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(u.error().rfind(unknown + ": /colour: unknown field", 0), 0u) << u.error();
  auto d = read_config_file(write("domain.json", R"({"domain_id": 300})"), base);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().find("/domain_id: "), std::string::npos) << d.error();
  auto missing = read_config_file("/nonexistent/rds.json", base);
  EXPECT_FALSE(missing.ok());
  ServerConfig bad;
  bad.pace = std::nan("");
  EXPECT_EQ(check_config(bad).rfind("--pace: ", 0), 0u);
  bad = {};
  bad.server_id = "cell 1";
  EXPECT_EQ(check_config(bad).rfind("--server-id: ", 0), 0u);
  bad = {};
  bad.reclaim_s = HUGE_VAL;
  EXPECT_EQ(check_config(bad).rfind("--reclaim: ", 0), 0u);
}

// The identity file of --secure: paths resolved against its directory; an unknown key, a missing file or an
// identity that could not be a partition of its own is refused by pointer.
TEST(SecurityFile, ResolvesItsPathsAndRefusesUnknownKeysMissingFilesAndBadIdentitiesByPointer) {
  for (const char* f : {"ca.pem", "id.pem", "id_key.pem", "pca.pem", "gov.p7s", "perm.p7s"}) write(f, "x");
  auto with = [](const std::string& identity, const std::string& extra = "") {
    return R"({"format": "rds-security/1", "identity": ")" + identity + R"(", "identity_ca": "ca.pem",
      "certificate": "id.pem", "private_key": "id_key.pem", "permissions_ca": "pca.pem",
      "governance": "gov.p7s", "permissions": "perm.p7s")" +
           extra + "}";
  };
  const std::string good = write("good_security.json", with("cell_1.a"));
  auto s = wire::read_security_file(good);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(s->identity, "cell_1.a");
  EXPECT_TRUE(std::filesystem::path(s->certificate).is_absolute()) << s->certificate;
  EXPECT_EQ(std::filesystem::path(s->certificate).parent_path(), std::filesystem::path(good).parent_path());
  const std::string xml = wire::dds_config("", *s);
  EXPECT_NE(xml.find("<IdentityCertificate>file:" + s->certificate + "</IdentityCertificate>"),
            std::string::npos)
      << xml;
  struct Bad {
    std::string text, want;
  } const cases[] = {
      {with("a", R"(, "crl": "x.pem")"), ": /crl: unknown field"},
      {with("*"), ": /identity: letters, digits"},
      {with(""), ": /identity: must be 1 to 64 bytes"},
      {with("a b"), ": /identity: letters, digits"},
      {R"({"format": "rds-security/2"})", ": /format: must be \"rds-security/1\""},
  };
  for (const Bad& b : cases) {
    const std::string path = write("bad_security.json", b.text);
    auto r = wire::read_security_file(path);
    ASSERT_FALSE(r.ok()) << b.text;
    EXPECT_EQ(r.error().rfind(path + b.want, 0), 0u) << r.error();
  }
  std::string missing = with("a");
  missing.replace(missing.find("gov.p7s"), 7, "nope.p7s");
  const std::string path = write("missing_security.json", missing);
  auto m = wire::read_security_file(path);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find(": /governance: "), std::string::npos) << m.error();
  EXPECT_NE(m.error().find("nope.p7s is not a readable file"), std::string::npos) << m.error();
}

}  // namespace
}  // namespace rds::server
