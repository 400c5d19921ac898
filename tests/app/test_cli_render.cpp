// `glint render`: a run with its outputs and summary, -D overrides, crops, bad input
// (one error line, exit 2, no output) and Ctrl-C (the partial image is saved, exit 130).
#include "support/cli.h"
#include "support/scratch.h"

#include <glint/io/image.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace glint {
namespace {

namespace fs = std::filesystem;
const std::string kCornell = GLINT_SOURCE_DIR "/scenes/cornell-box.xml";

TEST(CliRender, WritesExrWithMetadataPngAndSummary) {
  const std::string dir = test::scratch_dir("cli_render");
  const std::string exr = dir + "/cb.exr", log = dir + "/log.txt";
  ASSERT_EQ(test::run_cli("render '" + kCornell + "' -D res=24 -D spp=3 --seed 5 -o '" + exr + "'", log), 0)
      << test::read_text(log);
  ImageFileInfo info;
  const Image img = read_image(exr, &info);
  EXPECT_EQ(img.width, 24);
  EXPECT_EQ(img.height, 24);
  EXPECT_EQ(info.metadata["glint:spp"], "3");
  EXPECT_EQ(info.metadata["glint:seed"], "5");
  EXPECT_EQ(info.metadata["glint:film"], "24 24");
  EXPECT_NE(info.metadata["glint:scene"].find("cornell-box.xml"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/cb.png"));
  const std::string out = test::read_text(log);
  EXPECT_CONTAINS(out, "3 spp in");
  EXPECT_CONTAINS(out, "Mrays/s");
  EXPECT_CONTAINS(out, "peak memory");
}

TEST(CliRender, CropWritesItsWindowAndRecordsIt) {
  const std::string dir = test::scratch_dir("cli_render");
  const std::string exr = dir + "/crop.exr", log = dir + "/log.txt";
  ASSERT_EQ(test::run_cli("render '" + kCornell + "' -D res=32 --spp 2 --crop 4 8 10 6 --no-png -o '" +
                          exr + "'", log), 0) << test::read_text(log);
  ImageFileInfo info;
  const Image img = read_image(exr, &info);
  EXPECT_EQ(img.width, 10);
  EXPECT_EQ(img.height, 6);
  EXPECT_EQ(info.metadata["glint:crop"], "4 8 10 6");
  EXPECT_FALSE(fs::exists(dir + "/crop.png"));
}

TEST(CliRender, BadInputExits2WithoutOutput) {
  const std::string dir = test::scratch_dir("cli_render");
  const std::string exr = dir + "/out.exr", log = dir + "/log.txt";
  {
    std::ofstream bad(dir + "/bad.xml");
    bad << "<scene version=\"3.0.0\">\n  <shape type=\"sphere\">\n    <float name=\"radius\" value=\"-1\"/>\n"
           "  </shape>\n</scene>\n";
    std::ofstream nomesh(dir + "/nomesh.xml");
    nomesh << "<scene version=\"3.0.0\">\n  <shape type=\"obj\">\n    <string name=\"filename\" "
              "value=\"gone.obj\"/>\n  </shape>\n</scene>\n";
    std::ofstream noenv(dir + "/noenv.xml");
    noenv << "<scene version=\"3.0.0\">\n<emitter type=\"envmap\">\n<string name=\"filename\" "
             "value=\"sky.exr\"/>\n</emitter>\n</scene>\n";
    std::ofstream corrupt(dir + "/corrupt.obj");
    corrupt << "v 0 0 0\nf 1 2 3\n";
    std::ofstream badmesh(dir + "/badmesh.xml");
    badmesh << "<scene version=\"3.0.0\">\n<shape type=\"obj\">\n<string name=\"filename\" "
               "value=\"corrupt.obj\"/>\n</shape>\n</scene>\n";
    // An image whose header claims 65536 × 65536 pixels (48 GiB as floats) over 3 bytes.
    std::ofstream liar(dir + "/liar.ppm", std::ios::binary);
    liar << "P6\n65536 65536\n255\nabc";
    std::ofstream liarmap(dir + "/liarmap.xml");
    liarmap << "<scene version=\"3.0.0\">\n<shape type=\"rectangle\">\n<bsdf type=\"glint\">"
               "<string name=\"normalmap\" value=\"liar.ppm\"/></bsdf>\n</shape>\n</scene>\n";
  }
  const struct {
    std::string args, expect;
  } cases[] = {
      {"'" + dir + "/missing.xml'", "missing.xml"},
      {"'" + dir + "/bad.xml'", "bad.xml:3"},
      {"'" + dir + "/nomesh.xml'", "gone.obj"},
      {"'" + dir + "/noenv.xml'", "sky.exr"},
      {"'" + dir + "/badmesh.xml'", "corrupt.obj"},
      {"'" + kCornell + "' -D res=16 --crop 0 0 40 40", "not inside the 16x16 film"},
      {"'" + kCornell + "' -D res=16 --spp -4", "--spp"},
      {"'" + kCornell + "' -D res=16 --time -1", "--time"},
      {"'" + kCornell + "' -D res=16 --direct fancy", "fancy"},
      {"'" + kCornell + "' -D res=16 -D broken", "name=value"},
      {"'" + kCornell + "' -D res=abc", "abc"},
      {"'" + dir + "/liarmap.xml'", "memory limit"},  // refused before allocating
      {"'" + kCornell + "' -D res=16 --spp 1000000000000", "--spp must be at most"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(test::run_cli("render " + c.args + " -o '" + exr + "'", log), 2) << c.args;
    const std::string out = test::read_text(log);
    EXPECT_CONTAINS(out, c.expect);
    EXPECT_CONTAINS(out, "glint: error:");
    EXPECT_FALSE(fs::exists(exr)) << c.args;
  }
}

TEST(CliRender, CtrlCSavesThePartialImage) {
  const std::string dir = test::scratch_dir("cli_render");
  const std::string exr = dir + "/long.exr", log = dir + "/log.txt";
  // SIGINT once the scene is loaded (the "loaded in" line; the handler is installed
  // before loading) into a render that would take minutes; exit code 130 (128 + SIGINT).
  const std::string status_file = dir + "/status";
  {
    std::ofstream sh(dir + "/interrupt.sh");
    sh << "'" << GLINT_CLI_PATH << "' render '" << kCornell << "' -D res=64 --spp 100000 -o '"
       << exr << "' > '" << log << "' 2>&1 & pid=$!\n"
       << "for i in $(seq 600); do grep -q 'loaded in' '" << log << "' && break; sleep 0.1; done\n"
       << "sleep 0.5; kill -INT $pid; wait $pid; echo $? > '" << status_file << "'\n";
  }
  ASSERT_EQ(std::system(("bash '" + dir + "/interrupt.sh'").c_str()), 0);
  EXPECT_EQ(test::read_text(status_file), "130\n") << test::read_text(log);
  ImageFileInfo info;
  const Image img = read_image(exr, &info);
  EXPECT_EQ(img.width, 64);
  EXPECT_EQ(info.metadata["glint:interrupted"], "true");
  EXPECT_CONTAINS(test::read_text(log), "interrupted by SIGINT, saved the partial image " + exr);
  double sum = 0.0;
  for (float v : img.pixels) sum += v;
  EXPECT_GT(sum, 0.0);
}

}  // namespace
}  // namespace glint
