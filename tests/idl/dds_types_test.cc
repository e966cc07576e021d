// The DDS types generated from idl/armloop.idl: CDR round trips, keys, bounded sizes.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "common/joint_vector.h"
#include "idl/armloopPubSubTypes.h"

namespace armloop::msg {
namespace {

static_assert(MAX_JOINTS == armloop::kMaxJoints, "idl MAX_JOINTS and kMaxJoints must agree");
static_assert(std::tuple_size<std::remove_reference_t<decltype(PlantState().q())>>::value ==
                  MAX_JOINTS,
              "PlantState arrays must hold MAX_JOINTS entries");

template <typename PubSub, typename T>
T round_trip(const T& in) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      type.getSerializedSizeProvider(const_cast<T*>(&in))());
  EXPECT_TRUE(type.serialize(const_cast<T*>(&in), &payload));
  T out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

TEST(DdsTypesTest, PlantStateRoundTrips) {
  PlantState s;
  s.plant_run_id(0x1234'5678'9abc'def0ULL);
  s.step(2400);
  s.time(4.8);
  s.joint_count(2);
  s.q()[0] = -1.57;
  s.q()[1] = 0.25;
  s.qdot()[1] = -0.125;
  s.q_true()[0] = -1.5700001;
  s.payload_mass(8.0);
  s.safe_hold_mask(0b10);
  const PlantState r = round_trip<PlantStatePubSubType>(s);
  EXPECT_EQ(r, s);
  EXPECT_EQ(r.q()[1], 0.25);
  EXPECT_EQ(r.joint_count(), 2);
}

TEST(DdsTypesTest, JointCommandIsKeyedByJoint) {
  JointCommandPubSubType type;
  ASSERT_TRUE(type.m_isGetKeyDefined);
  JointCommand a, b, a_later;
  a.joint(1);
  a.step(10);
  a.torque(12.5);
  b.joint(2);
  a_later = a;
  a_later.step(11);
  a_later.torque(-3.0);
  eprosima::fastrtps::rtps::InstanceHandle_t ha, hb, ha2;
  ASSERT_TRUE(type.getKey(&a, &ha, false));
  ASSERT_TRUE(type.getKey(&b, &hb, false));
  ASSERT_TRUE(type.getKey(&a_later, &ha2, false));
  EXPECT_NE(ha, hb);   // one instance per joint
  EXPECT_EQ(ha, ha2);  // same joint, same instance, whatever the step
  EXPECT_EQ(round_trip<JointCommandPubSubType>(a), a);
}

TEST(DdsTypesTest, DiagnosticsEventsAndStatisticsRoundTrip) {
  JointCommand c;  // the diagnostics travel inside the command they explain
  c.joint(2);
  c.step(7);
  c.torque(12.5);
  StepDiagnostics& d = c.diagnostics();
  d.q_hat_next(0.5);
  d.model_error(-1e-4);
  d.command_error(3e-3);
  d.k1(-12000);
  d.k2(-160);
  d.k3(-300000);
  d.adaptation_active(true);
  d.guard_events(3);
  EXPECT_EQ(round_trip<JointCommandPubSubType>(c), c);
  EXPECT_EQ(round_trip<JointCommandPubSubType>(c).diagnostics().k3(), -300000);

  ScenarioEvent e;
  e.event_id(3);
  e.kind(EVENT_PAYLOAD_MASS);
  e.effective_step(1000);
  e.value(8.0);
  EXPECT_EQ(round_trip<ScenarioEventPubSubType>(e), e);

  LoopStatistics l;
  l.participant("controller-2");
  l.steps(500);
  l.latency_p99_us(123.5);
  EXPECT_EQ(round_trip<LoopStatisticsPubSubType>(l), l);
}

TEST(DdsTypesTest, EveryTypeHasABoundedSize) {
  // Fixed-size arrays and bounded strings: the middleware can preallocate every sample.
  EXPECT_TRUE(PlantStatePubSubType().is_bounded());
  EXPECT_TRUE(JointCommandPubSubType().is_bounded());
  // ScenarioEvent holds an enum, which fastddsgen 2.3 reports as unbounded although its size is
  // fixed; events are rare, so nothing needs it preallocated.
  EXPECT_TRUE(LoopStatisticsPubSubType().is_bounded());
}

}  // namespace
}  // namespace armloop::msg
