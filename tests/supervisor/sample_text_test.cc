#include "supervisor/sample_text.h"

#include <gtest/gtest.h>

namespace armloop::supervisor {
namespace {

msg::ScenarioEvent event(msg::EventKind kind, double value, std::uint16_t joint = 0) {
  msg::ScenarioEvent e;
  e.run_id(0x0214ed2c3f63785aULL);
  e.event_id(3);
  e.kind(kind);
  e.effective_step(1000);
  e.value(value);
  e.joint(joint);
  return e;
}

// issue 21: `armloop echo events` printed "run_start at step 0 value 1.3185e+15" (an instance id
// as a float). Each kind's value now reads in its own words.
TEST(SampleText, AnEventsValueReadsInItsKindsWords) {
  EXPECT_EQ(sample_text(event(msg::EVENT_PAYLOAD_MASS, 8.0)),
            "event 3 run 0214ed2c3f63785a payload at step 1000 payload 8 kg");
  EXPECT_EQ(sample_text(event(msg::EVENT_RUN_START, 1318502412345678.0)),
            "event 3 run 0214ed2c3f63785a run_start at step 1000 plant instance 1318502412345678");
  EXPECT_EQ(sample_text(event(msg::EVENT_RUN_STOP, 0.0)),
            "event 3 run 0214ed2c3f63785a run_stop at step 1000");
  EXPECT_EQ(sample_text(event(msg::EVENT_FAULT, 0.5, 2)),
            "event 3 run 0214ed2c3f63785a fault at step 1000 value 0.5 joint 2");
}

TEST(SampleText, AnOwnerEventNamesTheControllerInstanceAndTheWriter) {
  msg::ScenarioEvent e = event(msg::EVENT_JOINT_OWNER, 944192512747779.0, 1);
  std::array<std::uint8_t, 16> w{};
  w[0] = 0x01;
  w[1] = 0x0f;
  w[15] = 0x02;
  e.writer(w);
  EXPECT_EQ(sample_text(e),
            "event 3 run 0214ed2c3f63785a joint_owner at step 1000 controller instance "
            "944192512747779 joint 1 writer 01.0f.00.00.00.00.00.00.00.00.00.00|0.0.0.2");
}

TEST(SampleText, IdsAreSixteenHexDigits) {
  EXPECT_EQ(hex_id(0), "0000000000000000");
  EXPECT_EQ(hex_id(0xabcULL), "0000000000000abc");
}

}  // namespace
}  // namespace armloop::supervisor
