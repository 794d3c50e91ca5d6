#include "pcdist/evaluate/precision_recall.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace pcdist::evaluate {
namespace {

TEST(PrecisionRecall, HandCountedCase) {
  // prediction distances 0.01, 0.09, 0.2, 0.5 m; truth distances 0.0, 0.1 (exactly tau: not within), 0.05
  const std::vector<double> p2t{0.01 * 0.01, 0.09 * 0.09, 0.2 * 0.2, 0.5 * 0.5};
  const std::vector<double> t2p{0.0, 0.1 * 0.1, 0.05 * 0.05};
  const auto r = precision_recall(p2t, t2p, 0.1);
  EXPECT_DOUBLE_EQ(r.precision, 0.5);
  EXPECT_DOUBLE_EQ(r.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.f, 2.0 * 0.5 * (2.0 / 3.0) / (0.5 + 2.0 / 3.0));
}

TEST(PrecisionRecall, SelectionRestrictsTheScoredPoints) {
  const std::vector<double> d{0.0, 1.0, 0.0, 1.0};
  const std::vector<char> first_two{1, 1, 0, 0}, zeros_only{1, 0, 1, 0}, none{0, 0, 0, 0};
  EXPECT_DOUBLE_EQ(*fraction_within(d, 0.5, &first_two), 0.5);
  EXPECT_DOUBLE_EQ(*fraction_within(d, 0.5, &zeros_only), 1.0);
  EXPECT_FALSE(fraction_within(d, 0.5, &none).has_value());
}

TEST(PrecisionRecall, NothingWithinGivesZeroF) {
  const auto r = precision_recall({4.0}, {4.0}, 1.0);
  EXPECT_EQ(r.precision, 0.0);
  EXPECT_EQ(r.f, 0.0);
}

TEST(PrecisionRecall, BadInputNamesTheFunction) {
  const std::vector<double> d{0.0};
  const std::vector<char> wrong{1, 1};
  EXPECT_THROW(fraction_within(d, 0.0), std::invalid_argument);
  EXPECT_THROW(fraction_within(d, std::nan("")), std::invalid_argument);
  EXPECT_THROW(fraction_within(d, 0.1, &wrong), std::invalid_argument);
  try {
    precision_recall({}, d, 0.1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("precision_recall"), std::string::npos);
  }
}

}  // namespace
}  // namespace pcdist::evaluate
