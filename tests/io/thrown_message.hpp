#pragma once
// Catch2 2.13's Matchers::Message compares whole messages; the io tests assert on substrings of
// the message of an exception of a given type, which this helper makes one expression.
#include <catch2/catch.hpp>
#include <string>

namespace stlio::io::test {

// Runs f and returns what() of the Exception it throws. Fails the test when f returns normally;
// an exception of another type propagates and Catch reports it.
template <class Exception, class F>
std::string thrownMessage(F&& f) {
  try {
    f();
  } catch (const Exception& e) {
    return e.what();
  }
  FAIL("expected an exception, none was thrown");
  return {};
}

}  // namespace stlio::io::test
