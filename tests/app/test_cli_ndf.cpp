// `glint ndf`: a run that works, and every bad input giving one error line, exit 2 and no
// output file.
#include "support/cli.h"
#include "support/scratch.h"

#include <glint/io/image.h>

#include <gtest/gtest.h>

#include <filesystem>

namespace glint {
namespace {

namespace fs = std::filesystem;

TEST(CliNdf, RendersImageAndSummary) {
  const std::string dir = test::scratch_dir("cli_ndf");
  const std::string exr = dir + "/ndf.exr", log = dir + "/log.txt";
  ASSERT_EQ(test::run_cli("ndf --generate bumps:64:seed=1 --cache '" + dir + "/cache' --sigma 2 "
                          "--alpha 0.05 --size 48 -o '" + exr + "'", log), 0)
      << test::read_text(log);
  const std::string out = test::read_text(log);
  EXPECT_NE(out.find("integral of P-bar over the window"), std::string::npos) << out;
  EXPECT_NE(out.find("nodes"), std::string::npos) << out;
  Image img = read_image(exr);
  EXPECT_EQ(img.width, 48);
  EXPECT_TRUE(fs::exists(dir + "/ndf.png"));
  // The fitted window holds the lobes of every slope in the footprint: ∫ P̄ ≈ 1.
  const std::string key = "over the window: ";
  ASSERT_NE(out.find(key), std::string::npos);
  double integral = std::stod(out.substr(out.find(key) + key.size()));
  EXPECT_NEAR(integral, 1.0, 0.05);
}

TEST(CliNdf, BadInputExits2WithoutOutput) {
  const std::string dir = test::scratch_dir("cli_ndf");
  const std::string exr = dir + "/ndf.exr", log = dir + "/log.txt";
  const std::string gen = "--generate bumps:32:seed=1 --cache '" + dir + "/cache' --size 8 ";
  const struct {
    std::string args, expect;
  } cases[] = {
      {"--map '" + dir + "/missing.png'", "missing.png"},
      {gen + "--map x.png", "exactly one"},
      {"", "exactly one"},
      {gen + "--alpha -1", "--alpha"},
      {gen + "--alpha 0.1 --mode smooth", "smooth"},
      {gen + "--mode fancy", "fancy"},
      {gen + "--size 0", "--size"},
      {gen + "--sigma 0", "--sigma"},
      {"--generate wobbly:32 --size 8", "wobbly"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(test::run_cli("ndf " + c.args + " -o '" + exr + "'", log), 2) << c.args;
    std::string out = test::read_text(log);
    EXPECT_NE(out.find(c.expect), std::string::npos) << c.args << ": " << out;
    EXPECT_FALSE(fs::exists(exr)) << c.args;
  }
}

TEST(CliNdf, HelpDocumentsEveryFlag) {
  const std::string dir = test::scratch_dir("cli_ndf");
  ASSERT_EQ(test::run_cli("ndf --help", dir + "/log.txt"), 0);
  std::string out = test::read_text(dir + "/log.txt");
  for (const char* flag : {"--map", "--generate", "--cache", "--green-down", "--uv", "--sigma", "--alpha",
                           "--mode", "--size", "--window", "--window-center", "--dhalf", "--seed", "--log",
                           "--output"})
    EXPECT_NE(out.find(flag), std::string::npos) << flag;
}

}  // namespace
}  // namespace glint
