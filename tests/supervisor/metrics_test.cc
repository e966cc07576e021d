#include "supervisor/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "supervisor/fault_report.h"

namespace armloop::supervisor {
namespace {

// A one-joint record at the given steps whose error q − q_d is `error(step)`.
template <class Error>
RunRecord record_at(const std::vector<std::uint64_t>& steps, double dt, Error error) {
  RunRecord rec;
  rec.joint_count = 1;
  rec.steps_expected = steps.empty() ? 0 : steps.back() + 1;
  rec.controller = {"test"};
  for (std::uint64_t k : steps) {
    rec.steps.push_back({k, static_cast<double>(k) * dt, 0.0});
    JointRow r;
    r.q = error(k);
    rec.joints.push_back(r);
  }
  return rec;
}

std::vector<std::uint64_t> range(std::uint64_t from, std::uint64_t to) {
  std::vector<std::uint64_t> v;
  for (std::uint64_t k = from; k < to; ++k) v.push_back(k);
  return v;
}

TEST(Metrics, RmsAndMaxOfTheTrackingError) {
  RunConfig cfg;
  const RunRecord rec = record_at(range(0, 4), cfg.dt(), [](std::uint64_t k) {
    return k % 2 == 0 ? 0.3 : -0.4;  // 0.3, -0.4, 0.3, -0.4
  });
  const RunMetrics m = compute_metrics(cfg, rec);
  ASSERT_EQ(m.joints.size(), 1u);
  EXPECT_DOUBLE_EQ(m.joints[0].rms_error, std::sqrt((0.09 + 0.16) / 2));
  EXPECT_DOUBLE_EQ(m.joints[0].max_abs_error, 0.4);
  EXPECT_DOUBLE_EQ(m.joints[0].final_abs_error, 0.4);
}

TEST(Metrics, SettleTimeRunsFromTheEventToTheLastStepOutsideTheBand) {
  RunConfig cfg;  // band 0.01 rad
  // Outside the band over steps [100, 130), inside before and after.
  RunRecord rec = record_at(range(0, 300), cfg.dt(),
                            [](std::uint64_t k) { return k >= 100 && k < 130 ? 0.05 : 0.0; });
  rec.events.push_back({100, 100 * cfg.dt(), "payload", 8.0, 0});
  const RunMetrics m = compute_metrics(cfg, rec);
  ASSERT_EQ(m.events.size(), 1u);
  ASSERT_TRUE(m.events[0].settle_time_s);
  EXPECT_NEAR(*m.events[0].settle_time_s, 30 * cfg.dt(), 1e-12);
}

TEST(Metrics, FaultEventsNeitherGetASettleTimeNorCutAScenarioEventsWindow) {
  RunConfig cfg;
  RunRecord rec = record_at(range(0, 300), cfg.dt(),
                            [](std::uint64_t k) { return k >= 100 && k < 130 ? 0.05 : 0.0; });
  rec.events.push_back({100, 100 * cfg.dt(), "payload", 8.0, 0});
  rec.events.push_back({110, 110 * cfg.dt(), kJointLostEvent, 107.0, 1});
  rec.events.push_back({112, 112 * cfg.dt(), kHandoverEvent, 0.0, 1});
  rec.events.push_back({163, 163 * cfg.dt(), kJointLiveEvent, 0.0, 1});
  const RunMetrics m = compute_metrics(cfg, rec);
  ASSERT_EQ(m.events.size(), 1u);
  EXPECT_EQ(m.events[0].kind, "payload");
  ASSERT_TRUE(m.events[0].settle_time_s);
  EXPECT_NEAR(*m.events[0].settle_time_s, 30 * cfg.dt(), 1e-12);
}

TEST(Metrics, SettleTimeCountsStepsNotRowsWhenTheRecordHasGaps) {
  RunConfig cfg;
  // Steps [110, 120) never arrived; outside the band up to step 124.
  std::vector<std::uint64_t> steps = range(0, 110);
  for (std::uint64_t k : range(120, 300)) steps.push_back(k);
  RunRecord rec =
      record_at(steps, cfg.dt(), [](std::uint64_t k) { return k >= 100 && k < 125 ? 0.05 : 0.0; });
  rec.events.push_back({100, 100 * cfg.dt(), "payload", 8.0, 0});
  rec.events.push_back({200, 200 * cfg.dt(), "payload", 0.0, 0});
  const RunMetrics m = compute_metrics(cfg, rec);
  ASSERT_EQ(m.events.size(), 2u);
  ASSERT_TRUE(m.events[0].settle_time_s);
  EXPECT_NEAR(*m.events[0].settle_time_s, 25 * cfg.dt(), 1e-12);
  EXPECT_EQ(m.events[1].settle_time_s, 0.0);
}

TEST(Metrics, NoSettleTimeWhenStillOutsideTheBandAtTheEnd) {
  RunConfig cfg;
  RunRecord rec =
      record_at(range(0, 200), cfg.dt(), [](std::uint64_t k) { return k >= 100 ? 0.05 : 0.0; });
  rec.events.push_back({100, 100 * cfg.dt(), "payload", 8.0, 0});
  const RunMetrics m = compute_metrics(cfg, rec);
  ASSERT_EQ(m.events.size(), 1u);
  EXPECT_FALSE(m.events[0].settle_time_s);
}

}  // namespace
}  // namespace armloop::supervisor
