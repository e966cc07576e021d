#include "common/cli.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mman.h>

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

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
// An app with subcommands, as armloop's: what parse() says of `armloop bogus`.
std::optional<std::string> unknown_of(std::vector<std::string> args) {
  CLI::App app{"test", "armloop"};
  std::string level = "warn";
  add_common_flags(app, "9.9.9", level);
  app.require_subcommand(1);
  app.add_subcommand("run", "");
  app.add_subcommand("compare", "");
  std::vector<char*> argv;
  std::string name = "armloop";
  argv.push_back(name.data());
  for (auto& a : args) argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
    return unknown_command(app);
  }
  return std::string("parsed");
}

TEST(CliTest, AnUnknownCommandIsNamedWithTheCommandsThereAre) {
  EXPECT_EQ(unknown_of({"bogus"}), "unknown command 'bogus' (commands: run, compare)");
  EXPECT_EQ(unknown_of({"--log-level", "info", "bogus"}),
            "unknown command 'bogus' (commands: run, compare)");
  // No word at all, or a bad flag: CLI11's own message stands.
  EXPECT_EQ(unknown_of({}), std::nullopt);
  EXPECT_EQ(unknown_of({"--nope"}), std::nullopt);
  EXPECT_EQ(unknown_of({"run"}), "parsed");
}

TEST(CliTest, TimeoutFlagsSetTheDurationInTheirUnitAndShowTheDefault) {
  std::chrono::milliseconds ready{30000}, soft{100};
  CLI::App app{"test", "armloop-test"};
  add_timeout_s(app, "--ready-timeout-s", ready, "ready");
  add_timeout_ms(app, "--soft-timeout-ms", soft, "soft");
  EXPECT_NE(app.help().find("--ready-timeout-s INT:POSITIVE=30\n"), std::string::npos)
      << app.help();
  EXPECT_NE(app.help().find("--soft-timeout-ms INT:POSITIVE=100\n"), std::string::npos);
  // CLI11 takes a vector of arguments last first.
  app.parse(std::vector<std::string>{"3", "--ready-timeout-s", "7", "--soft-timeout-ms"});
  EXPECT_EQ(ready, std::chrono::milliseconds(3000));
  EXPECT_EQ(soft, std::chrono::milliseconds(7));
  CLI::App zero{"test", "armloop-test"};
  add_timeout_s(zero, "--ready-timeout-s", ready, "ready");
  EXPECT_THROW(zero.parse(std::vector<std::string>{"0", "--ready-timeout-s"}), CLI::ParseError);
}

// --seed -1 once ran as 2^64 - 1 (strtoull's reading): only decimal digits within uint64 pass.
TEST(CliTest, ASeedIsAnUnsignedDecimalWithin64Bits) {
  const auto parse_seed = [](const std::string& value) -> std::optional<std::uint64_t> {
    CLI::App app{"test", "armloop-test"};
    std::optional<std::uint64_t> seed;
    add_seed_flag(app, seed, "seed");
    app.parse(std::vector<std::string>{value, "--seed"});
    return seed;
  };
  EXPECT_EQ(parse_seed("0"), 0u);
  EXPECT_EQ(parse_seed("42"), 42u);
  EXPECT_EQ(parse_seed("18446744073709551615"), 18446744073709551615u);
  for (const char* bad :
       {"-1", "18446744073709551616", "99999999999999999999", "1e3", "0x10", "+1", " 1", ""}) {
    EXPECT_THROW(parse_seed(bad), CLI::ValidationError) << "'" << bad << "'";
  }
}

TEST(CliTest, UnknownLogLevelIsAConfigError) {
  EXPECT_THROW(apply_log_level("loud"), ConfigError);
  EXPECT_NO_THROW(apply_log_level("warn"));
}

TEST(CliTest, RealtimeIsOffUnlessAsked) {
  apply_realtime(RealtimeOptions{});
  EXPECT_NE(sched_getscheduler(0), SCHED_FIFO);
}

// Root (CI, this bench) gets SCHED_FIFO; anyone else a runtime_error that names the flag.
TEST(CliTest, RealtimeAppliesSchedFifoOrSaysWhyNot) {
  RealtimeOptions rt;
  rt.enabled = true;
  rt.priority = 10;
  try {
    apply_realtime(rt);
    EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);
    sched_param sp{};
    EXPECT_EQ(sched_getparam(0, &sp), 0);
    EXPECT_EQ(sp.sched_priority, 10);
    sp.sched_priority = 0;  // back to normal for the rest of this test binary
    sched_setscheduler(0, SCHED_OTHER, &sp);
    munlockall();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--realtime"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armloop::cli
