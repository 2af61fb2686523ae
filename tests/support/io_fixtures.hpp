// Helpers for file-format tests: writing small fixtures (good and bad input files) and
// checking that a call throws uav::Error with a given code and message parts.
#pragma once
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "uav/error.hpp"

namespace uav::testkit {

/// Writes `text` to `dir`/`name` and returns the path.
inline std::string write_text_file(const std::string& dir, const std::string& name,
                                   const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// Expects f() to throw uav::Error with `code` and every one of `parts` in its message.
template <typename F>
void expect_error(F&& f, ErrorCode code, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected an Error, none thrown";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    const std::string msg = e.what();
    for (const std::string& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' missing from: " << msg;
  }
}

}  // namespace uav::testkit
