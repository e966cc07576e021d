// The supervisor's view of the other processes, from their status samples alone.
#include "supervisor/peer_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace armloop::supervisor {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr std::uint64_t kRun = 9;

msg::ParticipantStatus status(const std::string& who, msg::ParticipantState state,
                              std::uint64_t run = kRun, std::uint64_t instance = 1) {
  msg::ParticipantStatus s;
  s.participant(who);
  s.state(state);
  s.run_id(run);
  s.instance(instance);
  return s;
}

TEST(PeerTableTest, ReadyOnceThePlantAndEveryControllerAreReadyForThisRun) {
  PeerTable t(2, kRun);
  EXPECT_FALSE(t.all_ready());
  EXPECT_EQ(t.not_ready(),
            "plant (never seen), controller-1 (never seen), controller-2 (never seen)");
  t.take(status("plant", msg::PARTICIPANT_READY));
  t.take(status("controller-1", msg::PARTICIPANT_READY));
  t.take(status("controller-2", msg::PARTICIPANT_READY, 3));  // another run's: ignored
  EXPECT_FALSE(t.all_ready());
  t.take(status("controller-2", msg::PARTICIPANT_STARTING, 0));  // before its scenario: kept
  EXPECT_THAT(t.not_ready(), HasSubstr("controller-2 (starting)"));
  t.take(status("controller-2", msg::PARTICIPANT_READY));
  EXPECT_TRUE(t.all_ready());
  EXPECT_EQ(t.problem(false), "");
}

TEST(PeerTableTest, AFailureOrADepartureIsTheRunsProblemUnlessLossesAreTolerated) {
  PeerTable t(2, kRun);
  for (const char* who : {"plant", "controller-1", "controller-2"}) {
    t.take(status(who, msg::PARTICIPANT_READY));
  }
  t.start_run();
  t.gone("controller-2", 1);
  EXPECT_THAT(t.problem(false), HasSubstr("controller-2 vanished"));
  EXPECT_EQ(t.problem(true), "");  // faults.on_loss: hold: the plant contains it
  t.take(status("plant", msg::PARTICIPANT_FAILED));
  EXPECT_THAT(t.problem(true), HasSubstr("plant failed"));
}

// A process stopped on request (its own Ctrl-C or SIGTERM) ends the run as a stop, not a failure;
// having said so, its leaving is no vanishing either; a stopped controller has finished.
TEST(PeerTableTest, AStopOnRequestIsSaidAsAStop) {
  PeerTable t(1, kRun);
  t.take(status("plant", msg::PARTICIPANT_READY));
  t.take(status("controller-1", msg::PARTICIPANT_READY));
  t.start_run();
  msg::ParticipantStatus stopped = status("plant", msg::PARTICIPANT_STOPPED);
  stopped.message("stopped at step 2381");
  t.take(stopped);
  EXPECT_EQ(t.problem(false), "plant was stopped on request: stopped at step 2381");
  t.gone("plant", 1);
  EXPECT_THAT(t.problem(false), Not(HasSubstr("vanished")));
  t.take(status("controller-1", msg::PARTICIPANT_STOPPED));
  EXPECT_TRUE(t.controllers_finished());
}

TEST(PeerTableTest, ASecondPlantProcessDoesNotStandForTheRunsPlant) {
  PeerTable t(1, kRun);
  t.take(status("plant", msg::PARTICIPANT_READY, kRun, 5));
  EXPECT_EQ(t.start_run(), 5u);
  EXPECT_FALSE(t.take(status("plant", msg::PARTICIPANT_FAILED, kRun, 6)));
  t.gone("plant", 6);
  EXPECT_EQ(t.problem(false), "");
  EXPECT_EQ(t.last(0)->instance(), 5u);
  t.take(status("plant", msg::PARTICIPANT_DONE, kRun, 5));
  EXPECT_TRUE(t.plant_done());
}

TEST(PeerTableTest, ControllersFinishedWhenEachIsDoneFailedOrGone) {
  PeerTable t(3, kRun);
  t.take(status("controller-1", msg::PARTICIPANT_DONE));
  t.take(status("controller-2", msg::PARTICIPANT_FAILED));
  EXPECT_FALSE(t.controllers_finished());  // controller-3 never seen
  t.take(status("controller-3", msg::PARTICIPANT_RUNNING));
  EXPECT_FALSE(t.controllers_finished());
  t.gone("controller-3", 1);
  EXPECT_TRUE(t.controllers_finished());
  EXPECT_EQ(t.last(2)->state(), msg::PARTICIPANT_FAILED);
  EXPECT_EQ(t.last(0), nullptr);
}

}  // namespace
}  // namespace armloop::supervisor
