/// \file ErrorTestSupport.hpp
/// \brief The check of the bad-input tests: a call must throw grainlab::Error with a message
///        that names what was wrong.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "host/common/Error.hpp"

namespace grainlab {
namespace test {

/// \brief Expect f to throw grainlab::Error whose message contains `needle`.
inline void expect_error_containing(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no error, expected: " << needle;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace test
}  // namespace grainlab
