// rds iso9283 as a user runs it: the plan, a bad spec (exit 2, its pointer), a run writing results, traces,
// programs `rds simulate` runs alike, and report.html rendered by headless Chromium — its screenshot must
// show the plotted paths, not a blank page.
#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <vector>

#include "../fixtures/temp_dir.hpp"
#include "cli_run.hpp"
#include "tests/fixtures/build_paths.hpp"

namespace {

void write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

// An 8-bit RGB or RGBA, non-interlaced PNG (what Chromium writes) as RGB rows; empty when it is not one.
struct Image {
  int w = 0, h = 0;
  std::vector<uint8_t> rgb;
};
uint32_t be32(const std::string& s, size_t at) {
  return uint32_t(uint8_t(s[at])) << 24 | uint32_t(uint8_t(s[at + 1])) << 16 |
         uint32_t(uint8_t(s[at + 2])) << 8 | uint32_t(uint8_t(s[at + 3]));
}
Image read_png(const std::string& file) {
  const std::string s = slurp(file);
  Image img;
  if (s.size() < 33 || s.compare(1, 3, "PNG") != 0) return img;
  std::string idat;
  int channels = 0;
  for (size_t at = 8; at + 8 <= s.size();) {
    const uint32_t len = be32(s, at);
    const std::string type = s.substr(at + 4, 4);
    if (type == "IHDR") {
      img.w = int(be32(s, at + 8)), img.h = int(be32(s, at + 12));
      const int depth = uint8_t(s[at + 16]), color = uint8_t(s[at + 17]), interlace = uint8_t(s[at + 20]);
      if (depth != 8 || interlace != 0 || (color != 2 && color != 6)) return Image{};
      channels = color == 2 ? 3 : 4;
    } else if (type == "IDAT") {
      idat += s.substr(at + 8, len);
    }
    at += 12 + len;
  }
  const size_t stride = size_t(img.w) * channels;
  std::vector<uint8_t> raw((stride + 1) * img.h);
  uLongf n = raw.size();
  if (channels == 0 ||
      uncompress(raw.data(), &n, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) != Z_OK)
    return Image{};
  std::vector<uint8_t> cur(stride), prev(stride, 0);
  img.rgb.reserve(size_t(img.w) * img.h * 3);
  for (int y = 0; y < img.h; ++y) {
    const uint8_t f = raw[y * (stride + 1)];
    const uint8_t* in = &raw[y * (stride + 1) + 1];
    for (size_t i = 0; i < stride; ++i) {  // the five PNG filters
      const int a = i >= size_t(channels) ? cur[i - channels] : 0, b = prev[i],
                c = i >= size_t(channels) ? prev[i - channels] : 0;
      const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
      const int pred = f == 1   ? a
                       : f == 2 ? b
                       : f == 3 ? (a + b) / 2
                       : f == 4 ? (pa <= pb && pa <= pc ? a
                                   : pb <= pc           ? b
                                                        : c)
                                : 0;
      cur[i] = uint8_t(in[i] + pred);
    }
    for (int x = 0; x < img.w; ++x)
      for (int k = 0; k < 3; ++k) img.rgb.push_back(cur[size_t(x) * channels + k]);
    std::swap(cur, prev);
  }
  return img;
}

// Pixels within ±30 per channel of a colour.
long count_near(const Image& img, int r, int g, int b) {
  long n = 0;
  for (size_t i = 0; i + 2 < img.rgb.size(); i += 3)
    n += std::abs(img.rgb[i] - r) < 30 && std::abs(img.rgb[i + 1] - g) < 30 &&
         std::abs(img.rgb[i + 2] - b) < 30;
  return n;
}

TEST(Iso9283Cli, PlanPrintsTheCubePlanePosesAndPathsAndWritesThemAsPrograms) {
  const std::string dir = rds::test::fresh_dir("iso_plan");
  const CliRun r = rds("iso9283 plan --model models/kr16.json --programs " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_GT(j["cube"]["side_m"].get<double>(), 0.3);
  EXPECT_EQ(j["cube"]["plane"]["name"], "C1-C2-C7-C8");
  ASSERT_EQ(j["tests"].size(), 5u);
  EXPECT_EQ(j["tests"][4]["name"], "composite");
  EXPECT_EQ(j["tests"][4]["junctions"].size(), 13u);
  const CliRun p = rds("plan --model models/kr16.json --program " + dir + "/composite.json");
  EXPECT_EQ(p.exit_code, 0) << p.err;
  const CliRun bad = rds("iso9283 plan --model models/kr16.json --centre 9,0,0");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("centre (9.0000, 0.0000, 0.0000) m"), std::string::npos) << bad.err;
}

TEST(Iso9283Cli, ABadSpecExits2NamingItsPointer) {
  const std::string dir = rds::test::fresh_dir("iso_bad");
  write(dir + "/spec.json",
        R"({"format": "rds-iso9283/1", "model": ")" + rds::test::source_dir() + R"(/models/puma560.json",
      "rated": {"vel_cp": 0.3}, "tests": ["line"], "conditions": {"load_pct": [100, 150]}})");
  const CliRun r = rds("iso9283 --spec " + dir + "/spec.json --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("spec.json: /conditions/load_pct/1: must be in (0, 100] % (got 150)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/results.json"));
  EXPECT_EQ(rds("iso9283").exit_code, 2);
  EXPECT_EQ(rds("iso9283 --spec " + dir + "/spec.json --jobs 0").exit_code, 2);
}

TEST(Iso9283Cli, ARunWritesResultsTracesProgramsAndAReportChromiumRenders) {
  const std::string dir = rds::test::fresh_dir("iso_run");
  write(dir + "/spec.json",
        R"({"format": "rds-iso9283/1", "name": "cli test", "model": ")" + rds::test::source_dir() +
            R"(/models/puma560.json", "tool": {"load": {"mass_kg": 2.5, "com_m": [0, 0, 0.05]}},
      "rated": {"vel_cp": 0.3}, "tests": ["composite", "poses"],
      "conditions": {"speed_pct": [100], "load_pct": [100], "planner": ["smooth", "ramp"], "flyby": ["dis"]}})");
  const CliRun r = rds("iso9283 --spec " + dir + "/spec.json --out " + dir + "/out --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = r.json();
  EXPECT_EQ(summary["runs"], 4);
  EXPECT_EQ(summary["failed"], 0);
  const auto results = nlohmann::json::parse(slurp(dir + "/out/results.json"));
  ASSERT_EQ(results["runs"].size(), 4u);
  const auto& first = results["runs"][0];
  EXPECT_EQ(first["test"], "composite");
  EXPECT_EQ(first["sections"].size(), 14u);
  // The program of a run, run by `rds simulate` with the same load: the same cycle time.
  const std::string stem = dir + "/out/programs/1_composite_v100_l100_smooth_dis_ode";
  const CliRun sim = rds("simulate --model models/puma560.json --program " + stem + ".json --payload-kg 2.5");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_NEAR(sim.json()["cycle_time_s"].get<double>(), first["cycle_time_s"].get<double>(), 1e-9);
  const std::string csv = slurp(dir + "/out/traces/1_composite_v100_l100_smooth_dis_ode.csv");
  EXPECT_NE(csv.find("tcp_act_z,status,target_id\n"), std::string::npos);
  // The report in a real browser, offline.
  ASSERT_EQ(std::system("command -v chromium >/dev/null"), 0)
      << "chromium is needed (scripts/install-deps.sh)";
  const std::string page = dir + "/out/report.html", shot = dir + "/shot.png";
  const std::string chromium =
      "chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--no-first-run --disable-extensions --hide-scrollbars --user-data-dir=" +
      dir + "/profile --virtual-time-budget=10000 --window-size=1400,1800 ";
  ASSERT_EQ(std::system((chromium + "--screenshot=" + shot + " file://" + page + " >/dev/null 2>&1").c_str()),
            0);
  const Image img = read_png(shot);
  ASSERT_EQ(img.w, 1400);
  ASSERT_EQ(img.h, 1800);
  // The simulated path (#d62728) drawn, and the command (#2ca02c) where the simulated path leaves it: plots,
  // not only the tables (a page without them has none of either).
  EXPECT_GT(count_near(img, 0xd6, 0x27, 0x28), 2000);
  EXPECT_GT(count_near(img, 0x2c, 0xa0, 0x2c), 100);
  ASSERT_EQ(
      std::system((chromium + "--dump-dom file://" + page + " >" + dir + "/dom.html 2>/dev/null").c_str()),
      0);
  const std::string dom = slurp(dir + "/dom.html");
  EXPECT_NE(dom.find("data-ready=\"1\""), std::string::npos);  // the page's script ran to its end
  EXPECT_NE(dom.find("class=\"series\""), std::string::npos);
  EXPECT_NE(dom.find("smooth against ramp planner"), std::string::npos);
}

}  // namespace
