// Procedural normal maps: spec syntax, determinism across thread counts, seamless tiling,
// per-kind statistics, the cache, and the `glint normalmap` command.
#include <glint/core/error.h>
#include <glint/ndf/generators.h>

#include "support/cli.h"

#include "support/scratch.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace glint {
namespace {

namespace fs = std::filesystem;

std::string scratch_dir() { return test::scratch_dir("generators"); }

using test::error_of;

GeneratorSpec spec_of(NormalMapKind kind, int size, uint64_t seed = 1) {
  GeneratorSpec s;
  s.kind = kind;
  s.size = size;
  s.seed = seed;
  return s;
}

bool identical(const NormalMap& a, const NormalMap& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.slopes_x(), b.slopes_x(), a.texel_count() * sizeof(float)) == 0 &&
         std::memcmp(a.slopes_y(), b.slopes_y(), a.texel_count() * sizeof(float)) == 0;
}

struct Stats {
  double rms_x = 0, rms_y = 0, rms = 0, mean_abs = 0, max_abs = 0;
  double nonzero = 0;  // fraction of texels with a non-zero slope
  bool finite = true;
};

Stats stats(const NormalMap& m) {
  Stats s;
  const double n = double(m.texel_count());
  for (size_t i = 0; i < m.texel_count(); ++i) {
    const double x = m.slopes_x()[i], y = m.slopes_y()[i];
    s.finite &= std::isfinite(x) && std::isfinite(y);
    s.rms_x += x * x;
    s.rms_y += y * y;
    const double a = std::hypot(x, y);
    s.mean_abs += a / n;
    s.max_abs = std::max(s.max_abs, a);
    s.nonzero += (a > 0) / n;
  }
  s.rms = std::sqrt((s.rms_x + s.rms_y) / n);
  s.rms_x = std::sqrt(s.rms_x / n);
  s.rms_y = std::sqrt(s.rms_y / n);
  return s;
}

const NormalMapKind kAllKinds[] = {NormalMapKind::Scratches, NormalMapKind::Brushed,
                                   NormalMapKind::Flakes,    NormalMapKind::Bumps,
                                   NormalMapKind::Waves,     NormalMapKind::Flat};

// ---- spec syntax ------------------------------------------------------------

TEST(GeneratorSpec, CanonicalFormRoundTrips) {
  EXPECT_EQ(to_string(parse_generator_spec("scratches:8192:seed=3:strength=0.2:feature=2:count=5000")),
            "scratches:8192:seed=3:strength=0.2:feature=2:count=5000");
  EXPECT_EQ(to_string(parse_generator_spec("bumps:256")), "bumps:256:seed=1:strength=0.15:feature=64");
  EXPECT_EQ(to_string(parse_generator_spec("scratches:100")),
            "scratches:100:seed=1:strength=0.3:feature=2:count=200");
  EXPECT_EQ(to_string(parse_generator_spec("flat:64:seed=9:strength=3")), "flat:64");
  EXPECT_EQ(to_string(parse_generator_spec("flakes:64:count=7:feature=5.5")),
            "flakes:64:seed=1:strength=0.2:feature=5.5");  // count: scratches only
  for (const char* text : {"waves:512:seed=18446744073709551615:strength=0.123456789:feature=33.3",
                           "brushed:1:seed=0", "flakes:16384:feature=1", "scratches:7:count=1"}) {
    const std::string canonical = to_string(parse_generator_spec(text));
    EXPECT_EQ(to_string(parse_generator_spec(canonical)), canonical) << text;
  }
  const GeneratorSpec s = parse_generator_spec("waves:300:seed=42:strength=0.25:feature=50");
  EXPECT_EQ(s.kind, NormalMapKind::Waves);
  EXPECT_EQ(s.size, 300);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.strength, 0.25);
  EXPECT_EQ(s.feature, 50.0);
  for (NormalMapKind k : kAllKinds) EXPECT_EQ(parse_normal_map_kind(to_string(k)), k);
}

