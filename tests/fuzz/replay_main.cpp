// The harnesses without libFuzzer (the GCC test build): runs LLVMFuzzerTestOneInput once on every file of the
// directories and files given, in name order, and says how many; a finding aborts as under the fuzzer.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) __attribute__((weak));

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  std::vector<std::filesystem::path> files;
  for (int k = 1; k < argc; ++k) {
    std::error_code ec;
    if (std::filesystem::is_directory(argv[k], ec)) {
      for (const auto& f : std::filesystem::recursive_directory_iterator(argv[k]))
        if (f.is_regular_file()) files.push_back(f.path());
    } else if (std::filesystem::is_regular_file(argv[k], ec)) {
      files.push_back(argv[k]);
    }  // (a regressions directory that does not exist yet holds nothing)
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    std::fprintf(stderr, "replay %s (%zu bytes)\n", f.c_str(), bytes.size());
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("replayed %zu inputs without a finding\n", files.size());
  return files.empty() ? 1 : 0;
}
