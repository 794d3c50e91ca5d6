#pragma once
/// @file message_of.hpp
/// The message of the exception a call throws, for tests of error texts.

#include <exception>
#include <string>

namespace pcdist::testing {

/// what() of the E that `f` throws; "no error" when it throws none.
template <class E = std::exception, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace pcdist::testing
