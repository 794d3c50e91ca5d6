#pragma once
/// @file message_of.hpp
/// The message of the exception a call throws, for tests of error texts.

#include <exception>
#include <optional>
#include <string>

namespace pcdist::testing {

/// what() of the E that `f` throws; nullopt when it throws none.
template <class E = std::exception, class F>
std::optional<std::string> thrown_message(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return std::nullopt;
}

/// what() of the E that `f` throws; "no error" when it throws none.
template <class E = std::exception, class F>
std::string message_of(F&& f) {
  return thrown_message<E>(f).value_or("no error");
}

}  // namespace pcdist::testing
