// tests/fuzz/test_fuzz_regressions.cpp — replays every kept input of the fuzz targets
// through the same entry points (entry_points.h): the inputs that once crashed or hung a
// target (tests/data/fuzz-regressions/<entry>/) and the committed seeds
// (tests/fuzz/seeds/<entry>/). Each must end in success or a glint::Error, which the entry
// point catches; a crash, another exception or a failed check fails the test.
#include "entry_points.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace glint::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

class FuzzReplay : public testing::TestWithParam<EntryPoint> {};

TEST_P(FuzzReplay, KeptInputsEndCleanly) {
  const EntryPoint entry = GetParam();
  std::vector<fs::path> files = files_in(fs::path(GLINT_SOURCE_DIR) / "tests/data/fuzz-regressions" / entry.name);
  const std::vector<fs::path> seeds = files_in(fs::path(GLINT_SOURCE_DIR) / "tests/fuzz/seeds" / entry.name);
  files.insert(files.end(), seeds.begin(), seeds.end());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    std::ifstream in(file, std::ios::binary);
    ASSERT_TRUE(in) << "cannot read " << file;
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    EXPECT_EQ(entry.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Entries, FuzzReplay, testing::ValuesIn(entry_points()),
                         [](const testing::TestParamInfo<EntryPoint>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace glint::fuzz
