// The parsed scenario keeps every field's place: errors name file:line, also once the source has
// been copied or moved (it is handed from the DDS channel to each service's resolver).
#include "run_contract/scenario_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include "common/errors.h"

namespace armloop::contract {
namespace {

using ::testing::HasSubstr;

std::string failure(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioSourceTest, SyntaxErrorsNameFileLineAndColumn) {
  EXPECT_THAT(failure([] { ScenarioSource::parse("name: \"t\"\nbogus: 1\n", "a/s.textproto"); }),
              HasSubstr("a/s.textproto:2:"));
  EXPECT_THAT(failure([] { ScenarioSource::parse("name: {\n", "s.textproto"); }),
              HasSubstr("s.textproto:"));
}

TEST(ScenarioSourceTest, ChecksNameTheLineOfTheFieldAfterTheSourceMoved) {
  std::vector<ScenarioSource> kept;
  kept.push_back(ScenarioSource::parse("name: \"t\"\n\nduration_s: -1\n", "dir/s.textproto"));
  kept.reserve(16);  // moves the element
  const ScenarioSource copy = kept.front();
  const auto& s = copy.proto();
  EXPECT_THAT(failure([&] {
                copy.check().check(s.duration_s() > 0, s, "duration_s", "duration_s", "bad");
              }),
              HasSubstr("dir/s.textproto:3: duration_s: bad"));
  // A field absent from the file: the top level's line, 1.
  EXPECT_EQ(failure([&] { copy.check().fail(s, "seed", -1, "seed", "x"); }),
            "dir/s.textproto:1: seed: x");
}

// A field the file leaves out is named at the line where its enclosing message opens; a message
// the file leaves out too, at that of the nearest one it has.
TEST(ScenarioSourceTest, AnAbsentFieldIsNamedAtTheLineOfItsEnclosingMessage) {
  const ScenarioSource src = ScenarioSource::parse(
      "name: \"t\"\n\nfaults {\n  fallback: \"hold\"\n  script {\n    joint: 1\n"
      "    kill_controller {}\n  }\n}\n",
      "s.textproto");
  const auto& f = src.proto().faults();
  EXPECT_EQ(failure([&] { src.check().fail(f, "hold_max_s", -1, "faults.hold_max_s", "x"); }),
            "s.textproto:3: faults.hold_max_s: x");
  EXPECT_EQ(failure([&] { src.check().fail(f.script(0), "t_s", -1, "faults.script[0].t_s", "x"); }),
            "s.textproto:5: faults.script[0].t_s: x");
  // kill_controller {} is in the file: its own line.
  EXPECT_EQ(failure([&] {
              src.check().fail(f.script(0).kill_controller(), "restart_after_s", -1,
                               "faults.script[0].kill_controller.restart_after_s", "x");
            }),
            "s.textproto:7: faults.script[0].kill_controller.restart_after_s: x");
  // `arm` is not in the file (a default instance): the top level's line.
  EXPECT_EQ(failure([&] { src.check().fail(src.proto().arm(), "dt", -1, "arm.dt", "x"); }),
            "s.textproto:1: arm.dt: x");
  // `faults.script[0].drop_commands` is not either: the nearest message the file has, script[0].
  EXPECT_EQ(failure([&] {
              src.check().fail(f.script(0).drop_commands(), "duration_s", -1,
                               "faults.script[0].drop_commands.duration_s", "x");
            }),
            "s.textproto:5: faults.script[0].drop_commands.duration_s: x");
}

TEST(ScenarioSourceTest, SeedOverrideAndEditApplyBeforeResolution) {
  const ScenarioSource src =
      ScenarioSource::parse("name: \"t\"\nseed: 4\n", "s.textproto", 9,
                            [](scenario::Scenario& s) { s.set_duration_s(2.5); });
  EXPECT_EQ(src.proto().seed(), 9u);
  EXPECT_DOUBLE_EQ(src.proto().duration_s(), 2.5);
  EXPECT_EQ(src.path(), "s.textproto");
}

TEST(ScenarioSourceTest, RelativePathsAreTakenFromTheFilesFolder) {
  const ScenarioSource src = ScenarioSource::parse("name: \"t\"\n", "runs/a/s.textproto");
  EXPECT_EQ(src.check().path_of("w/j1.textproto"), "runs/a/w/j1.textproto");
  EXPECT_EQ(src.check().path_of("/abs/j1.textproto"), "/abs/j1.textproto");
  EXPECT_EQ(src.check().path_of(""), "");
  const ScenarioSource here = ScenarioSource::parse("name: \"t\"\n", "s.textproto");
  EXPECT_EQ(here.check().path_of("w.textproto"), "w.textproto");
}

TEST(ScenarioSourceTest, AMissingFileIsAConfigErrorNamingIt) {
  EXPECT_THAT(failure([] { read_scenario_text("/nonexistent/armloop.textproto"); }),
              HasSubstr("/nonexistent/armloop.textproto: cannot open"));
}

// Only a regular file within kMaxScenarioBytes is read: a FIFO is refused without blocking (it
// hung a start), /dev/zero without reading (2 GiB in 25 s before), a huge file by its size.
TEST(ScenarioSourceTest, OnlyARegularFileOfBoundedSizeIsRead) {
  const std::string dir =
      ::testing::TempDir() + "armloop-scenario-file-test-" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string fifo = dir + "/fifo.textproto";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(failure([&] { read_scenario_text(fifo); }),
              HasSubstr(fifo + ": a FIFO, not a regular file"));
  const std::string zero = dir + "/zero.textproto";
  std::filesystem::create_symlink("/dev/zero", zero);
  EXPECT_THAT(failure([&] { read_scenario_text(zero); }),
              HasSubstr(zero + ": a character device, not a regular file"));
  EXPECT_THAT(failure([&] { read_scenario_text(dir); }), HasSubstr("a directory"));
  const std::string huge = dir + "/huge.textproto";
  { std::ofstream(huge) << "name: \"t\"\n"; }
  std::filesystem::resize_file(huge, kMaxScenarioBytes + 1);
  EXPECT_THAT(failure([&] { read_scenario_text(huge); }),
              HasSubstr(huge + ": 1048577 bytes, more than the 1 MiB a scenario file may hold"));
  std::filesystem::resize_file(huge, kMaxScenarioBytes);  // at the limit: read
  EXPECT_EQ(read_scenario_text(huge).size(), kMaxScenarioBytes);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace armloop::contract
