// PlantWatch: what a controller reads from the plant's status: a plant is up, the run is under way
// (a controller starting now resumes from its checkpoint), the run's plant is done, failed or gone;
// another run's or another plant process's statuses do not end this run.
#include "controller_service/plant_watch.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <string>

namespace armloop::controller {
namespace {

constexpr std::uint64_t kRun = 0x5eed, kPlant = 1001, kSecondPlant = 2002;

msg::ParticipantStatus status(msg::ParticipantState state, std::uint64_t instance = kPlant,
                              std::uint64_t run = kRun, const std::string& who = "plant") {
  msg::ParticipantStatus s;
  s.participant(who);
  s.run_id(run);
  s.state(state);
  s.instance(instance);
  if (state == msg::PARTICIPANT_FAILED) s.message("the arm diverged");
  return s;
}

TEST(PlantWatchTest, NothingIsKnownBeforeAStatus) {
  const PlantWatch w(kRun);
  EXPECT_FALSE(w.seen());
  EXPECT_FALSE(w.running());
  EXPECT_FALSE(w.done());
  EXPECT_FALSE(w.failed());
  EXPECT_EQ(w.instance(), 0u);
}

TEST(PlantWatchTest, AnyPlantsStatusSaysAPlantIsUpOnlyThisRunsSaysMore) {
  PlantWatch w(kRun);
  EXPECT_EQ(w.on_status(status(msg::PARTICIPANT_RUNNING, kPlant, kRun + 1)), std::nullopt);
  EXPECT_TRUE(w.seen());
  EXPECT_FALSE(w.running());  // another run's: this one has not started
  EXPECT_EQ(w.on_status(status(msg::PARTICIPANT_DONE, kPlant, kRun + 1)), std::nullopt);
  EXPECT_FALSE(w.done());
  EXPECT_EQ(w.on_status(status(msg::PARTICIPANT_FAILED, kPlant, kRun + 1)), std::nullopt);
  EXPECT_FALSE(w.failed());
}

// The run's plant stopped on request: the controller ends as a stop; no failure, and its leaving
// afterwards is not "the plant vanished".
TEST(PlantWatchTest, ThePlantStoppedOnRequestIsAStopNotAFailure) {
  PlantWatch w(kRun);
  w.on_status(status(msg::PARTICIPANT_RUNNING));
  EXPECT_EQ(w.on_status(status(msg::PARTICIPANT_STOPPED)), std::nullopt);
  EXPECT_TRUE(w.stopped());
  EXPECT_FALSE(w.failed());
  EXPECT_EQ(w.on_gone("plant", kPlant), std::nullopt);
  EXPECT_FALSE(w.failed());
}

TEST(PlantWatchTest, OtherParticipantsStatusesAreNotThePlants) {
  PlantWatch w(kRun);
  for (const char* who : {"supervisor", "controller-1"}) {
    EXPECT_EQ(w.on_status(status(msg::PARTICIPANT_RUNNING, kPlant, kRun, who)), std::nullopt);
    EXPECT_EQ(w.on_status(status(msg::PARTICIPANT_FAILED, kPlant, kRun, who)), std::nullopt);
  }
  EXPECT_FALSE(w.seen());
  EXPECT_FALSE(w.running());
  EXPECT_FALSE(w.failed());
}

TEST(PlantWatchTest, RunningForThisRunMeansTheRunIsUnderWayOnThatPlant) {
  PlantWatch w(kRun);
  w.on_status(status(msg::PARTICIPANT_READY));
  EXPECT_TRUE(w.seen());
  EXPECT_FALSE(w.running());
  EXPECT_EQ(w.on_status(status(msg::PARTICIPANT_RUNNING)), std::nullopt);
  EXPECT_TRUE(w.running());
  EXPECT_EQ(w.instance(), kPlant);
  EXPECT_FALSE(w.done());
}

TEST(PlantWatchTest, TheRunsPlantsDoneEndsTheRunAnotherPlantsDoesNot) {
  PlantWatch w(kRun);
  w.on_status(status(msg::PARTICIPANT_RUNNING));
  w.on_status(status(msg::PARTICIPANT_DONE, kSecondPlant));  // a second plant, refused
  EXPECT_FALSE(w.done());
  w.on_status(status(msg::PARTICIPANT_DONE));
  EXPECT_TRUE(w.done());
  EXPECT_FALSE(w.failed());
}

TEST(PlantWatchTest, AControllerStartingAfterTheRunSeesItsDone) {
  PlantWatch w(kRun);  // the plant's latest status is durable: DONE, RUNNING never seen
  w.on_status(status(msg::PARTICIPANT_DONE));
  EXPECT_TRUE(w.done());
  EXPECT_FALSE(w.running());
}

TEST(PlantWatchTest, TheRunsPlantsFailureIsReportedWithItsMessage) {
  PlantWatch w(kRun);
  w.on_status(status(msg::PARTICIPANT_RUNNING));
  EXPECT_EQ(w.on_status(status(msg::PARTICIPANT_FAILED, kSecondPlant)), std::nullopt);
  EXPECT_FALSE(w.failed());
  EXPECT_EQ(w.on_status(status(msg::PARTICIPANT_FAILED)),
            std::optional<std::string>("the plant failed: the arm diverged"));
  EXPECT_TRUE(w.failed());
  EXPECT_FALSE(w.done());
}

TEST(PlantWatchTest, TheRunsPlantGoneBeforeItsDoneIsAFailureOnce) {
  PlantWatch w(kRun);
  w.on_status(status(msg::PARTICIPANT_RUNNING));
  EXPECT_EQ(w.on_gone("plant", kSecondPlant), std::nullopt);  // not the run's plant
  EXPECT_EQ(w.on_gone("controller-1", kPlant), std::nullopt);
  EXPECT_FALSE(w.failed());
  EXPECT_EQ(w.on_gone("plant", kPlant),
            std::optional<std::string>("the plant vanished (its status lost liveliness)"));
  EXPECT_TRUE(w.failed());
  EXPECT_EQ(w.on_gone("plant", kPlant), std::nullopt);  // said once
}

TEST(PlantWatchTest, ThePlantGoneAfterItsDoneOrItsFailureIsNoNews) {
  PlantWatch done(kRun);
  done.on_status(status(msg::PARTICIPANT_RUNNING));
  done.on_status(status(msg::PARTICIPANT_DONE));
  EXPECT_EQ(done.on_gone("plant", kPlant), std::nullopt);
  EXPECT_FALSE(done.failed());
  PlantWatch failed(kRun);
  failed.on_status(status(msg::PARTICIPANT_RUNNING));
  ASSERT_TRUE(failed.on_status(status(msg::PARTICIPANT_FAILED)));
  EXPECT_EQ(failed.on_gone("plant", kPlant), std::nullopt);
}

}  // namespace
}  // namespace armloop::controller
