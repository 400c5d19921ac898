// The memory limit: sizes as users write them, the check's message, the default limit, and
// a prediction (the film's) against the memory it really takes.
#include "support/scratch.h"

#include <glint/core/memory_limit.h>
#include <glint/io/image.h>
#include <glint/render/film.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <string>

namespace glint {
namespace {

constexpr uint64_t kMiB = 1024 * 1024;

// Restores the default limit when a test ends, whatever it set.
struct LimitGuard {
  ~LimitGuard() { set_memory_limit(0); }
};

TEST(MemoryLimit, ParsesSizesAsUsersWriteThem) {
  EXPECT_EQ(parse_memory_size("512M"), 512 * kMiB);
  EXPECT_EQ(parse_memory_size("512MiB"), 512 * kMiB);
  EXPECT_EQ(parse_memory_size("512mb"), 512 * kMiB);
  EXPECT_EQ(parse_memory_size("8G"), 8192 * kMiB);
  EXPECT_EQ(parse_memory_size("1.5GiB"), 1536 * kMiB);
  EXPECT_EQ(parse_memory_size("2T"), 2 * 1024 * 1024 * kMiB);
  EXPECT_EQ(parse_memory_size("64K"), 64u * 1024u);
  EXPECT_EQ(parse_memory_size("1000000"), 1000000u);
  EXPECT_EQ(parse_memory_size("100B"), 100u);
  for (const char* bad : {"", "0", "-1", "2X", "M", "1e3", "nan", "inf", "1.5.2G", "8GG", "8 G", "0.1"})
    EXPECT_NE(test::error_of([&] { parse_memory_size(bad); }).find("bad memory size '" + std::string(bad) + "'"),
              std::string::npos)
        << bad;
}

TEST(MemoryLimit, FormatsBytesInBinaryUnits) {
  EXPECT_EQ(format_bytes(100), "100 B");
  EXPECT_EQ(format_bytes(1536), "1.5 KiB");
  EXPECT_EQ(format_bytes(320.0 * double(kMiB)), "320 MiB");
  EXPECT_EQ(format_bytes(1.5 * 1024.0 * double(kMiB)), "1.5 GiB");
}

TEST(MemoryLimit, DefaultIsWhatTheMachineGives) {
  const LimitGuard guard;
  set_memory_limit(0);
  const uint64_t physical = uint64_t(sysconf(_SC_PHYS_PAGES)) * uint64_t(sysconf(_SC_PAGE_SIZE));
  EXPECT_GT(memory_limit(), 0u);
  EXPECT_LE(memory_limit(), physical);
  EXPECT_EQ(memory_limit(), available_memory_limit());
  EXPECT_GT(resident_memory(), 0u);
  EXPECT_LT(resident_memory(), memory_limit());
  set_memory_limit(123 * kMiB);
  EXPECT_EQ(memory_limit(), 123 * kMiB);
}

TEST(MemoryLimit, CheckNamesWhatHowMuchAndTheLimit) {
  const LimitGuard guard;
  set_memory_limit(resident_memory() + 64 * kMiB);
  EXPECT_NO_THROW(ensure_memory_fits(16.0 * double(kMiB), "a small thing"));
  const std::string msg = test::error_of([] { ensure_memory_fits(512.0 * double(kMiB), "a big thing"); });
  EXPECT_NE(msg.find("a big thing needs 512 MiB"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--max-memory"), std::string::npos) << msg;
  EXPECT_NE(msg.find("in use"), std::string::npos) << msg;
  // Images are refused from their header, before their pixels are allocated.
  const std::string dir = test::scratch_dir("memory_limit");
  Image img;
  img.width = img.height = 1024;
  img.channels = 3;
  img.pixels.assign(size_t(1024) * 1024 * 3, 0.5f);
  write_png_preview(dir + "/big.png", img);
  img = Image{};
  set_memory_limit(resident_memory() + 4 * kMiB);  // the 1024² float image needs 12 MiB
  const std::string read_msg = test::error_of([&] { read_image(dir + "/big.png"); });
  EXPECT_NE(read_msg.find("1024x1024x3 image needs"), std::string::npos) << read_msg;
  set_memory_limit(0);
  EXPECT_EQ(read_image(dir + "/big.png").width, 1024);
}

// The film's prediction bounds what a film and its developed image take, and is not far
// above it (a prediction twice too high would refuse renders that fit).
TEST(MemoryLimit, FilmPredictionBoundsItsMemory) {
  const int w = 2048, h = 2048;
  const double before = double(resident_memory());
  Film film(0, 0, w, h);
  const Image developed = film.develop();
  const double used = double(resident_memory()) - before;
  const double predicted = Film::peak_bytes(w, h);
  EXPECT_LE(used, predicted) << "film and image took " << used << " bytes, predicted " << predicted;
  EXPECT_GE(used, 0.4 * predicted) << "film and image took " << used << " bytes, predicted " << predicted;
  EXPECT_EQ(developed.width, w);
}

}  // namespace
}  // namespace glint