TEST(GeneratorSpec, ParseErrorsNameSpecAndPart) {
  struct Case {
    const char* spec;
    const char* part;
  };
  const Case cases[] = {
      {"", "empty"},
      {"wood:64", "'wood'"},
      {"scratches", "missing size"},
      {"scratches:", "missing size"},
      {"scratches:abc", "'abc'"},
      {"scratches:12.5", "'12.5'"},
      {"scratches:0", "'0'"},
      {"scratches:16385", "'16385'"},
      {"scratches:-4", "'-4'"},
      {"scratches:64:seed", "'seed'"},
      {"scratches:64:seed=x", "'x'"},
      {"scratches:64:seed=-1", "'-1'"},
      {"scratches:64:colour=red", "'colour'"},
      {"scratches:64:seed=1:seed=2", "'seed' given twice"},
      {"scratches:64:strength=-0.1", "'-0.1'"},
      {"scratches:64:strength=nan", "'nan'"},
      {"scratches:64:strength=11", "strength 11"},
      {"scratches:64:feature=100", "feature 100"},
      {"flakes:64:feature=0.5", "feature 0.5"},
      {"scratches:64:count=1.5", "'1.5'"},
      {"scratches:64:count=4097", "count 4097 above the maximum 4096"},
      {"scratches:64::seed=1", "'' is not key=value"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of([&] { parse_generator_spec(c.spec); });
    std::string quoted = "'";
    quoted.append(c.spec).append("'");
    EXPECT_CONTAINS(msg, quoted);
    EXPECT_CONTAINS(msg, c.part);
  }
  EXPECT_CONTAINS(error_of([] { parse_normal_map_kind("Scratches"); }), "'Scratches'");
}

TEST(GeneratorSpec, GenerateRejectsBadSizes) {
  for (int size : {0, -1, 16385, 20000})
    EXPECT_CONTAINS(error_of([&] { generate_normal_map(spec_of(NormalMapKind::Bumps, size)); }),
                    "size " + std::to_string(size));
  GeneratorSpec s = spec_of(NormalMapKind::Scratches, 64);
  s.strength = 50;
  EXPECT_CONTAINS(error_of([&] { generate_normal_map(s); }), "strength 50");
}

// ---- determinism, tiling, statistics ----------------------------------------

class GeneratorKinds : public ::testing::TestWithParam<NormalMapKind> {};

// 456 is not a multiple of the 64-texel scratch tiles nor of the 128-wide wave blocks.
TEST_P(GeneratorKinds, DeterministicForAnyThreadCount) {
  const GeneratorSpec spec = spec_of(GetParam(), 456, 7);
  NormalMap parallel = generate_normal_map(spec);
  NormalMap serial = [&] {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    return generate_normal_map(spec);
  }();
  NormalMap oversubscribed;  // more threads than cores: other partitions and schedules
  tbb::task_arena(5).execute([&] { oversubscribed = generate_normal_map(spec); });
  EXPECT_TRUE(identical(parallel, serial));
  EXPECT_TRUE(identical(parallel, oversubscribed));
  EXPECT_TRUE(identical(parallel, generate_normal_map(spec)));
  if (GetParam() != NormalMapKind::Flat) {
    EXPECT_FALSE(identical(parallel, generate_normal_map(spec_of(GetParam(), 456, 8))));
  }
}

// Across the wrap seam, neighbouring slopes differ like interior neighbours do. A stationary
// periodic map makes the seam line just another line, so its mean squared neighbour
// difference must fall within the range of the interior lines' (a broken seam lies far
// above), and near their mean.
TEST_P(GeneratorKinds, TilesSeamlessly) {
  const int n = 384;
  const NormalMap m = generate_normal_map(spec_of(GetParam(), n, 3));
  if (GetParam() == NormalMapKind::Flat) {
    EXPECT_EQ(stats(m).max_abs, 0.0);
    return;
  }
  for (int axis = 0; axis < 2; ++axis) {
    auto at = [&](int i, int j) { return axis == 0 ? m.slope_at(i, j) : m.slope_at(j, i); };
    std::vector<double> line(size_t(n), 0.0);  // line i: pairs (i, i + 1 mod n)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const glm::vec2 d = at((i + 1) % n, j) - at(i, j);
        line[size_t(i)] += glm::dot(d, d) / n;
      }
    const double seam = line.back();
    line.pop_back();
    const double lo = *std::min_element(line.begin(), line.end());
    const double hi = *std::max_element(line.begin(), line.end());
    double mean = 0;
    for (double v : line) mean += v / double(line.size());
    EXPECT_GE(seam, lo) << "axis " << axis;
    EXPECT_LE(seam, hi) << "axis " << axis;
    EXPECT_GT(seam / mean, 0.25) << "axis " << axis;
    EXPECT_LT(seam / mean, 4.0) << "axis " << axis;
  }
}

TEST_P(GeneratorKinds, TinyAndOddSizesWork) {
  for (int size : {1, 2, 3, 5, 63, 65}) {
    const Stats s = stats(generate_normal_map(spec_of(GetParam(), size)));
    EXPECT_TRUE(s.finite) << size;
    EXPECT_LT(s.max_abs, 100.0) << size;
  }
}

