// Named splits (data/splits.json, pcdist/evaluate/splits.hpp). Oracle: the splits the studies promise,
// written out by hand, and scratch folders and files made here.

#include "pcdist/evaluate/splits.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <string>
#include <vector>

#include "support/kitti.hpp"
#include "support/message_of.hpp"
#include "support/run_cli.hpp"

namespace pcdist::evaluate {
namespace {

namespace fs = std::filesystem;
using pcdist::testing::message_of;
using pcdist::testing::ScratchDir;

TEST(Splits, TheCommittedFileHoldsTheStudiesSplits) {
  const DataSplits s = read_splits(default_splits_path());
  EXPECT_EQ(s.kitti.at("train"), (std::vector<std::string>{"000000", "000001", "000002", "000003", "000004"}));
  EXPECT_EQ(s.kitti.at("validation"), (std::vector<std::string>{"000005"}));
  EXPECT_EQ(s.kitti.at("test"), (std::vector<std::string>{"000006", "000007"}));
  EXPECT_GE(simulated_split_seeds(s, "hdl64", "test").size(), 60u);
  EXPECT_GE(simulated_split_seeds(s, "waymo64", "test").size(), 20u);
  EXPECT_GE(simulated_split_seeds(s, "hdl32", "test").size(), 20u);
  EXPECT_FALSE(simulated_split_seeds(s, "hdl64", "train").empty());
  EXPECT_FALSE(simulated_split_seeds(s, "hdl64", "validation").empty());
  // the unseen sensors are for testing only
  EXPECT_TRUE(simulated_split_seeds(s, "waymo64", "train").empty());
  EXPECT_TRUE(simulated_split_seeds(s, "hdl32", "validation").empty());
  EXPECT_EQ(split_of_kitti_scan(s, "000005"), "validation");
  EXPECT_EQ(split_of_kitti_scan(s, "000006"), "test");
}

TEST(Splits, AFileAddedToTheFolderMovesNoScanBetweenSplits) {
  ScratchDir dir("pcdist_splits");
  const fs::path kitti = dir.file("kitti");
  fs::create_directories(kitti);
  const DataSplits s = read_splits(default_splits_path());
  auto files_of = [&](const char* split) { return kitti_split_files(s, kitti, split); };
  for (int i = 0; i <= 7; ++i) std::ofstream(kitti / fmt::format("{:06d}.bin", i)) << "";
  const auto train = files_of("train"), validation = files_of("validation"), test = files_of("test");
  ASSERT_EQ(train.size(), 5u);
  EXPECT_EQ(validation, (std::vector<fs::path>{kitti / "000005.bin"}));
  EXPECT_EQ(test, (std::vector<fs::path>{kitti / "000006.bin", kitti / "000007.bin"}));
  // a new scan, sorting first and last, joins no split and moves none
  for (const char* extra : {"000008.bin", "0.bin", "zzz.bin"}) std::ofstream(kitti / extra) << "";
  EXPECT_EQ(files_of("train"), train);
  EXPECT_EQ(files_of("validation"), validation);
  EXPECT_EQ(files_of("test"), test);
  EXPECT_EQ(split_of_kitti_scan(s, "000008"), "");
  // a listed scan that is missing is an error naming it
  fs::remove(kitti / "000006.bin");
  EXPECT_NE(message_of([&] { (void)files_of("test"); }).find("split 'test' lists 000006, which is not there"),
            std::string::npos);
}

// The content hash is 64-bit FNV-1a of the file's bytes (the value for "{}" from an independent
// implementation checked against the published vectors of "", "a" and "foobar"); a changed byte changes it.
TEST(Splits, ContentHashIsOfTheBytes) {
  ScratchDir dir("pcdist_splits_hash");
  const std::string path = dir.file("splits.json");
  std::ofstream(path) << "{}";
  EXPECT_EQ(read_splits(path).content_hash, "fnv1a64:08f44b07b5901a25");
  std::ofstream(path) << "{ }";
  EXPECT_NE(read_splits(path).content_hash, "fnv1a64:08f44b07b5901a25");
}

TEST(Splits, BadFilesSayWhatIsWrong) {
  ScratchDir dir("pcdist_splits");
  auto with = [&](const std::string& text) {
    const std::string path = dir.file("splits.json");
    std::ofstream(path) << text;
    return message_of([&] { (void)read_splits(path); });
  };
  EXPECT_NE(with(R"({"kitti": {"train": ["a", "b"], "test": ["b"]}})").find("KITTI scan b is in two splits (test and train)"),
            std::string::npos)
      << with(R"({"kitti": {"train": ["a", "b"], "test": ["b"]}})");
  EXPECT_NE(with(R"({"simulated": {"hdl64": {"train": {"first_seed": 1, "count": 5}, "test": {"first_seed": 5, "count": 2}}}})")
                .find("hdl64 street seed 5 is in two splits"),
            std::string::npos);
  EXPECT_NE(with(R"({"kitti": {"val": ["a"]}})").find("unknown split 'val'"), std::string::npos);
  EXPECT_NE(with(R"({"simulated": {"hdl64": {"test": {"first_seed": 1, "count": 0}}}})").find("count must be >= 1"),
            std::string::npos);
  EXPECT_NE(with("{ not json").find("splits.json: not JSON"), std::string::npos);
  EXPECT_NE(with(R"({"simulated": {"hdl64": {"test": {"count": 2}}}})").find("malformed splits"), std::string::npos);
  EXPECT_NE(message_of([&] { (void)read_splits(dir.file("absent.json")); }).find("absent.json: cannot open"),
            std::string::npos);
}

TEST(Splits, EveryListedKittiScanIsInTheSharedFolder) {
  PCDIST_REQUIRE_KITTI("000000.bin", "000005.bin", "000007.bin");
  const DataSplits s = read_splits(default_splits_path());
  std::size_t files = 0;
  for (const auto& split : split_names()) files += kitti_split_files(s, pcdist::testing::kitti_dir(), split).size();
  EXPECT_EQ(files, 8u);
}

}  // namespace
}  // namespace pcdist::evaluate
