// The parsed scenario keeps every field's place: errors name file:line, also once the source has
// been copied or moved (it is handed from the DDS channel to each service's resolver).
#include "run_contract/scenario_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
  // A field absent from the file: the file alone.
  EXPECT_EQ(failure([&] { copy.check().fail(s, "seed", -1, "seed", "x"); }),
            "dir/s.textproto: seed: x");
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

}  // namespace
}  // namespace armloop::contract