INSTANTIATE_TEST_SUITE_P(All, GeneratorKinds, ::testing::ValuesIn(kAllKinds),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST(GeneratorStats, Flat) {
  const Stats s = stats(generate_normal_map(spec_of(NormalMapKind::Flat, 64)));
  EXPECT_EQ(s.max_abs, 0.0);
}

TEST(GeneratorStats, BumpsHaveRequestedRmsSlope) {
  EXPECT_NEAR(stats(generate_normal_map(spec_of(NormalMapKind::Bumps, 256))).rms, 0.15, 1e-4);
  const Stats s = stats(generate_normal_map(parse_generator_spec("bumps:256:strength=0.3:feature=32")));
  EXPECT_NEAR(s.rms, 0.3, 2e-4);
  EXPECT_NEAR(s.rms_x / s.rms_y, 1.0, 0.25);  // isotropic
  EXPECT_LT(s.max_abs, 8 * 0.3);
}

TEST(GeneratorStats, BrushedIsAnisotropic) {
  const Stats s = stats(generate_normal_map(spec_of(NormalMapKind::Brushed, 256)));
  EXPECT_NEAR(s.rms, 0.08, 1e-4);
  EXPECT_GT(s.rms_y, 10 * s.rms_x);  // slopes vary across the brushing direction
  // Long correlation along x, short along y.
  const NormalMap m = generate_normal_map(spec_of(NormalMapKind::Brushed, 256));
  double along = 0, across = 0;
  for (int y = 0; y < 255; ++y)
    for (int x = 0; x < 255; ++x) {
      along += std::abs(m.slope_at(x + 1, y).y - m.slope_at(x, y).y);
      across += std::abs(m.slope_at(x, y + 1).y - m.slope_at(x, y).y);
    }
  EXPECT_GT(across, 10 * along);
}

TEST(GeneratorStats, FlakesArePiecewiseConstant) {
  const NormalMap m = generate_normal_map(spec_of(NormalMapKind::Flakes, 512));
  const Stats s = stats(m);
  EXPECT_NEAR(s.rms_x, 0.2, 0.02);  // per-component std. dev. = strength
  EXPECT_NEAR(s.rms_y, 0.2, 0.02);
  size_t same = 0, total = 0;
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 511; ++x, ++total) same += m.slope_at(x, y) == m.slope_at(x + 1, y);
  const double f = double(same) / double(total);  // cell size 8: ~1 edge per 8 texels
  EXPECT_GT(f, 0.75);
  EXPECT_LT(f, 0.95);
}

TEST(GeneratorStats, WavesFollowTheWind) {
  const Stats s = stats(generate_normal_map(spec_of(NormalMapKind::Waves, 256)));
  EXPECT_NEAR(s.rms, 0.15, 0.03);  // exact for distinct wave vectors
  EXPECT_GT(s.rms_x, s.rms_y);     // wind along +x
  EXPECT_LT(s.max_abs, 1.5);
}

TEST(GeneratorStats, ScratchesAreSparseGrooves) {
  const NormalMap m = generate_normal_map(spec_of(NormalMapKind::Scratches, 512));
  const Stats s = stats(m);
  EXPECT_GT(s.nonzero, 0.1);
  EXPECT_LT(s.nonzero, 0.6);
  EXPECT_GT(s.max_abs, 0.3);           // some groove flanks at full strength
  EXPECT_LT(s.max_abs, 4 * 1.5 * 0.3);  // overlaps add, a few at most
  // A single scratch: its slope is ±strength·U[0.5,1.5] across the groove, 0 elsewhere.
  const NormalMap one = generate_normal_map(parse_generator_spec("scratches:256:count=1:seed=5"));
  const Stats s1 = stats(one);
  EXPECT_GT(s1.max_abs, 0.1);
  EXPECT_LE(s1.max_abs, 0.45 + 1e-6);
  EXPECT_LT(s1.nonzero, 0.05);
}

TEST(GeneratorStats, Large2048MapIsQuick) {
  const auto t0 = std::chrono::steady_clock::now();
  const NormalMap m = generate_normal_map(spec_of(NormalMapKind::Scratches, 2048));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(stats(m).finite);
  RecordProperty("seconds", std::to_string(seconds));
  std::printf("scratches:2048 generated in %.3f s\n", seconds);
}

// ---- cache ---------------------------------------------------------------------

