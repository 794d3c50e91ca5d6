#include "pcdist/random.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace pcdist {
namespace {

// The first outputs of the reference splitmix64.c (Vigna) seeded with 1234567.
TEST(SplitMix64, MatchesTheReferenceStream) {
  SplitMix64 rng(1234567);
  const std::uint64_t expected[] = {6457827717110365317ull, 3203168211198807973ull, 9817491932198370423ull,
                                    4593380528125082431ull, 16408922859458223821ull};
  for (const std::uint64_t e : expected) EXPECT_EQ(rng.next(), e);
  EXPECT_EQ(rng.state(), 1234567ull + 5 * SplitMix64::kGamma);
}

TEST(SplitMix64, HashIsTheFirstOutputAndMixIsTheOutputFunction) {
  static_assert(splitmix64(1234567) == 6457827717110365317ull);
  EXPECT_EQ(splitmix64_mix(1234567ull + SplitMix64::kGamma), 6457827717110365317ull);
  EXPECT_EQ(splitmix64_mix(0), 0u);  // a bijection that fixes 0
}

TEST(SplitMix64, UniformsUseTheTop53Bits) {
  SplitMix64 a(7), b(7), c(7);
  for (int k = 0; k < 1000; ++k) {
    const std::uint64_t top = c.next() >> 11;
    const double u = a.uniform(), v = b.uniform_positive();
    EXPECT_EQ(u, static_cast<double>(top) / 9007199254740992.0);
    EXPECT_EQ(v, static_cast<double>(top + 1) / 9007199254740992.0);
    EXPECT_TRUE(u >= 0.0 && u < 1.0);
    EXPECT_TRUE(v > 0.0 && v <= 1.0);
  }
}

}  // namespace
}  // namespace pcdist
