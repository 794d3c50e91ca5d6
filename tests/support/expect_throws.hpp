#pragma once
/// @file expect_throws.hpp
/// Expects a std::invalid_argument whose message names the function and the reason.

#include <functional>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace pcdist::testing {

/// f() must throw std::invalid_argument mentioning both `function` (e.g. "pcdist::metrics::emd_exact") and `reason`.
inline void expect_invalid_argument(const std::function<void()>& f, const std::string& function, const std::string& reason) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one from " << function << " mentioning " << reason;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(function), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
  }
}

}  // namespace pcdist::testing
