// The bad-input matrix (docs/bad-input.md): every kind of file glint reads, truncated,
// garbage or lying; NaN and Inf in parameters and vertex data; degenerate meshes; missing
// and recursive references; sizes no memory holds; outputs that cannot be written. Each
// case: exit code 2, one line "glint: error: ..." naming the file, line or value, and
// nothing written — the output directory stays as it was (an old output stays intact).
#include "support/cli.h"
#include "support/files.h"
#include "support/scratch.h"

#include <glint/image/exr.h>
#include <glint/io/image.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <string>
#include <vector>

namespace glint {
namespace {

namespace fs = std::filesystem;
const std::string kCornell = GLINT_SOURCE_DIR "/scenes/cornell-box.xml";
const std::string kData = GLINT_SOURCE_DIR "/tests/data";
const std::string kCopperPng = kData + "/normalmaps/copper_brushed_normal.png";

using test::read_bytes;
using test::write_bytes;
std::string garbage(size_t n) {  // deterministic bytes that are no format's header
  std::string s(n, '\0');
  uint32_t x = 2463534242u;
  for (char& c : s) {
    x ^= x << 13, x ^= x >> 17, x ^= x << 5;
    c = char(x & 0xff);
  }
  return s;
}

// CRC-32 of PNG chunks (ISO 3309, as zlib's crc32), to forge a valid IHDR.
uint32_t crc32(const std::string& bytes) {
  uint32_t c = 0xffffffffu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}
void put_be32(std::string& s, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) s[at + size_t(i)] = char((v >> (24 - 8 * i)) & 0xff);
}
// The copper PNG with its IHDR claiming width × height (a valid CRC, the old pixel data).
std::string png_claiming(uint32_t width, uint32_t height) {
  std::string png = read_bytes(kCopperPng);
  put_be32(png, 16, width);
  put_be32(png, 20, height);
  put_be32(png, 29, crc32(png.substr(12, 17)));  // "IHDR" + its 13 bytes
  return png;
}

// A scene around `body`: a camera, an 8×8 film, a constant environment.
std::string scene_with(const std::string& body) {
  return "<scene version=\"3.0.0\">\n" + body +
         "\n<sensor type=\"perspective\"><film type=\"hdrfilm\"><integer name=\"width\" value=\"8\"/>"
         "<integer name=\"height\" value=\"8\"/></film></sensor>\n<emitter type=\"constant\"/>\n</scene>\n";
}
std::string glint_plate(const std::string& map) {
  return "<shape type=\"rectangle\"><bsdf type=\"glint\"><string name=\"normalmap\" value=\"" + map +
         "\"/><string name=\"material\" value=\"Al\"/></bsdf></shape>";
}
std::string mesh_shape(const std::string& type, const std::string& file) {
  return "<shape type=\"" + type + "\"><string name=\"filename\" value=\"" + file + "\"/></shape>";
}
std::string envmap(const std::string& file) {
  return "<emitter type=\"envmap\"><string name=\"filename\" value=\"" + file + "\"/></emitter>";
}
Image test_image(int w, int h, float value) {
  Image img;
  img.width = w;
  img.height = h;
  img.channels = 3;
  img.pixels.assign(size_t(w) * h * 3, value);
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] += float(i % 7) * 0.01f;  // not constant
  return img;
}
Image normals_with_nan(int w, int h) {
  Image img = test_image(w, h, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y, 0) = 0.0f, img.at(x, y, 1) = 0.0f, img.at(x, y, 2) = 1.0f;
  img.at(3, 2, 1) = std::nanf("");
  return img;
}

// One case: files to make in its directory `d`, the glint arguments (`{d}` is the case's
// directory, `{out}` its output directory, which starts empty), the text the message must
// hold, and the kind of run (see Run).
enum class Run { Plain, ReadOnlyDir, FullDisk };
struct Case {
  std::string name;
  std::function<void(const std::string& d)> setup;
  std::string args;
  std::string expect;
  Run run = Run::Plain;
};

std::string render(const std::string& scene, const std::string& extra = "") {
  return "render " + scene + " -q --spp 1 --map-cache '{d}/cache' -o '{out}/o.exr'" + extra;
}
auto files(std::map<std::string, std::string> contents) {
  return [contents](const std::string& d) {
    for (const auto& [name, bytes] : contents) write_bytes(d + "/" + name, bytes);
  };
}

