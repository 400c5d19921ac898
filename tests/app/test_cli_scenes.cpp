// The shipped scenes (scenes/*.xml, enumerated at run time): each renders at 16² and 2 spp
// with --glints on and off, exits 0 and writes finite pixels; generated glint maps are
// swapped for 256² ones of the same kind. Bad glint BSDF input exits 2 with one error
// naming the scene line and writes nothing.
#include "support/cli.h"
#include "support/scratch.h"

#include <glint/io/image.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace glint {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> shipped_scenes() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(GLINT_SOURCE_DIR "/scenes"))
    if (e.is_regular_file() && e.path().extension() == ".xml") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The value of <default name="NAME" value="..."/> in xml, or "" if the scene declares none.
std::string default_of(const std::string& xml, const std::string& name) {
  const std::regex re("<default\\s+name=\"" + name + "\"\\s+value=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(xml, m, re) ? m[1].str() : std::string();
}

class CliScenes : public ::testing::TestWithParam<std::string> {};

TEST_P(CliScenes, RendersFiniteWithGlintsOnAndOff) {
  const std::string scene = GLINT_SOURCE_DIR "/scenes/" + GetParam();
  const std::string xml = test::read_text(scene);
  if (default_of(xml, "res").empty() || default_of(xml, "spp").empty())
    GTEST_SKIP() << GetParam() << " declares no <default> res and spp, so -D res=16 -D spp=2 would not apply";
  const std::string dir = test::scratch_dir("cli_scenes");
  std::string args = "-D res=16 -D spp=2 --map-cache '" + dir + "/maps'";
  // A generated map (kind:size...) becomes a 256² map of the same kind; image files stay.
  const std::string map = default_of(xml, "map");
  const std::smatch kind = [&] {
    std::smatch m;
    std::regex_search(map, m, std::regex("^(scratches|brushed|flakes|bumps|waves|flat):"));
    return m;
  }();
  if (!kind.empty()) args += " -D map=" + kind[1].str() + ":256:seed=1";
  // A procedural water sheet (the pool) at 32² vertices: the caustic precomputation stays short.
  if (!default_of(xml, "water_res").empty()) args += " -D water_res=32";
  // Glints and caustic NEE both on, then both off (the plain path tracer).
  for (const std::string glints : {"on", "off"}) {
    const std::string exr = dir + "/" + glints + ".exr", log = dir + "/" + glints + ".txt";
    ASSERT_EQ(test::run_cli("render '" + scene + "' " + args + " --glints " + glints + " --snee " + glints + " -q --no-png -o '" +
                            exr + "'", log), 0)
        << GetParam() << " --glints " << glints << ":\n" << test::read_text(log);
    const Image img = read_image(exr);
    EXPECT_EQ(img.width, 16) << GetParam();
    size_t bad = 0;
    for (float v : img.pixels) bad += !std::isfinite(v);
    EXPECT_EQ(bad, 0u) << GetParam() << " --glints " << glints << ": NaN/Inf values";
  }
}

INSTANTIATE_TEST_SUITE_P(, CliScenes, ::testing::ValuesIn(shipped_scenes()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string name = p.param.substr(0, p.param.size() - 4);
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(CliScenesBadInput, BadGlintInputExits2NamingTheLine) {
  const std::string dir = test::scratch_dir("cli_scenes");
  // The glint BSDF is on line 3, normalmap on 4, tiling on 5, alpha on 6, the base on 7.
  const auto write = [&](const std::string& name, const std::string& map, const std::string& tiling,
                         const std::string& alpha, const std::string& base) {
    std::ofstream(dir + "/" + name + ".xml")
        << "<scene version=\"3.0.0\">\n"
           "    <shape type=\"rectangle\">\n"
           "        <bsdf type=\"glint\">\n"
           "            <string name=\"normalmap\" value=\"" << map << "\"/>\n"
           "            <float name=\"tiling\" value=\"" << tiling << "\"/>\n"
           "            <float name=\"alpha\" value=\"" << alpha << "\"/>\n"
           "            <" << base << "/>\n"
           "        </bsdf>\n"
           "    </shape>\n"
           "    <sensor type=\"perspective\">\n"
           "        <film type=\"hdrfilm\">\n"
           "            <integer name=\"width\" value=\"8\"/>\n"
           "            <integer name=\"height\" value=\"8\"/>\n"
           "        </film>\n"
           "    </sensor>\n"
           "    <emitter type=\"constant\"/>\n"
           "</scene>\n";
  };
  const std::string al = "string name=\"material\" value=\"Al\"";
  write("ok", "flat:16", "1", "0.01", al);
  write("nofile", "gone.png", "1", "0.01", al);
  write("size0", "scratches:0", "1", "0.01", al);
  write("seedneg", "flakes:64:seed=-1", "1", "0.01", al);
  write("rough", "flat:16", "1", "-0.1", al);
  write("tiling", "flat:16", "0", "0.01", al);
  write("ior0", "flat:16", "1", "0.01", "float name=\"int_ior\" value=\"0\"");
  write("bothbases", "flat:16", "1", "0.01", "float name=\"int_ior\" value=\"1.5\"/><" + al);
  const std::string cache = " --map-cache '" + dir + "/maps'";
  const std::string log = dir + "/log.txt";
  // The valid twin renders, so the failures below are the parameters'.
  ASSERT_EQ(test::run_cli("render '" + dir + "/ok.xml' -q" + cache + " -o '" + dir + "/ok.exr'", log), 0)
      << test::read_text(log);
  write("okglass", "flat:16", "1", "0.01", "string name=\"int_ior\" value=\"water\"");  // a named IOR
  ASSERT_EQ(test::run_cli("render '" + dir + "/okglass.xml' -q" + cache + " -o '" + dir + "/okglass.exr'", log), 0)
      << test::read_text(log);
  const struct {
    std::string name, where, what;
  } cases[] = {
      {"nofile", "nofile.xml:4:", "gone.png"},
      {"size0", "size0.xml:3:", "scratches:0"},
      {"seedneg", "seedneg.xml:3:", "seed"},
      {"rough", "rough.xml:6:", "alpha"},
      {"tiling", "tiling.xml:5:", "tiling"},
      {"ior0", "ior0.xml:7:", "int_ior"},
      {"bothbases", "bothbases.xml:3:", "exclude each other"},
  };
  for (const auto& c : cases) {
    const std::string exr = dir + "/" + c.name + ".exr";
    EXPECT_EQ(test::run_cli("render '" + dir + "/" + c.name + ".xml' -q" + cache + " -o '" + exr + "'", log), 2)
        << c.name;
    const std::string out = test::read_text(log);
    EXPECT_CONTAINS(out, "glint: error:");
    EXPECT_CONTAINS(out, c.where);
    EXPECT_CONTAINS(out, c.what);
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << c.name << ": " << out;
    EXPECT_FALSE(fs::exists(exr)) << c.name;
    EXPECT_FALSE(fs::exists(dir + "/" + c.name + ".png")) << c.name;
  }
}

}  // namespace
}  // namespace glint
