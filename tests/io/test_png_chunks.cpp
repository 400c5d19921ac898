// The PNG chunk walk that runs before OpenImageIO opens a file (src/io/png_chunks.h).
#include <glint/core/error.h>
#include <glint/io/image.h>
#include "io/png_chunks.h"

#include "support/files.h"
#include "support/scratch.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

namespace glint {
namespace {

// The message read_image throws for `path` (a test failure if it throws none).
std::string error_of(const std::string& path) {
  return test::error_of([&] { read_image(path); });
}

TEST(PngChunks, ValidFilesPassAndOthersAreLeftToTheirReaders) {
  const std::string dir = test::scratch_dir("png_chunks");
  Image img{3, 2, 3, {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f, 1.0f, 0.0f, 0.5f, 0.25f, 0.75f, 0.5f,
                      0.1f, 0.9f, 0.3f}};
  write_png_raw(dir + "/ok.png", img);
  EXPECT_NO_THROW(check_png_chunks(dir + "/ok.png"));
  EXPECT_EQ(read_image(dir + "/ok.png").width, 3);
  test::write_bytes(dir + "/text.png", "not a PNG at all");
  EXPECT_NO_THROW(check_png_chunks(dir + "/text.png"));
  EXPECT_NO_THROW(check_png_chunks(dir + "/missing.png"));
}

TEST(PngChunks, ChunksClaimingMoreThanTheFileAreRefusedBeforeLibpngReadsThem) {
  const std::string kept = std::string(GLINT_SOURCE_DIR) + "/tests/data/fuzz-regressions/normal_map/png-text-chunk-claims-1.7-gb.png";
  const auto start = std::chrono::steady_clock::now();
  const std::string message = error_of(kept);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_NE(message.find("cannot read '" + kept + "': corrupt PNG: chunk 'tEXt' claims 1694499712 bytes, the file has 1694 after it"),
            std::string::npos)
      << message;

  // A valid file cut inside its image data.
  const std::string dir = test::scratch_dir("png_chunks");
  Image img{16, 16, 3, std::vector<float>(16 * 16 * 3)};
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = float((i * 7919) % 256) / 255.0f;
  write_png_raw(dir + "/cut.png", img);
  const std::string whole = test::read_bytes(dir + "/cut.png");
  test::write_bytes(dir + "/cut.png", whole.substr(0, whole.size() / 2));
  EXPECT_NE(error_of(dir + "/cut.png").find("corrupt PNG: chunk 'IDAT' claims "), std::string::npos) << error_of(dir + "/cut.png");
}

}  // namespace
}  // namespace glint
