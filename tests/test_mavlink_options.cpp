// --mavlink* CLI flags: parsing, validation, defaults and the sinks they make.
#include <gtest/gtest.h>

#include <filesystem>

#include "mavlink_options.hpp"
#include "support/cli_runner.hpp"
#include "uav/error.hpp"

namespace uav::cli {
namespace {

/// Parses `args` (after the program name) into fresh options; returns the CLI11 exit code.
int parse(std::vector<std::string> args, MavlinkOptions& o) {
  CLI::App app{"test"};
  add_mavlink_options(&app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes the vector in reverse order
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code();
  }
  return 0;
}

TEST(MavlinkOptions, DefaultsAreOffWithDocumentedValues) {
  MavlinkOptions o;
  ASSERT_EQ(parse({}, o), 0);
  EXPECT_FALSE(o.enabled());
  EXPECT_EQ(make_mavlink_output(o), nullptr);
  EXPECT_EQ(o.sysid, 1);
  EXPECT_EQ(o.compid, 196);
  EXPECT_EQ(o.params().height_band_m, 1.0);
  EXPECT_EQ(o.params().max_distance_m, 10.0);
}

TEST(MavlinkOptions, AllFlagsParseAndMakeTheSinks) {
  const std::string file = testkit::scratch_dir("mavlink_options") + "/frames.bin";
  MavlinkOptions o;
  ASSERT_EQ(parse({"--mavlink", "udp:127.0.0.1:14580", "--mavlink-file", file,
                   "--mavlink-height-band", "0.5", "--mavlink-max-distance", "20",
                   "--mavlink-sysid", "2", "--mavlink-compid", "197"},
                  o),
            0);
  EXPECT_TRUE(o.enabled());
  EXPECT_EQ(o.params().height_band_m, 0.5);
  EXPECT_EQ(o.params().max_distance_m, 20.0);
  auto out = make_mavlink_output(o);
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->link().sysid(), 2);
  EXPECT_EQ(out->link().compid(), 197);
  ASSERT_EQ(out->sinks().size(), 2u);
  EXPECT_EQ(out->sinks()[0]->describe(), "udp:127.0.0.1:14580");
  EXPECT_EQ(out->sinks()[1]->describe(), file);
  out->publish(ObstacleDistance{}, 0.0);
  EXPECT_EQ(std::filesystem::file_size(file), (10u + 9 + 2) + (10u + 167 + 2));
}

TEST(MavlinkOptions, BadValuesAreParseErrors) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--mavlink", "tcp:1.2.3.4:5"},
                                             {"--mavlink", "udp:host"},
                                             {"--mavlink-sysid", "0"},
                                             {"--mavlink-compid", "256"},
                                             {"--mavlink-height-band", "-1"},
                                             {"--mavlink-max-distance", "1000"}}) {
    MavlinkOptions o;
    EXPECT_NE(parse(args, o), 0) << args[0] << " " << args[1];
  }
}

}  // namespace
}  // namespace uav::cli