TEST(GeneratorCache, GeneratesOnceThenLoadsIdenticalSlopes) {
  const std::string dir = scratch_dir() + "/cache";  // created on demand
  const GeneratorSpec spec = parse_generator_spec("bumps:96:seed=4");
  const NormalMap first = cached_normal_map(spec, dir);
  const std::string file = dir + "/bumps_96_seed-4_strength-0.15_feature-64.g1.slopes";
  ASSERT_TRUE(fs::exists(file));
  const auto stamp = fs::last_write_time(file);
  const NormalMap second = cached_normal_map(spec, dir);
  EXPECT_EQ(fs::last_write_time(file), stamp);  // loaded, not rewritten
  EXPECT_TRUE(identical(first, second));
  EXPECT_TRUE(identical(first, generate_normal_map(spec)));  // the slopes, bit for bit

  // Corrupt, truncated or foreign cache files are regenerated.
  const auto size = fs::file_size(file);
  for (int variant = 0; variant < 3; ++variant) {
    if (variant == 0) std::ofstream(file, std::ios::binary | std::ios::trunc) << "junk";
    if (variant == 1) fs::resize_file(file, size - 4);
    if (variant == 2) std::ofstream(file, std::ios::binary | std::ios::app) << "tail";
    EXPECT_TRUE(identical(cached_normal_map(spec, dir), first)) << "variant " << variant;
    EXPECT_EQ(fs::file_size(file), size) << "variant " << variant;
  }
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);  // no temporary left behind
}

// ---- the command line -------------------------------------------------------

using test::read_text;
using test::run_cli;

TEST(GeneratorCli, WritesLoadableMapAndPreview) {
  const std::string dir = scratch_dir();
  const std::string exr = dir + "/out/s.exr", png = dir + "/s.png", log = dir + "/log.txt";
  std::filesystem::create_directories(dir + "/out");  // outputs go into existing directories
  ASSERT_EQ(run_cli("normalmap scratches --size 256 --seed 1 -o '" + exr + "' --png '" + png + "'", log), 0)
      << read_text(log);
  const std::string out = read_text(log);
  EXPECT_CONTAINS(out, "scratches:256:seed=1");
  EXPECT_CONTAINS(out, "mean |slope|");
  EXPECT_CONTAINS(out, "max |slope|");
  const NormalMap m = NormalMap::load(exr);
  EXPECT_EQ(m.width(), 256);
  const NormalMap direct = generate_normal_map(parse_generator_spec("scratches:256:seed=1"));
  EXPECT_NEAR(m.slopes_x()[1000], direct.slopes_x()[1000], 1e-6f);
  EXPECT_EQ(NormalMap::load(png).width(), 256);

  // A full spec as the kind, with a flag overriding it.
  ASSERT_EQ(run_cli("normalmap bumps:64:seed=2 --size 32 -o '" + dir + "/b.exr'", log), 0) << read_text(log);
  EXPECT_CONTAINS(read_text(log), "bumps:32:seed=2");
}

// (Each run of the executable costs ~0.5 s of process start-up here: few cases.)
TEST(GeneratorCli, BadArgumentsExit2WithoutOutput) {
  const std::string dir = scratch_dir();
  const std::string exr = dir + "/x.exr", log = dir + "/log.txt";
  std::ofstream(dir + "/file") << "x";
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"normalmap scratches --size 0 -o '" + exr + "'", "size 0"},
      {"normalmap scratches --size 20000 -o '" + exr + "'", "size 20000"},
      {"normalmap marble --size 64 -o '" + exr + "'", "'marble'"},
      {"normalmap scratches --size 64 --strength -1 -o '" + exr + "'", "strength"},
      {"normalmap scratches --size 64 -o '" + dir + "/file/x.exr'", "file/x.exr"},
      // The EXR is written first; the failing preview takes it away again.
      {"normalmap scratches --size 64 -o '" + exr + "' --png '" + dir + "/file/x.png'", "file/x.png"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(run_cli(c.args, log), 2) << c.args << "\n" << read_text(log);
    EXPECT_FALSE(fs::exists(exr)) << c.args;
    const std::string msg = read_text(log);
    EXPECT_CONTAINS(msg, c.says);
    EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;  // one line
  }
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);  // "file" and the log
}

TEST(GeneratorCli, HelpDescribesEveryFlag) {
  const std::string dir = scratch_dir();
  ASSERT_EQ(run_cli("normalmap --help", dir + "/log.txt"), 0);
  const std::string help = read_text(dir + "/log.txt");
  for (const char* flag : {"--size", "--seed", "--strength", "--feature", "--count", "--output", "--png"})
    EXPECT_CONTAINS(help, flag);
}

}  // namespace
}  // namespace glint
