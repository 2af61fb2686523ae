// UAV_REQUIRE_DATA=1 turns a data skip (UAV_DATA_OR_SKIP / UAV_DATA_SKIP) into a failure.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "support/test_support.hpp"

namespace uav {
namespace {

// Sets an environment variable for one scope and restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_)
      ::setenv(name_, old_.c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

void needs_missing_data() {
  UAV_DATA_OR_SKIP(d, "no_such_data_set");
}

TEST(DataRequired, MissingPathIsNamed) {
  ScopedEnv dir("UAV_DATA_DIR", UAV_SOURCE_DIR);
  std::string why;
  EXPECT_EQ(testkit::data_path("no_such_data_set", &why), "");
  EXPECT_NE(why.find("no_such_data_set not found"), std::string::npos) << why;
  EXPECT_EQ(testkit::data_path("tests", &why), std::string(UAV_SOURCE_DIR) + "/tests");
}

TEST(DataRequired, MissingDataDirIsNamed) {
  ScopedEnv dir("UAV_DATA_DIR", "/nonexistent/uav_data");
  std::string why;
  EXPECT_EQ(testkit::data_path("middlebury", &why), "");
  EXPECT_NE(why.find("no data directory"), std::string::npos) << why;
}

TEST(DataRequired, SkipBecomesFailureWhenRequired) {
  ScopedEnv dir("UAV_DATA_DIR", "/nonexistent/uav_data");
  ScopedEnv req("UAV_REQUIRE_DATA", "1");
  EXPECT_FATAL_FAILURE(needs_missing_data(), "data required (UAV_REQUIRE_DATA=1)");
}

}  // namespace
}  // namespace uav
