// Issue 19's grid, in-process: arm mass scale {0.5, 1, 2} × payload picked at 2 s and dropped at
// 4.2 s (and a 9.6 s variant with a second pick at 6.8 s and drop at 9 s), for the fixed PID and
// the normalized variant from each one's shipped start, on the 2-link arm (payloads 0, 8, 16,
// 32 kg) and the geared 6-link arm (payloads 0, 1, 2, 4 kg: 8, 16 and 32 kg are 8 to 32 times its
// 1 kg tool link and drive its distal joints into their torque limits; docs/method.md). Every
// point runs to its end with verdict ok under one expectation, every joint within 0.05 rad after
// the transient (the 6-link arm's drives limited per joint, as shipped, scaled with the arm's
// mass); or, where the load-time gain check finds the loops
// unstable, it is refused, and the test says which point and why: on 2 links at scale 0.5 with
// 32 kg, joint 2's inertia with the payload is 9 times the one its gains were placed on (the
// paper-arm scenarios design on M_jj(q_d(0))): Routh's bound for a triple-pole PID, marginal in
// continuous time, which the discrete loop and gravity's stiffness tip over (radius > 1). The
// 6-link scenarios place their gains on each joint's heaviest inertia (design_inertia "heaviest"),
// so no point of theirs is refused. A mass scale multiplies every link's mass and, on the 6-link
// arm, its drives' torque limits.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <tuple>

#include "common/errors.h"
#include "controller_service/controller_setup.h"
#include "run_contract/scenario_file.h"
#include "supervisor/inprocess_runner.h"
#include "supervisor/metrics.h"
#include "supervisor/run_config.h"
#include "supervisor/verdict.h"

namespace armloop::supervisor {
namespace {

using ::testing::HasSubstr;

struct Arm {
  const char* fixed;       // the fixed PID's shipped scenario
  const char* normalized;  // the normalized variant's
  double payloads[4];
};
constexpr Arm kTwoLinks{"payload-fixed_pid", "payload-normalized", {0, 8, 16, 32}};
constexpr Arm kSixLinks{
    "arm6-geared-payload-fixed_pid", "arm6-geared-payload-normalized", {0, 1, 2, 4}};

// The point's scenario from the shipped one: its arm scaled, its events and expectations
// replaced.
void make_point(scenario::Scenario& s, double scale, double payload, bool two_cycles) {
  scenario::Arm& arm = *s.mutable_arm();
  if (arm.links_size() == 0) {  // the paper's arm, written out to be scaled
    for (const double m : {10.0, 8.0}) {
      scenario::Link& l = *arm.add_links();
      l.set_length_m(0.5);
      l.set_mass_kg(m);
    }
  }
  for (auto& l : *arm.mutable_links()) l.set_mass_kg(scale * l.mass_kg());
  for (auto& t : *s.mutable_torque_limits_nm()) t *= scale;
  s.clear_events();
  const auto event = [&](double t, double kg) {
    scenario::Event& e = *s.add_events();
    e.set_t_s(t);
    e.mutable_payload()->set_mass_kg(kg);
  };
  event(2.0, payload);
  event(4.2, 0.0);
  if (two_cycles) {
    event(6.8, payload);
    event(9.0, 0.0);
    s.set_duration_s(9.6);
  }
  s.clear_expect();
  s.mutable_expect()->add_joint()->set_max_error_after_transient_rad(0.05);
}

using Point = std::tuple<bool /* 6 links */, bool /* normalized */, double /* scale */,
                         int /* payload index */, bool /* two cycles */>;

class PayloadGridTest : public ::testing::TestWithParam<Point> {};

TEST_P(PayloadGridTest, RunsOkOrIsRefusedForTheReasonItSays) {
  const auto& [six, normalized, scale, payload_index, two] = GetParam();
  const Arm& arm = six ? kSixLinks : kTwoLinks;
  const double payload = arm.payloads[payload_index];
  const std::string name = normalized ? arm.normalized : arm.fixed;
  const std::string path = (std::filesystem::path(ARMLOOP_SOURCE_DIR) / "supervisor" / "scenarios" /
                            (name + ".textproto"))
                               .string();
  const auto load = [&] {
    return parse_scenario(contract::read_scenario_text(path), path, std::nullopt,
                          [&](scenario::Scenario& s) { make_point(s, scale, payload, two); });
  };
  const bool refused = !six && scale == 0.5 && payload_index == 3;
  if (refused) {
    try {
      load();
      FAIL() << "not refused";
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr("the PID gains are unstable"));
      EXPECT_THAT(e.what(), HasSubstr("a mode led by joint 2"));
    }
    return;
  }
  const RunConfig cfg = load();
  ControllerSet controllers = controller::build_controllers(cfg, cfg.controllers);
  RunRecord record;
  InProcessOptions options;
  options.true_sensitivity = false;
  run_inprocess(cfg, controllers, record, options);
  ASSERT_EQ(record.steps_recorded(), cfg.steps);  // no divergence stopped it
  const RunMetrics m = compute_metrics(cfg, record);
  const Verdict v = judge_run(cfg, record, m, RunTiming{}, RunEnd{});
  EXPECT_EQ(v.status, VerdictStatus::kOk) << v.line();
}

std::string point_name(const ::testing::TestParamInfo<Point>& info) {
  const Point& p = info.param;
  const Arm& arm = std::get<0>(p) ? kSixLinks : kTwoLinks;
  const double scale = std::get<2>(p);
  return std::string(std::get<0>(p) ? "links6" : "links2") +
         (std::get<1>(p) ? "_normalized" : "_fixed") + "_scale" +
         (scale == 0.5 ? "0p5" : std::to_string(static_cast<int>(scale))) + "_payload" +
         std::to_string(static_cast<int>(arm.payloads[std::get<3>(p)])) + "kg" +
         (std::get<4>(p) ? "_two_cycles" : "_one_cycle");
}

INSTANTIATE_TEST_SUITE_P(Grid, PayloadGridTest,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool(),
                                            ::testing::Values(0.5, 1.0, 2.0),
                                            ::testing::Range(0, 4), ::testing::Bool()),
                         point_name);

}  // namespace
}  // namespace armloop::supervisor
