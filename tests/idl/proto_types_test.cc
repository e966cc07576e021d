// The protobuf messages of idl/: a scenario in text format parses; a record round-trips.
#include <gtest/gtest.h>

#include <google/protobuf/text_format.h>

#include "idl/record.pb.h"
#include "idl/scenario.pb.h"

namespace armloop {
namespace {

TEST(ProtoTypesTest, ScenarioParsesFromTextFormat) {
  const char* text = R"pb(
    name: "payload"
    duration_s: 4.8
    reference { paper_eq23 {} }
    events {
      t_s: 2.0
      payload { mass_kg: 8 }
    }
    events {
      t_s: 4.2
      payload { mass_kg: 0 }
    }
    controller {
      joint: 0
      neuro_pid { variant: "paper" alpha_u: 8e-3 }
    }
    seed: 1
  )pb";
  scenario::Scenario s;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &s));
  EXPECT_EQ(s.name(), "payload");
  EXPECT_TRUE(s.reference().has_paper_eq23());
  ASSERT_EQ(s.events_size(), 2);
  EXPECT_EQ(s.events(1).payload().mass_kg(), 0.0);
  EXPECT_TRUE(s.controller(0).has_neuro_pid());
  EXPECT_TRUE(s.controller(0).neuro_pid().has_alpha_u());
  EXPECT_FALSE(s.controller(0).neuro_pid().has_alpha_m());  // unset: the paper's default applies
  EXPECT_FALSE(s.has_transient_s());
}

TEST(ProtoTypesTest, StepRecordRoundTrips) {
  record::StepRecord r;
  r.set_step(5);
  r.set_t(0.01);
  r.set_payload_kg(8);
  auto* j = r.add_joint();
  j->set_q(-1.57);
  j->set_u(123.25);
  j->set_adaptation_active(true);
  std::string bytes;
  ASSERT_TRUE(r.SerializeToString(&bytes));
  record::StepRecord back;
  ASSERT_TRUE(back.ParseFromString(bytes));
  EXPECT_EQ(back.joint(0).u(), 123.25);
  EXPECT_TRUE(back.joint(0).adaptation_active());
}

}  // namespace
}  // namespace armloop