std::vector<Case> cases() {
  const std::string obj_tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::string ply_head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                               "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::vector<Case> c = {
      // ---- scene files
      {"scene_missing", files({}), render("'{d}/missing.xml'"), "missing.xml"},
      {"scene_empty", files({{"s.xml", ""}}), render("'{d}/s.xml'"), "s.xml"},
      {"scene_garbage", files({{"s.xml", garbage(2000)}}), render("'{d}/s.xml'"), "s.xml"},
      {"scene_truncated", files({{"s.xml", scene_with("<shape type=\"sphere\">").substr(0, 60)}}),
       render("'{d}/s.xml'"), "s.xml"},
      {"scene_unknown_root", files({{"s.xml", "<world/>\n"}}), render("'{d}/s.xml'"), "s.xml:1"},
      {"scene_bad_version", files({{"s.xml", "<scene version=\"9.1.0\"/>\n"}}), render("'{d}/s.xml'"), "9.1.0"},
      {"scene_unknown_plugin", files({{"s.xml", scene_with("<shape type=\"blob\"/>")}}), render("'{d}/s.xml'"),
       "s.xml:2"},
      {"float_nan", files({{"s.xml", scene_with("<shape type=\"sphere\"><float name=\"radius\" value=\"nan\"/></shape>")}}),
       render("'{d}/s.xml'"), "s.xml:2"},
      {"float_inf", files({{"s.xml", scene_with("<shape type=\"sphere\"><float name=\"radius\" value=\"inf\"/></shape>")}}),
       render("'{d}/s.xml'"), "s.xml:2"},
      {"float_negative_radius",
       files({{"s.xml", scene_with("<shape type=\"sphere\"><float name=\"radius\" value=\"-1\"/></shape>")}}),
       render("'{d}/s.xml'"), "s.xml:2"},
      {"rgb_nan",
       files({{"s.xml", scene_with("<shape type=\"sphere\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" "
                                   "value=\"0.5, nan, 0.5\"/></bsdf></shape>")}}),
       render("'{d}/s.xml'"), "s.xml:2"},
      {"transform_nan",
       files({{"s.xml", scene_with("<shape type=\"sphere\"><transform name=\"to_world\"><translate x=\"nan\"/>"
                                   "</transform></shape>")}}),
       render("'{d}/s.xml'"), "s.xml:2"},
      {"alpha_inf", files({{"s.xml", scene_with("<shape type=\"rectangle\"><bsdf type=\"roughconductor\"><float "
                                                "name=\"alpha\" value=\"inf\"/></bsdf></shape>")}}),
       render("'{d}/s.xml'"), "s.xml:2"},
      {"lookat_degenerate",
       files({{"s.xml", "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><transform name=\"to_world\">"
                        "<lookat origin=\"0,0,1\" target=\"0,0,1\"/></transform></sensor>\n</scene>\n"}}),
       render("'{d}/s.xml'"), "s.xml:2"},
      {"define_nan", files({}), render("'" + kCornell + "'", " -D res=nan"), "nan"},
      {"define_malformed", files({}), render("'" + kCornell + "'", " -D broken"), "name=value"},
      {"ref_missing", files({{"s.xml", scene_with("<shape type=\"sphere\"><ref id=\"nowhere\"/></shape>")}}),
       render("'{d}/s.xml'"), "nowhere"},
      {"include_missing", files({{"s.xml", scene_with("<include filename=\"gone.xml\"/>")}}), render("'{d}/s.xml'"),
       "gone.xml"},
      {"include_recursive",
       files({{"a.xml", "<scene version=\"3.0.0\"><include filename=\"b.xml\"/></scene>\n"},
              {"b.xml", "<scene version=\"3.0.0\"><include filename=\"a.xml\"/></scene>\n"}}),
       render("'{d}/a.xml'"), "include cycle"},
      {"include_very_deep",
       [](const std::string& d) {
         for (int i = 0; i < 200; ++i)
           write_bytes(d + "/i" + std::to_string(i) + ".xml",
                       "<scene version=\"3.0.0\"><include filename=\"i" + std::to_string(i + 1) + ".xml\"/></scene>\n");
         write_bytes(d + "/i200.xml", "<scene version=\"3.0.0\"/>\n");
       },
       render("'{d}/i0.xml'"), "nested deeper than"},
      // ---- sizes and counts
      {"spp_enormous", files({}), "render '" + kCornell + "' -q --spp 100000000000 -o '{out}/o.exr'",
       "--spp must be at most"},
      {"spp_negative", files({}), "render '" + kCornell + "' -q --spp -4 -o '{out}/o.exr'", "--spp"},
      {"option_unknown", files({}), "render '" + kCornell + "' -q --fast -o '{out}/o.exr'", "--fast"},
      {"option_value_not_a_number", files({}), "render '" + kCornell + "' -q --spp lots -o '{out}/o.exr'", "lots"},
      {"film_beyond_memory", files({}), render("'" + kCornell + "'", " -D res=60000"), "60000x60000 film needs"},
      {"film_above_limit", files({}), render("'" + kCornell + "'", " -D res=100000"), "above 65536"},
      {"max_memory_malformed", files({}), render("'" + kCornell + "'", " --max-memory 2X"), "'2X'"},
      {"map_beyond_max_memory", files({{"s.xml", scene_with(glint_plate("flat:16384"))}}),
       render("'{d}/s.xml'", " --max-memory 1G"), "16384x16384 normal map needs"},
      {"mesh_beyond_max_memory",
       [](const std::string& d) {  // 100 MB of file (sparse): refused before Assimp reads it
         write_bytes(d + "/big.obj", "v 0 0 0\n");
         fs::resize_file(d + "/big.obj", 100'000'000);
         write_bytes(d + "/s.xml", scene_with(mesh_shape("obj", "big.obj")));
       },
       render("'{d}/s.xml'", " --max-memory 1G"), "big.obj': reading it needs"},
      // ---- meshes
      {"obj_missing", files({{"s.xml", scene_with(mesh_shape("obj", "gone.obj"))}}), render("'{d}/s.xml'"),
       "gone.obj"},
      {"obj_empty", files({{"m.obj", ""}, {"s.xml", scene_with(mesh_shape("obj", "m.obj"))}}),
       render("'{d}/s.xml'"), "m.obj"},
      {"obj_garbage", files({{"m.obj", garbage(3000)}, {"s.xml", scene_with(mesh_shape("obj", "m.obj"))}}),
       render("'{d}/s.xml'"), "m.obj"},
      {"obj_index_out_of_range",
       files({{"m.obj", "v 0 0 0\nf 1 2 3\n"}, {"s.xml", scene_with(mesh_shape("obj", "m.obj"))}}),
       render("'{d}/s.xml'"), "m.obj"},
      {"obj_nan_vertex",
       files({{"m.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}, {"s.xml", scene_with(mesh_shape("obj", "m.obj"))}}),
       render("'{d}/s.xml'"), "non-finite position"},
      {"obj_inf_vertex",
       files({{"m.obj", "v 1e39 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}, {"s.xml", scene_with(mesh_shape("obj", "m.obj"))}}),
       render("'{d}/s.xml'"), "non-finite position"},
      {"obj_nan_normal",
       files({{"m.obj", obj_tri + "vn nan 0 1\nf 1//1 2//1 3//1\n"}, {"s.xml", scene_with(mesh_shape("obj", "m.obj"))}}),
       render("'{d}/s.xml'"), "m.obj"},
      {"obj_zero_area",
       files({{"m.obj", "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n"}, {"s.xml", scene_with(mesh_shape("obj", "m.obj"))}}),
       render("'{d}/s.xml'"), "zero area"},
      {"obj_degenerate_collinear",
       files({{"m.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 3 2 1\n"},
              {"s.xml", scene_with(mesh_shape("obj", "m.obj"))}}),
       render("'{d}/s.xml'"), "zero area"},
      {"ply_truncated", files({{"m.ply", ply_head + "0 0 0\n1 0 0\n"}, {"s.xml", scene_with(mesh_shape("ply", "m.ply"))}}),
       render("'{d}/s.xml'"), "m.ply"},
      {"ply_count_lies",
       files({{"m.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\n" + std::string(12, '\0')},
              {"s.xml", scene_with(mesh_shape("ply", "m.ply"))}}),
       render("'{d}/s.xml'"), "corrupt PLY"},
      {"ply_garbage", files({{"m.ply", "ply\n" + garbage(500)}, {"s.xml", scene_with(mesh_shape("ply", "m.ply"))}}),
       render("'{d}/s.xml'"), "m.ply"},
      {"ply_nan_vertex",
       files({{"m.ply", ply_head + "nan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"}, {"s.xml", scene_with(mesh_shape("ply", "m.ply"))}}),
       render("'{d}/s.xml'"), "m.ply"},
      {"mesh_unsupported_format", files({{"m.stl", "solid x\n"}, {"s.xml", scene_with(mesh_shape("obj", "m.stl"))}}),
       render("'{d}/s.xml'"), "m.stl"},
      // ---- normal maps
      {"map_missing", files({{"s.xml", scene_with(glint_plate("gone.png"))}}), render("'{d}/s.xml'"), "gone.png"},
      {"png_truncated",
       files({{"m.png", read_bytes(kCopperPng).substr(0, 20000)}, {"s.xml", scene_with(glint_plate("m.png"))}}),
       render("'{d}/s.xml'"), "m.png"},
      {"png_garbage", files({{"m.png", garbage(4000)}, {"s.xml", scene_with(glint_plate("m.png"))}}),
       render("'{d}/s.xml'"), "m.png"},
      {"png_claims_65536_squared",
       files({{"m.png", png_claiming(65536, 65536)}, {"s.xml", scene_with(glint_plate("m.png"))}}),
       render("'{d}/s.xml'"), "65536x65536x3 image needs"},
      {"png_claims_more_rows",
       files({{"m.png", png_claiming(1024, 3000)}, {"s.xml", scene_with(glint_plate("m.png"))}}),
       render("'{d}/s.xml'"), "m.png"},
      {"jpeg_truncated",
       files({{"m.jpg", read_bytes(kData + "/normalmaps/water_normals.jpg").substr(0, 5000)},
              {"s.xml", scene_with(glint_plate("m.jpg"))}}),
       render("'{d}/s.xml'"), "m.jpg"},
      {"tiff_garbage", files({{"m.tif", garbage(3000)}, {"s.xml", scene_with(glint_plate("m.tif"))}}),
       render("'{d}/s.xml'"), "m.tif"},
      {"exr_nan_normal",
       [](const std::string& d) {
         write_exr(d + "/m.exr", normals_with_nan(8, 8), {});
         write_bytes(d + "/s.xml", scene_with(glint_plate("m.exr")));
       },
       render("'{d}/s.xml'"), "bad texel (3, 2)"},
      {"exr_truncated",
       [](const std::string& d) {
         write_exr(d + "/full.exr", test_image(64, 64, 0.5f), {});
         const std::string b = read_bytes(d + "/full.exr");
         write_bytes(d + "/m.exr", b.substr(0, b.size() / 2));
         fs::remove(d + "/full.exr");
         write_bytes(d + "/s.xml", scene_with(glint_plate("m.exr")));
       },
       render("'{d}/s.xml'"), "m.exr"},
      {"exr_attribute_claims_gigabytes",
       [](const std::string& d) {
         const std::string kept =
             std::string(GLINT_SOURCE_DIR) + "/tests/data/fuzz-regressions/normal_map/exr-attribute-claims-1.7-gb.exr";
         write_bytes(d + "/m.exr", read_bytes(kept));
         write_bytes(d + "/s.xml", scene_with(glint_plate("m.exr")));
       },
       render("'{d}/s.xml'"), "corrupt EXR header: attribute"},
      {"exr_claims_2_30_squared",
       [](const std::string& d) {
         write_exr(d + "/full.exr", test_image(8, 8, 0.5f), {});
         std::string b = read_bytes(d + "/full.exr");
         fs::remove(d + "/full.exr");
         const std::string key("dataWindow\0box2i\0", 17);
         const int32_t max = (1 << 30) - 1;  // xmax, ymax
         std::memcpy(&b[b.find(key) + key.size() + 12], &max, 4);
         std::memcpy(&b[b.find(key) + key.size() + 16], &max, 4);
         write_bytes(d + "/m.exr", b);
         write_bytes(d + "/s.xml", scene_with(glint_plate("m.exr")));
       },
       render("'{d}/s.xml'"), "a 1073741824x1073741824x3 image needs"},
      {"map_one_channel",
       [](const std::string& d) {
         Image g = test_image(4, 4, 0.5f);
         g.channels = 1;
         g.pixels.resize(16);
         write_exr(d + "/m.exr", g, {});
         write_bytes(d + "/s.xml", scene_with(glint_plate("m.exr")));
       },
       render("'{d}/s.xml'"), "3 channels"},
      {"generator_unknown", files({{"s.xml", scene_with(glint_plate("sparkles:64"))}}), render("'{d}/s.xml'"),
       "nor a generator spec"},
      {"generator_size_0", files({{"s.xml", scene_with(glint_plate("scratches:0"))}}), render("'{d}/s.xml'"),
       "scratches:0"},
      {"generator_size_65536", files({{"s.xml", scene_with(glint_plate("flat:65536"))}}), render("'{d}/s.xml'"),
       "65536"},
      {"generator_strength_nan", files({{"s.xml", scene_with(glint_plate("bumps:64:strength=nan"))}}),
       render("'{d}/s.xml'"), "strength"},
      // ---- environment maps
      {"envmap_missing", files({{"s.xml", scene_with(envmap("sky.exr"))}}), render("'{d}/s.xml'"), "sky.exr"},
      {"envmap_garbage", files({{"sky.exr", garbage(5000)}, {"s.xml", scene_with(envmap("sky.exr"))}}),
       render("'{d}/s.xml'"), "sky.exr"},
      {"envmap_nan_pixel",
       [](const std::string& d) {
         Image sky = test_image(16, 8, 1.0f);
         sky.at(5, 3, 2) = std::nanf("");
         write_exr(d + "/sky.exr", sky, {});
         write_bytes(d + "/s.xml", scene_with(envmap("sky.exr")));
       },
       render("'{d}/s.xml'"), "pixel (5, 3)"},
      // ---- outputs
      {"output_wrong_extension", files({}), "render '" + kCornell + "' -q -D res=8 --spp 1 -o '{out}/o.xyz'", "o.xyz"},
      {"output_directory_missing", files({}), "render '" + kCornell + "' -q -D res=8 --spp 1 -o '{out}/no/o.exr'",
       "does not exist"},
      {"output_is_a_directory", [](const std::string& d) { fs::create_directories(d + "/out/o.exr"); },
       "render '" + kCornell + "' -q -D res=8 --spp 1 -o '{out}/o.exr'", "is a directory"},
      {"output_directory_read_only", files({}), "render '" + kCornell + "' -q -D res=8 --spp 1 -o '{out}/o.exr'",
       "not writable", Run::ReadOnlyDir},
      {"output_disk_full", files({}), "render '" + kCornell + "' -q -D res=256 --spp 1 -o '{out}/o.exr'",
       "No space left on device", Run::FullDisk},
      // ---- the other commands
      {"ndf_map_garbage", files({{"m.png", garbage(1000)}}), "ndf --map '{d}/m.png' -o '{out}/n.exr'", "m.png"},
      {"ndf_alpha_nan", files({}), "ndf --generate flat:16 --cache '{d}/cache' --alpha nan -o '{out}/n.exr'",
       "--alpha"},
      {"normalmap_size_0", files({}), "normalmap flat --size 0 -o '{out}/n.exr'", "size"},
      {"compare_garbage",
       [](const std::string& d) {
         write_bytes(d + "/a.exr", garbage(3000));
         write_exr(d + "/b.exr", test_image(8, 8, 0.5f), {});
       },
       "compare '{d}/a.exr' --ref '{d}/b.exr'", "a.exr"},
      {"compare_sizes_differ",
       [](const std::string& d) {
         write_exr(d + "/a.exr", test_image(8, 8, 0.5f), {});
         write_exr(d + "/b.exr", test_image(9, 8, 0.5f), {});
       },
       "compare '{d}/a.exr' --ref '{d}/b.exr'", "b.exr"},
      {"merge_spp_attribute_garbage",
       [](const std::string& d) {
         write_exr(d + "/a.exr", test_image(8, 8, 0.5f),
                   {{"glint:spp", "lots"}, {"glint:film", "8 8"}, {"glint:scene", "s.xml"}});
       },
       "merge '{d}/a.exr' -o '{out}/m.exr'", "lots"},
  };
  return c;
}

// Whether this process may mount (root on Linux with CAP_SYS_ADMIN): the read-only and
// full-disk cases use a small tmpfs there; as another user, a mode-0555 directory stands
// in for the read-only one and RLIMIT_FSIZE (EFBIG) for the full disk.
bool mount_tmpfs(const std::string& dir, const std::string& options) {
  return std::system(("mount -t tmpfs -o " + options + " tmpfs '" + dir + "' 2>/dev/null").c_str()) == 0;
}

std::vector<std::string> listing(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    names.push_back(e.path().lexically_relative(dir).string() + (e.is_regular_file() ? " " + read_bytes(e.path().string()).substr(0, 16) : ""));
  std::sort(names.begin(), names.end());
  return names;
}

std::string substituted(std::string s, const std::string& d) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{out}", d + "/out"}, {"{d}", d}})
    for (size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), value);
  return s;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, OneLineExit2NothingWritten) {
  const Case& c = GetParam();
  const std::string d = test::scratch_dir("bad_input"), out = d + "/out", log = d + "/../" + c.name + ".log";
  fs::create_directories(out);
  c.setup(d);
  std::string prefix;
  bool mounted = false;
  if (c.run == Run::ReadOnlyDir) {
    mounted = mount_tmpfs(out, "ro,size=64k");
    if (!mounted) {
      ASSERT_EQ(::chmod(out.c_str(), 0555), 0);
    }
    if (!mounted && ::geteuid() == 0) {
      GTEST_SKIP() << "root without mount: a mode-0555 directory is writable";
    }
  } else if (c.run == Run::FullDisk) {
    mounted = mount_tmpfs(out, "size=64k");
    if (!mounted) prefix = "trap '' XFSZ; ulimit -f 64; ";  // writes beyond 64 KiB fail (EFBIG)
    write_bytes(out + "/o.exr", "the old output");  // must survive the failed write
  }
  const std::vector<std::string> before = listing(out);
  const std::string cmd = substituted(c.args, d);
  const int status = prefix.empty() ? test::run_cli(cmd, log)
                                    : [&] {
                                        const std::string sh = "bash -c \"" + prefix + "'" + GLINT_CLI_PATH + "' " +
                                                               cmd + " > '" + log + "' 2>&1\"";
                                        const int s = std::system(sh.c_str());
                                        return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
                                      }();
  const std::string text = test::read_text(log);
  EXPECT_EQ(status, 2) << cmd << "\n" << text;
  EXPECT_EQ(text.rfind("glint: error: ", 0), 0u) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  // Under RLIMIT_FSIZE the failed write reports EFBIG, not ENOSPC.
  const std::string expect = c.run == Run::FullDisk && !mounted ? "File too large" : c.expect;
  EXPECT_NE(text.find(expect), std::string::npos) << "expected '" << expect << "' in: " << text;
  EXPECT_EQ(listing(out), before) << "the output directory changed";
  if (mounted) std::system(("umount '" + out + "'").c_str());
  if (c.run == Run::ReadOnlyDir && !mounted) ::chmod(out.c_str(), 0755);
}

INSTANTIATE_TEST_SUITE_P(, BadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

// Every case is in the documentation's table, and the table lists no case the tests lack.
TEST(BadInputMatrix, DocumentedCaseByCase) {
  const std::string doc = test::read_text(GLINT_SOURCE_DIR "/docs/bad-input.md");
  size_t rows = 0;
  for (const Case& c : cases()) {
    EXPECT_NE(doc.find("| `" + c.name + "` |"), std::string::npos) << c.name << " is not in docs/bad-input.md";
    ++rows;
  }
  size_t documented = 0;
  for (size_t at = 0; (at = doc.find("\n| `", at)) != std::string::npos; ++at) ++documented;
  EXPECT_EQ(documented, rows) << "docs/bad-input.md lists cases the tests do not have";
  EXPECT_GE(rows, 40u);
}

}  // namespace
}  // namespace glint
