#pragma once
/// @file test_point_file_support.hpp
/// Helpers for the point-file tests: a per-test temporary folder, writing raw bytes, error capture.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "pcdist/lidar/point_file.hpp"
#include "support/message_of.hpp"

namespace pcdist::testing {

/// A fresh folder under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string leaf = std::string("pcdist_pf_") + (info ? info->test_suite_name() : "x") + "_" +
                       (info ? info->name() : "y") + "_" + std::to_string(reinterpret_cast<std::uintptr_t>(this));
    for (char& c : leaf)
      if (c == '/') c = '_';
    path_ = std::filesystem::temp_directory_path() / leaf;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::filesystem::path operator/(std::string_view name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline void write_bytes(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <typename T>
void append(std::string& out, T value) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));  // tests run on little-endian hosts
  out.append(b, sizeof(T));
}

/// The message of the exception `f` throws (of type E); fails the test if it throws none.
template <typename E = std::runtime_error, typename F>
std::string error_of(F&& f) {
  std::optional<std::string> message = thrown_message<E>(f);
  if (!message) ADD_FAILURE() << "expected an exception";
  return message.value_or("");
}

/// Expects every substring in `parts` to occur in `message`.
inline void expect_contains(const std::string& message, std::initializer_list<std::string_view> parts) {
  for (const auto part : parts) {
    EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
  }
}

}  // namespace pcdist::testing
