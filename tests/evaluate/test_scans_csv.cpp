// scans_csv: the per-scan CSV of a data set (dataset_report.hpp).
#include <gtest/gtest.h>

#include "pcdist/evaluate/dataset_report.hpp"

namespace pcdist::evaluate {
namespace {

using nlohmann::json;

TEST(ScansCsv, ColumnsAreTheNumbersTheMeanAveragesInKeyOrder) {
  // arrays, strings and objects of strings are no columns; a null is an empty field; a number only the second
  // scan has is a column (as in the mean); keys in JSON order, named by their pointer
  const std::vector<json> scans{
      {{"name", "a"}, {"hd", 0.5}, {"cd", 1.0 / 3.0}, {"fscore", {{"0.1", {{"f", 0.25}}}}}, {"dropped", nullptr},
       {"per_ring", {1, 2}}, {"files", {{"truth", "a.ply"}}}, {"points", 12}},
      {{"name", "b,c \"q\""}, {"hd", 1e-7}, {"cd", 2.0}, {"fscore", {{"0.1", {{"f", 1.0}}}}}, {"dropped", 0.75},
       {"per_ring", {3}}, {"files", {{"truth", "b.ply"}}}, {"points", 7}}};
  EXPECT_EQ(scans_csv(scans),
            "scan,cd,dropped,fscore/0.1/f,hd,points\n"
            "a,0.3333333333333333,,0.25,0.5,12\n"
            "\"b,c \"\"q\"\"\",2,0.75,1,1e-07,7\n");
  EXPECT_EQ(std::stod("0.3333333333333333"), 1.0 / 3.0);  // the shortest form reads back exactly
}

TEST(ScansCsv, NoScansIsTheHeaderAlone) { EXPECT_EQ(scans_csv({}), "scan\n"); }

}  // namespace
}  // namespace pcdist::evaluate
