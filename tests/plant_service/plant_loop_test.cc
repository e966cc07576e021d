// The plant's side of a run without DDS: the same arm as a plain Plant when every joint answers,
// the gate in front of it (the owners the handshake named, no one else), events at their step, a
// lost joint passing to the restarted controller the handshake names.
#include "plant_service/plant_loop.h"

#include <gtest/gtest.h>

#include <vector>

#include "plant_service/rejection_counts.h"

namespace armloop::plant {
namespace {

struct TwoLinkRun {
  contract::RunBasics basics;
  PlantConfig own;
  TwoLinkRun() {
    const auto src =
        contract::ScenarioSource::parse("name: \"t\"\nduration_s: 0.1\n", "t.textproto");
    basics = contract::resolve_basics(src);
    own = resolve_plant_config(src, basics);
  }
};

constexpr std::uint64_t kRun = 42;

msg::JointCommand command(int joint, std::uint64_t step, double torque) {
  msg::JointCommand c;
  c.run_id(kRun);
  c.joint(static_cast<std::uint16_t>(joint));
  c.step(static_cast<std::uint32_t>(step));
  c.torque(torque);
  return c;
}

// A writer GUID of the test's (its last byte `b`) and the id the gate compares.
WriterGuid guid(std::uint8_t b) {
  WriterGuid g{};
  g[0] = 1;
  g[15] = b;
  return g;
}
std::uint64_t id(std::uint8_t b) { return writer_id(guid(b)); }

// Joint 1 owned by writer 7, joint 2 by writer 8 (the handshake done).
PlantLoop lockstep(const TwoLinkRun& r) {
  PlantLoop loop(
      r.basics, r.own, kRun, false,
      lockstep_clock(2, std::chrono::milliseconds(100), std::chrono::milliseconds(5000), r.own));
  EXPECT_FALSE(loop.assign_owner(0, guid(7)));
  EXPECT_FALSE(loop.assign_owner(1, guid(8)));
  return loop;
}

TEST(PlantLoopTest, StepsTheArmAsAPlainPlantWhenEveryJointAnswers) {
  const TwoLinkRun r;
  PlantLoop loop = lockstep(r);
  Plant reference(r.basics.arm, r.own.q0, r.own.qdot0, r.own.initial_payload_kg);
  const PlantLoop::Clock::time_point t0{};
  for (std::uint64_t k = 0; k < 20; ++k) {
    loop.measure();
    loop.barrier().begin_step(k, loop.hold().lost_mask(), t0);
    const double u1 = 10.0 + static_cast<double>(k), u2 = -3.0;
    EXPECT_EQ(loop.offer(command(1, k, u1), id(7), k, 1, 5.0), Rejection::kNone);
    EXPECT_FALSE(loop.barrier().complete());
    EXPECT_EQ(loop.offer(command(2, k, u2), id(8), k, 2, 5.0), Rejection::kNone);
    ASSERT_TRUE(loop.barrier().complete());
    loop.barrier().finish_step();
    EXPECT_EQ(loop.advance(k), 0u);
    JointVector tau(2);
    tau << u1, u2;
    reference.step(tau);
    ASSERT_EQ(loop.plant().state().q, reference.state().q) << "step " << k;
    ASSERT_EQ(loop.plant().state().qdot, reference.state().qdot);
  }
  msg::PlantState s;
  loop.fill_state(20, s);
  EXPECT_EQ(s.step(), 20u);
  EXPECT_DOUBLE_EQ(s.torque_prev()[0], 29.0);  // the torque of step 19
  EXPECT_DOUBLE_EQ(s.q_true()[1], reference.state().q[1]);
  EXPECT_EQ(s.last_command_step()[0], 19u);
  msg::JointState j;
  loop.fill_joint_state(1, 20, j);
  EXPECT_EQ(j.joint(), 2);
  EXPECT_EQ(j.run_id(), kRun);
  EXPECT_EQ(j.owner(), guid(8));  // the owner it names: its controller answers
}

TEST(PlantLoopTest, NoCommandMovesTheArmBeforeTheHandshakeNamedItsOwner) {
  const TwoLinkRun r;
  PlantLoop loop(
      r.basics, r.own, kRun, false,
      lockstep_clock(2, std::chrono::milliseconds(100), std::chrono::milliseconds(5000), r.own));
  loop.barrier().begin_step(0, 0, {});
  EXPECT_EQ(loop.offer(command(1, 0, 1.0), id(7), 0, 1, 1.0), Rejection::kForeignWriter);
  EXPECT_FALSE(loop.barrier().complete());
  msg::JointState j;
  loop.fill_joint_state(0, 0, j);
  EXPECT_TRUE(is_null(j.owner()));
}

TEST(PlantLoopTest, StateZeroCarriesNoTorqueAndNoMasks) {
  const TwoLinkRun r;
  PlantLoop loop = lockstep(r);
  loop.measure();
  msg::PlantState s;
  loop.fill_state(0, s);
  EXPECT_EQ(s.joint_count(), 2);
  EXPECT_DOUBLE_EQ(s.torque_prev()[0], 0.0);
  EXPECT_EQ(s.safe_hold_mask(), 0u);
  EXPECT_EQ(s.lost_mask(), 0u);
  EXPECT_NEAR(s.q()[0], -1.57, 1e-12);  // measured, noise-free: the start pose
}

TEST(PlantLoopTest, TheGateStandsInFrontOfTheArmAndItsCountsGoOnTheWire) {
  const TwoLinkRun r;
  PlantLoop loop = lockstep(r);
  loop.barrier().begin_step(0, 0, {});
  EXPECT_EQ(loop.offer(command(1, 0, 1.0), id(7), 0, 1, 1.0), Rejection::kNone);
  // Another writer for the owned joint, a wrong run, a future step: refused, not an answer.
  EXPECT_EQ(loop.offer(command(1, 0, 2.0), id(99), 0, 1, 1.0), Rejection::kForeignWriter);
  msg::JointCommand other = command(2, 0, 1.0);
  other.run_id(1);
  EXPECT_EQ(loop.offer(other, id(8), 0, 2, 1.0), Rejection::kWrongRun);
  EXPECT_EQ(loop.offer(command(2, 5, 1.0), id(8), 0, 2, 1.0), Rejection::kFuture);
  EXPECT_FALSE(loop.barrier().complete());
  const msg::LoopStatistics s = loop.statistics(true);
  EXPECT_EQ(s.participant(), "plant-run");
  EXPECT_EQ(s.run_id(), kRun);
  EXPECT_EQ(s.rejected_foreign_writer(), 1u);
  EXPECT_EQ(s.rejected_wrong_run(), 1u);
  EXPECT_EQ(s.rejected_future(), 1u);
  const auto named = rejections_of(s);
  ASSERT_EQ(named.size(), static_cast<std::size_t>(kRejectionKinds));
  EXPECT_EQ(named.front().first, "wrong_run");
  EXPECT_EQ(named.front().second, 1u);
  EXPECT_EQ(named.back().first, "foreign_writer");
  EXPECT_EQ(named.back().second, 1u);
}

TEST(PlantLoopTest, ALostJointPassesToTheControllerTheHandshakeNamesNext) {
  const TwoLinkRun r;
  PlantLoop loop = lockstep(r);
  loop.barrier().begin_step(0, 0, {});
  loop.offer(command(1, 0, 1.0), id(7), 0, 1, 1.0);
  loop.offer(command(2, 0, 1.0), id(8), 0, 2, 1.0);
  loop.advance(0);
  loop.hold().lose(1, 1);
  EXPECT_NE(loop.advance(1) & 2u, 0u);  // joint 2 changed mode: lost
  EXPECT_EQ(loop.hold().mode(1), JointMode::kLost);
  // Its restarted controller writes with a new writer id: refused until the handshake names it.
  EXPECT_EQ(loop.offer(command(2, 2, 1.0), id(80), 2, 2, 1.0), Rejection::kForeignWriter);
  EXPECT_TRUE(loop.assign_owner(1, guid(80)));  // true: the joint is lost (rejoin)
  EXPECT_EQ(loop.offer(command(2, 2, 1.0), id(80), 2, 2, 1.0), Rejection::kNone);
  EXPECT_EQ(loop.offer(command(2, 2, 1.0), id(8), 2, 2, 1.0), Rejection::kForeignWriter);
  // Joint 1 is still owned by its writer.
  EXPECT_EQ(loop.offer(command(1, 2, 1.0), id(70), 2, 1, 1.0), Rejection::kForeignWriter);
  EXPECT_EQ(loop.offer(command(1, 2, 1.0), id(7), 2, 1, 1.0), Rejection::kNone);
}

TEST(PlantLoopTest, PayloadEventsApplyAtTheirStepLateOnesAtOnce) {
  const TwoLinkRun r;
  PlantLoop loop = lockstep(r);
  loop.schedule_payload(1, 3, 8.0);
  loop.schedule_payload(2, 1, 2.0);
  loop.schedule_payload(3, 2, -1.0);  // refused by the plant
  std::vector<PlantLoop::EventNote> notes;
  const auto note = [&](const PlantLoop::EventNote& n) { notes.push_back(n); };
  loop.apply_events(0, note);
  EXPECT_DOUBLE_EQ(loop.plant().state().payload_kg, 0.0);
  loop.apply_events(2, note);  // event 2 (step 1) late, event 3 (step 2) refused
  EXPECT_DOUBLE_EQ(loop.plant().state().payload_kg, 2.0);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0].event_id, 2u);
  EXPECT_TRUE(notes[0].late);
  EXPECT_FALSE(notes[0].refused);
  EXPECT_EQ(notes[1].event_id, 3u);
  EXPECT_TRUE(notes[1].refused);
  loop.apply_events(3, note);
  EXPECT_DOUBLE_EQ(loop.plant().state().payload_kg, 8.0);
  EXPECT_EQ(notes.size(), 2u);  // on time: no note
}

TEST(PlantLoopTest, TheScenariosLossTimeoutSetsTheLockstepClock) {
  TwoLinkRun r;
  EXPECT_EQ(
      lockstep_clock(2, std::chrono::milliseconds(100), std::chrono::milliseconds(5000), r.own)
          .loss_timeout,
      std::chrono::milliseconds(5000));
  r.own.lockstep_timeout_s = 0.1;
  r.own.safe_hold.end_run_on_loss = true;
  const LockstepBarrierParams p =
      lockstep_clock(2, std::chrono::milliseconds(100), std::chrono::milliseconds(5000), r.own);
  EXPECT_EQ(p.loss_timeout, std::chrono::milliseconds(100));
  EXPECT_TRUE(p.end_run_on_loss);
  EXPECT_EQ(p.joints, 2);
}

}  // namespace
}  // namespace armloop::plant
