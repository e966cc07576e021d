#include "common/cli.h"

#include <gtest/gtest.h>

#include "common/errors.h"

namespace armloop::cli {
namespace {

int parse_args(std::vector<std::string> args) {
  CLI::App app{"test", "armloop-test"};
  std::string level = "info";
  int joint = 0;
  add_common_flags(app, "9.9.9", level);
  app.add_option("--joint", joint)->required();
  std::vector<char*> argv;
  std::string name = "armloop-test";
  argv.push_back(name.data());
  for (auto& a : args) argv.push_back(a.data());
  return parse(app, static_cast<int>(argv.size()), argv.data());
}

TEST(CliTest, GoesOnWhenTheFlagsAreGood) { EXPECT_EQ(parse_args({"--joint", "2"}), -1); }
TEST(CliTest, HelpAndVersionExitZero) {
  EXPECT_EQ(parse_args({"--help"}), kExitOk);
  EXPECT_EQ(parse_args({"--version"}), kExitOk);
}
TEST(CliTest, BadFlagsExitTwo) {
  EXPECT_EQ(parse_args({}), kExitUsage);
  EXPECT_EQ(parse_args({"--joint", "x"}), kExitUsage);
  EXPECT_EQ(parse_args({"--joint", "1", "--nope"}), kExitUsage);
  EXPECT_EQ(parse_args({"--joint", "1", "--log-level", "loud"}), kExitUsage);
}
TEST(CliTest, UnknownLogLevelIsAConfigError) {
  EXPECT_THROW(apply_log_level("loud"), ConfigError);
  EXPECT_NO_THROW(apply_log_level("warn"));
}

}  // namespace
}  // namespace armloop::cli
