#pragma once
/// @file expect_error.h
/// EXPECT that a call throws std::runtime_error whose message contains given substrings.

#include <gtest/gtest.h>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace cosmic::test {

template <class F>
void expect_runtime_error(F&& f, std::initializer_list<std::string> substrings) {
  try {
    f();
    ADD_FAILURE() << "no exception thrown";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    for (const auto& s : substrings)
      EXPECT_NE(msg.find(s), std::string::npos) << "message '" << msg << "' lacks '" << s << "'";
  }
}

} // namespace cosmic::test
