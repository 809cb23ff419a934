// The assertion of the bad-input tests: `call` must throw std::invalid_argument whose message
// contains `fragment` (a file:line, a key, a value, a reason).
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace mla::test {

template <class Call>
void expect_invalid_argument(Call&& call, const std::string& fragment) {
  try {
    call();
    ADD_FAILURE() << "accepted; expected an error with '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message: " << e.what() << "\nexpected: " << fragment;
  }
}

}  // namespace mla::test
