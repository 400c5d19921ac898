// The shared small helpers of core/: wrap_mod (math.h), parse_exact (parse_number.h) and
// the message/file-name helpers (text.h).
#include <glint/core/inline_optional.h>
#include <glint/core/math.h>
#include "core/parse_number.h"
#include "core/text.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace glint {
namespace {

TEST(WrapMod, PositiveForEitherSign) {
  for (int n : {1, 3, 7, 64})
    for (int i = -200; i <= 200; ++i) {
      const int r = wrap_mod(i, n);
      EXPECT_GE(r, 0);
      EXPECT_LT(r, n);
      EXPECT_EQ((i - r) % n, 0);
      // The forms it replaced: ((i % n) + n) % n and "r = i % n; r < 0 ? r + n : r".
      EXPECT_EQ(r, ((i % n) + n) % n);
      EXPECT_EQ(int64_t(r), wrap_mod<int64_t>(i, n));
    }
  EXPECT_EQ(wrap_mod<int64_t>(-(int64_t(1) << 40) - 1, 10), 3);  // -1099511627777
  EXPECT_EQ(wrap_mod(std::numeric_limits<int>::min(), 2), 0);
}

TEST(ParseExact, WholeTextOnly) {
  EXPECT_EQ(parse_exact<int>("42"), 42);
  EXPECT_EQ(parse_exact<int>("-7"), -7);
  EXPECT_EQ(parse_exact<double>("2.5e3"), 2500.0);
  EXPECT_FALSE(parse_exact<int>(""));
  EXPECT_FALSE(parse_exact<int>(" 1"));
  EXPECT_FALSE(parse_exact<int>("1 "));
  EXPECT_FALSE(parse_exact<int>("+1"));
  EXPECT_FALSE(parse_exact<int>("1x"));
  EXPECT_FALSE(parse_exact<int>("99999999999"));  // out of range
  EXPECT_FALSE(parse_exact<uint64_t>("-1"));
  EXPECT_TRUE(parse_exact<double>("inf"));  // callers that need finite values check
}

TEST(TextHelpers, QuotedFileLineExtension) {
  EXPECT_EQ(quoted("a b"), "'a b'");
  EXPECT_EQ(file_line("s.xml", 12), "s.xml:12");
  EXPECT_EQ(lower_extension("dir.d/Image.EXR"), ".exr");
  EXPECT_EQ(lower_extension("noext"), "");
}

// InlineOptional: std::optional's behaviour for the subset the renderer uses.
TEST(InlineOptional, BehavesAsAnOptional) {
  struct Big {
    int a[64];
    int tag;
  };
  InlineOptional<Big> o;
  EXPECT_FALSE(o.has_value());
  EXPECT_FALSE(bool(o));
  Big b{};
  b.tag = 7;
  EXPECT_EQ(o.emplace(b).tag, 7);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tag, 7);
  const InlineOptional<Big> copy = o;
  EXPECT_EQ((*copy).tag, 7);
  o.reset();
  EXPECT_FALSE(o.has_value());
  InlineOptional<Big> assigned;
  assigned = copy;
  EXPECT_EQ(assigned->tag, 7);
  assigned = o;
  EXPECT_FALSE(assigned.has_value());
}

}  // namespace
}  // namespace glint
