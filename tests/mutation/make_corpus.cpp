// rds_mutation_corpus --out DIR --count N [--seed S] [--source DIR]
//
// Writes the mutation sweep's variants as a seed corpus for a fuzzer: N model variants per shipped model into
// DIR/models/ and N program variants per shipped program into DIR/programs/, plus the unmutated bases, and
// DIR/index.tsv (file, seed, mutation description; control characters escaped). Deterministic: the same
// (--seed, --count) writes the same bytes on every platform.
#include <sys/stat.h>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/fixtures/build_paths.hpp"
#include "tests/mutation/json_mutator.hpp"

namespace {

using rds::mutation::BaseKind;

struct Base {
  const char* path;  // under the source dir
  const char* stem;  // file-name stem in the corpus
  BaseKind kind;
};

const Base kBases[] = {{"models/puma560.json", "puma560", BaseKind::Model},
                       {"models/kr16.json", "kr16", BaseKind::Model},
                       {"models/planar2.json", "planar2", BaseKind::Model},
                       {"models/programs/puma_corner.json", "puma_corner", BaseKind::Program},
                       {"models/programs/kr16_pick_place.json", "kr16_pick_place", BaseKind::Program}};

[[noreturn]] void die(const std::string& what) {
  std::cerr << "error: " << what << "\n";
  std::exit(2);
}

void usage() {
  std::cout << "usage: rds_mutation_corpus --out DIR --count N [--seed S] [--source DIR]\n"
               "  writes N variants of every shipped model and program into DIR/models, DIR/programs\n";
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) die(path + ": cannot read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) die(path + ": cannot write");
}

void make_dir(const std::string& path) {
  if (mkdir(path.c_str(), 0755) != 0 && errno != EEXIST) die(path + ": " + std::strerror(errno));
}

uint64_t parse_u64(const char* flag, const char* text) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text, &end, 0);
  if (errno != 0 || end == text || *end != '\0' || text[0] == '-') die(std::string(flag) + ": not a count");
  return v;
}

std::string escaped(const std::string& s) {  // one TSV field
  std::string out;
  for (unsigned char c : s) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out, source = rds::test::source_dir();
  uint64_t count = 0, seed = 20240601;
  bool have_count = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) die(a + ": needs a value");
      return argv[++i];
    };
    if (a == "--out") {
      out = value();
    } else if (a == "--count") {
      count = parse_u64("--count", value());
      have_count = true;
    } else if (a == "--seed") {
      seed = parse_u64("--seed", value());
    } else if (a == "--source") {
      source = value();
    } else if (a == "--help" || a == "-h") {
      usage();
      return 0;
    } else {
      die(a + ": unknown argument (see --help)");
    }
  }
  if (out.empty() || !have_count) die("--out and --count are required (see --help)");
  make_dir(out);
  make_dir(out + "/models");
  make_dir(out + "/programs");
  std::ofstream index(out + "/index.tsv");
  index << "file\tseed\tmutation\n";
  size_t written = 0;
  for (size_t b = 0; b < std::size(kBases); ++b) {
    const Base& base = kBases[b];
    const std::string text = read_file(source + "/" + base.path);
    const std::string dir = out + (base.kind == BaseKind::Model ? "/models/" : "/programs/");
    write_file(dir + base.stem + ".json", text);
    index << dir.substr(out.size() + 1) << base.stem << ".json\t-\tbase\n";
    ++written;
    for (uint64_t k = 0; k < count; ++k) {
      const uint64_t s = rds::mutation::mix_seed(rds::mutation::mix_seed(seed, b), k);
      const rds::mutation::Variant v = rds::mutation::mutate(s, text, base.kind);
      char name[96];
      std::snprintf(name, sizeof name, "%s_%06llu.json", base.stem, static_cast<unsigned long long>(k));
      write_file(dir + name, v.text);
      index << dir.substr(out.size() + 1) << name << "\t" << s << "\t" << escaped(v.description) << "\n";
      ++written;
    }
  }
  if (!index) die(out + "/index.tsv: cannot write");
  std::cout << "wrote " << written << " files to " << out << " (seed " << seed << ", " << count
            << " variants per base)\n";
  return 0;
}
