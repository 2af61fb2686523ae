// The vendored JSON Schemas (contracts/) against ../shared/contracts, and contract_valid's
// refusal to pass when it cannot check.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "support/cli_runner.hpp"

namespace uav {
namespace {

namespace fs = std::filesystem;

std::string file_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::set<std::string> file_names(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) names.insert(e.path().filename().string());
  return names;
}

std::string write_file(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Contracts, VendoredSchemasEqualSharedContracts) {
  const fs::path shared = fs::path(UAV_SOURCE_DIR) / ".." / "shared" / "contracts";
  if (!fs::is_directory(shared))
    GTEST_SKIP() << "no " << shared.string() << " to compare contracts/ with (fresh clone)";
  const fs::path ours = testkit::contracts_dir();
  const auto names = file_names(shared);
  ASSERT_FALSE(names.empty()) << shared.string() << " is empty";
  EXPECT_EQ(file_names(ours), names)
      << "contracts/ and " << shared.string() << " hold different files";
  for (const auto& n : names)
    EXPECT_EQ(file_bytes(ours / n), file_bytes(shared / n))
        << "contracts/" << n << " differs from " << (shared / n).string();
}

TEST(Contracts, ValidatorAcceptsValidAndRejectsInvalidDocuments) {
  const std::string dir = testkit::scratch_dir("contracts_validator");
  ASSERT_TRUE(fs::exists(testkit::contracts_dir() + "/path.schema.json"));
  const std::string good =
      write_file(dir, "good.json", R"({"found": true, "waypoints": [[0, 0, 0], [1, 2, 3]]})");
  std::string report;
  EXPECT_TRUE(testkit::contract_valid(good, "path.schema.json", report)) << report;
  // Missing "found", and a waypoint of two numbers: invalid.
  const std::string bad = write_file(dir, "bad.json", R"({"waypoints": [[0, 0]]})");
  EXPECT_FALSE(testkit::contract_valid(bad, "path.schema.json", report));
  EXPECT_NE(report.find("does not satisfy"), std::string::npos) << report;
}

TEST(Contracts, MissingSchemaOrDocumentFails) {
  const std::string dir = testkit::scratch_dir("contracts_missing");
  const std::string doc = write_file(dir, "doc.json", "{}");
  std::string report;
  EXPECT_FALSE(testkit::contract_valid(doc, "no-such.schema.json", report));
  EXPECT_NE(report.find("no-such.schema.json not found"), std::string::npos) << report;
  EXPECT_FALSE(testkit::contract_valid(dir + "/absent.json", "path.schema.json", report));
  EXPECT_NE(report.find("absent.json not found"), std::string::npos) << report;
}

TEST(Contracts, ValidatorThatCannotRunFails) {
  const std::string dir = testkit::scratch_dir("contracts_no_python");
  const std::string doc = write_file(dir, "doc.json", "{}");
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", dir.c_str(), 1);  // no python3 there
  std::string report;
  const bool ok = testkit::contract_valid(doc, "path.schema.json", report);
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_FALSE(ok);
  EXPECT_NE(report.find("validator not runnable"), std::string::npos) << report;
}

}  // namespace
}  // namespace uav
