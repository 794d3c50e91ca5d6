#include "pcdist/metrics/directions.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace pcdist::metrics {
namespace {

TEST(RandomDirections, UnitNormDeterministicAndUniformOnTheSphere) {
  const Directions d = random_directions(20000, 42);
  for (Eigen::Index l = 0; l < d.rows(); ++l) ASSERT_NEAR(d.row(l).norm(), 1.0, 1e-12);
  EXPECT_EQ(d, random_directions(20000, 42));
  EXPECT_NE(d.row(0), random_directions(1, 43).row(0));
  // uniform on S^2: E[theta] = 0, E[theta theta^T] = I / 3; standard errors ~ 0.004 and ~ 0.002
  const Eigen::RowVector3d mean = d.colwise().mean();
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.02);
  const Eigen::Matrix3d second = d.transpose() * d / double(d.rows());
  EXPECT_LT((second - Eigen::Matrix3d::Identity() / 3.0).cwiseAbs().maxCoeff(), 0.015);
}

TEST(RandomDirections, RejectsNonPositiveCount) {
  EXPECT_THROW(random_directions(0, 1), std::invalid_argument);
  EXPECT_THROW(random_directions(-3, 1), std::invalid_argument);
}

TEST(DirectionStream, ChunksConcatenatedAreExactlyRandomDirections) {
  // chunk boundaries anywhere, including empty chunks, must not change the sequence
  const std::vector<std::vector<int>> patterns = {{1}, {128}, {127, 1, 1}, {128, 128, 44}, {7, 0, 300, 13}, {1, 1, 1, 1, 1}, {1024, 1, 1023}};
  for (std::uint64_t seed : {0ULL, 1ULL, 42ULL, 0xFFFFFFFFFFFFFFFFULL}) {
    for (const auto& pattern : patterns) {
      DirectionStream stream(seed);
      int total = 0;
      for (int c : pattern) total += c;
      const Directions all = random_directions(total, seed);
      int first = 0;
      for (int c : pattern) {
        Directions chunk;
        stream.next(chunk, c);
        ASSERT_EQ(chunk.rows(), c);
        ASSERT_EQ(chunk, all.middleRows(first, c)) << "seed " << seed << " chunk at " << first;
        first += c;
      }
    }
  }
}

TEST(RandomDirections, SameValuesAsBeforeTheyWereStreamed) {
  // Recorded from the implementation that generated all L at once (commit 9d1670c, -O3 -march=native).
  // Within 1e-15, not exactly: compilers contract the Box-Muller arithmetic differently under other flags.
  struct Golden {
    int count;
    std::uint64_t seed;
    int row;
    double value[3];
  };
  const Golden golden[] = {
      {1000, 7, 0, {0x1.e927168b6dc84p-1, 0x1.9e51e8badf48cp-4, -0x1.1c3175ea8bcaep-2}},
      {1000, 7, 1, {0x1.a929eeb42bbd8p-9, 0x1.d0f7489bf9857p-1, -0x1.acb5917e0f3b8p-2}},
      {1000, 7, 500, {0x1.25206a32374b8p-1, -0x1.15e0380bfa8dap-1, -0x1.3aa6e0591824p-1}},
      {1000, 7, 999, {-0x1.492c9be6290f2p-5, -0x1.fc40d1ae412c9p-1, 0x1.d26fb9178a2b7p-4}},
      {300, 0, 0, {-0x1.57ce460e7f4c5p-3, 0x1.3b89c164e56ccp-4, 0x1.f730c3383d0a2p-1}},
      {300, 0, 150, {0x1.c6cc32718ef27p-1, -0x1.bb341e003a0efp-2, -0x1.3ada30bdcfffcp-3}},
      {300, 0, 299, {0x1.6a8e2902f5dacp-4, 0x1.a13471d7835ep-2, 0x1.d1605a89cde76p-1}},
      {129, 0xFFFFFFFFFFFFFFFFULL, 64, {-0x1.7fd9426df3d76p-2, -0x1.6e0dcd299a0a7p-1, 0x1.2e2e6e959a16p-1}},
      {129, 0xFFFFFFFFFFFFFFFFULL, 128, {-0x1.0645fa676dc04p-2, 0x1.1333273dadc8p-1, 0x1.9b5aa93f9a811p-1}},
  };
  for (const auto& g : golden) {
    const Directions d = random_directions(g.count, g.seed);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(d(g.row, k), g.value[k], 1e-15) << g.count << " " << g.seed << " " << g.row;
  }
}

TEST(DirectionStream, RejectsNegativeCount) {
  DirectionStream stream(1);
  Directions out;
  EXPECT_THROW(stream.next(out, -1), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::metrics
