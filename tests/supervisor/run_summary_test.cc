#include "supervisor/run_summary.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/errors.h"
#include "plant_service/rejection_counts.h"

namespace armloop::supervisor {
namespace {

using google::protobuf::Struct;
using google::protobuf::Value;

// A 2-joint run of 3 steps, in-process: known metrics, one payload event that settled and one
// that never did, one loss of joint 2's controller (never back).
struct KnownRun {
  RunConfig cfg;
  RunRecord rec;
  RunMetrics metrics;
  RunTiming timing;

  KnownRun() {
    cfg.name = "known";
    rec.joint_count = 2;
    rec.steps_expected = 3;
    rec.controller = {"neuro_pid/paper", "fixed_pid"};
    for (std::uint64_t k = 0; k < 3; ++k) {
      rec.steps.push_back({k, static_cast<double>(k) * cfg.dt(), 0.0});
      rec.joints.push_back(JointRow{});
      rec.joints.push_back(JointRow{});
    }
    rec.events.push_back({2, 2 * cfg.dt(), kJointLostEvent, 1.0, 2});
    JointMetrics j1;
    j1.joint = 1;
    j1.rms_error = 0.00074632219109919094;
    j1.max_abs_error = 0.25;
    j1.max_abs_error_after_transient = 0.125;
    j1.final_abs_error = 1e-5;
    j1.max_abs_torque = 123.5;
    j1.torque_total_variation = 244.75;
    j1.adaptation_active_fraction = 0.5;
    j1.gain_max_rel_change = 1.5e-8;
    j1.model_rms_error = 1.25;
    j1.persistence_rms_error = 2e-6;
    j1.jacobian_sign_agreement = 0.75;
    j1.guard_events = 4786;
    JointMetrics j2 = j1;
    j2.joint = 2;
    j2.rms_error = 0.5;
    j2.model_rms_error.reset();
    j2.jacobian_sign_agreement.reset();
    metrics.joints = {j1, j2};
    metrics.events = {{2.0, 1000, "payload", 8.0, 0.25}, {4.2, 2100, "payload", 0.0, std::nullopt}};
    timing.wall_time_s = 0.5;
    timing.steps_per_second = 6.0;
  }

  // The same run as a free run over DDS: the loop statistics, the processes, refused commands.
  void make_distributed(const std::string& mode) {
    LoopTiming l;
    l.latency_p50_us = 120;
    l.latency_p99_us = 340;
    l.latency_p999_us = 560;
    l.latency_max_us = 780;
    l.period_mean_us = 2000.5;
    l.period_stddev_us = 12.25;
    l.period_max_us = 2100;
    l.jitter_p50_us = 3;
    l.jitter_p99_us = 40;
    l.jitter_p999_us = 90;
    l.jitter_max_us = 110;
    l.missed_deadlines = 4;
    l.soft_timeouts = 5;
    l.max_command_age_steps = 2;
    timing.loop = l;
    timing.first_step_s = 0.75;
    timing.processes = {{"plant", "host-a", 101, 0.25}, {"controller-1", "host-b", 102, 0.5}};
    rec.rejected = {{"wrong_run", 1}, {"joint", 2},  {"non_finite", 3},    {"over_limit", 4},
                    {"stale", 5},     {"future", 6}, {"foreign_writer", 7}};
    mode_ = mode;
  }

  std::string mode_ = "inprocess";
  Verdict verdict;
  summary::RunSummary summary() const {
    return run_summary(cfg, mode_, rec, metrics, timing, verdict, "abc123");
  }
  std::string json() const { return summary_json(summary()); }
};

Struct parsed(const std::string& json) {
  Struct s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &s).ok()) << json;
  return s;
}
const Value& at(const Struct& s, const std::string& key) {
  const auto it = s.fields().find(key);
  if (it == s.fields().end()) throw std::out_of_range("no key " + key);
  return it->second;
}
bool has(const Struct& s, const std::string& key) { return s.fields().count(key) > 0; }

// The keys of a JSON text in the order they appear.
// (A scan, not std::regex: GCC 12 warns inside std::regex under the sanitizers.)
std::vector<std::string> keys_in_order(const std::string& json) {
  std::vector<std::string> keys;
  const auto key_char = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  };
  for (std::size_t open = json.find('"'); open != std::string::npos;) {
    std::size_t end = open + 1;
    while (end < json.size() && key_char(json[end])) ++end;
    const bool is_key =
        end > open + 1 && end + 1 < json.size() && json[end] == '"' && json[end + 1] == ':';
    if (is_key) keys.push_back(json.substr(open + 1, end - open - 1));
    // The next quote after this token (a string value's closing quote is skipped with it).
    const std::size_t close = json[end] == '"' ? end : json.find('"', end);
    open = close == std::string::npos ? close : json.find('"', close + 1);
  }
  return keys;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// The InputError message of parsing `json` as the file "runs/x/summary.json".
std::string refusal(const std::string& json) {
  try {
    parse_summary(json, "runs/x/summary.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(RunSummary, JsonOfAKnownRunHasTheKeysAndValues) {
  const KnownRun run;
  const std::string json = run.json();
  const Struct s = parsed(json);
  EXPECT_EQ(at(s, "scenario").string_value(), "known");
  EXPECT_EQ(at(s, "mode").string_value(), "inprocess");
  EXPECT_EQ(at(s, "dt").number_value(), run.cfg.dt());
  EXPECT_EQ(at(s, "transient_s").number_value(), 0.5);
  EXPECT_EQ(at(s, "settle_band_rad").number_value(), 0.01);
  EXPECT_EQ(at(s, "steps_expected").number_value(), 3);
  EXPECT_EQ(at(s, "steps_recorded").number_value(), 3);
  EXPECT_EQ(at(s, "samples_lost").number_value(), 0);
  EXPECT_TRUE(at(s, "complete").bool_value());
  EXPECT_EQ(at(s, "record_sha256").string_value(), "abc123");
  // Counts are JSON numbers (not strings, as a uint64 would print), doubles in 17 digits.
  EXPECT_NE(json.find("\"steps_expected\": 3,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"guard_events\": 4786"), std::string::npos) << json;
  EXPECT_NE(json.find("\"rms_error\": 0.00074632219109919094"), std::string::npos) << json;

  const auto& joints = at(s, "joints").list_value();
  ASSERT_EQ(joints.values_size(), 2);
  const Struct& j1 = joints.values(0).struct_value();
  EXPECT_EQ(at(j1, "joint").number_value(), 1);
  EXPECT_EQ(at(j1, "controller").string_value(), "neuro_pid/paper");
  EXPECT_EQ(at(j1, "rms_error").number_value(), 0.00074632219109919094);
  EXPECT_EQ(at(j1, "max_abs_error").number_value(), 0.25);
  EXPECT_EQ(at(j1, "max_abs_error_after_transient").number_value(), 0.125);
  EXPECT_EQ(at(j1, "final_abs_error").number_value(), 1e-5);
  EXPECT_EQ(at(j1, "max_abs_torque").number_value(), 123.5);
  EXPECT_EQ(at(j1, "torque_total_variation").number_value(), 244.75);
  EXPECT_EQ(at(j1, "adaptation_active_fraction").number_value(), 0.5);
  EXPECT_EQ(at(j1, "gain_max_rel_change").number_value(), 1.5e-8);
  EXPECT_EQ(at(j1, "model_rms_error").number_value(), 1.25);
  EXPECT_EQ(at(j1, "persistence_rms_error").number_value(), 2e-6);
  EXPECT_EQ(at(j1, "jacobian_sign_agreement").number_value(), 0.75);
  EXPECT_EQ(at(j1, "guard_events").number_value(), 4786);
  const Struct& j2 = joints.values(1).struct_value();
  EXPECT_EQ(at(j2, "controller").string_value(), "fixed_pid");
  EXPECT_TRUE(at(j2, "model_rms_error").has_null_value());
  EXPECT_TRUE(at(j2, "jacobian_sign_agreement").has_null_value());

  const auto& events = at(s, "events").list_value();
  ASSERT_EQ(events.values_size(), 2);
  const Struct& e1 = events.values(0).struct_value();
  EXPECT_EQ(at(e1, "t").number_value(), 2.0);
  EXPECT_EQ(at(e1, "step").number_value(), 1000);
  EXPECT_EQ(at(e1, "kind").string_value(), "payload");
  EXPECT_EQ(at(e1, "value").number_value(), 8.0);
  EXPECT_EQ(at(e1, "settle_time_s").number_value(), 0.25);
  EXPECT_TRUE(at(events.values(1).struct_value(), "settle_time_s").has_null_value());

  const auto& faults = at(s, "faults").list_value();
  ASSERT_EQ(faults.values_size(), 1);
  const Struct& f = faults.values(0).struct_value();
  EXPECT_EQ(at(f, "joint").number_value(), 2);
  EXPECT_EQ(at(f, "lost_step").number_value(), 2);
  EXPECT_EQ(at(f, "last_command_step").number_value(), 1);
  EXPECT_EQ(at(f, "detect_periods").number_value(), 1);
  EXPECT_FALSE(at(f, "scripted").bool_value());
  EXPECT_TRUE(at(f, "handover_step").has_null_value());
  EXPECT_TRUE(at(f, "live_step").has_null_value());
  EXPECT_TRUE(at(f, "handover_jump_nm").has_null_value());
}

TEST(RunSummary, AnInProcessRunHasNoneOfTheDistributedKeys) {
  const Struct s = parsed(KnownRun().json());
  EXPECT_FALSE(has(s, "rejected"));
  const Struct& t = at(s, "timing").struct_value();
  EXPECT_EQ(t.fields().size(), 2u);  // wall_time_s, steps_per_second
  EXPECT_EQ(at(t, "wall_time_s").number_value(), 0.5);
  EXPECT_EQ(at(t, "steps_per_second").number_value(), 6.0);
  // Lists are there even when empty, but processes.
  KnownRun empty;
  empty.rec.events.clear();
  empty.metrics.events.clear();
  const Struct e = parsed(empty.json());
  EXPECT_EQ(at(e, "events").list_value().values_size(), 0);
  EXPECT_EQ(at(e, "faults").list_value().values_size(), 0);
  EXPECT_FALSE(has(at(e, "timing").struct_value(), "processes"));
}

TEST(RunSummary, ADistributedRunHasTheLoopStatisticsProcessesAndRefusedCommands) {
  KnownRun run;
  run.make_distributed("freerun");
  const Struct s = parsed(run.json());
  const Struct& t = at(s, "timing").struct_value();
  EXPECT_EQ(at(t, "first_step_s").number_value(), 0.75);
  const Struct& latency = at(t, "latency_us").struct_value();
  EXPECT_EQ(at(latency, "p50").number_value(), 120);
  EXPECT_EQ(at(latency, "p99").number_value(), 340);
  EXPECT_EQ(at(latency, "p999").number_value(), 560);
  EXPECT_EQ(at(latency, "max").number_value(), 780);
  const Struct& period = at(t, "period_us").struct_value();
  EXPECT_EQ(at(period, "mean").number_value(), 2000.5);
  EXPECT_EQ(at(period, "stddev").number_value(), 12.25);
  EXPECT_EQ(at(period, "max").number_value(), 2100);
  const Struct& jitter = at(t, "jitter_us").struct_value();
  EXPECT_EQ(at(jitter, "p50").number_value(), 3);
  EXPECT_EQ(at(jitter, "max").number_value(), 110);
  EXPECT_EQ(at(t, "missed_deadlines").number_value(), 4);
  EXPECT_EQ(at(t, "soft_timeouts").number_value(), 5);
  EXPECT_EQ(at(t, "max_command_age_steps").number_value(), 2);
  const auto& processes = at(t, "processes").list_value();
  ASSERT_EQ(processes.values_size(), 2);
  const Struct& p = processes.values(1).struct_value();
  EXPECT_EQ(at(p, "participant").string_value(), "controller-1");
  EXPECT_EQ(at(p, "host").string_value(), "host-b");
  EXPECT_EQ(at(p, "pid").number_value(), 102);
  EXPECT_EQ(at(p, "startup_s").number_value(), 0.5);
  const Struct& rejected = at(s, "rejected").struct_value();
  EXPECT_EQ(rejected.fields().size(), 7u);
  EXPECT_EQ(at(rejected, "wrong_run").number_value(), 1);
  EXPECT_EQ(at(rejected, "foreign_writer").number_value(), 7);

  run.make_distributed("lockstep");  // no jitter: the plant waits for every command
  EXPECT_FALSE(has(at(parsed(run.json()), "timing").struct_value(), "jitter_us"));
}

TEST(RunSummary, RefusedCommandsHaveAFieldPerReasonOfTheGate) {
  msg::LoopStatistics stats;
  stats.rejected_wrong_run(11);
  stats.rejected_joint(12);
  stats.rejected_non_finite(13);
  stats.rejected_over_limit(14);
  stats.rejected_stale(15);
  stats.rejected_future(16);
  stats.rejected_foreign_writer(17);
  const auto reasons = plant::rejections_of(stats);
  ASSERT_EQ(reasons.size(), 7u);
  const summary::RejectedCommands r = rejected_summary(reasons);
  EXPECT_EQ(r.wrong_run(), 11u);
  EXPECT_EQ(r.joint(), 12u);
  EXPECT_EQ(r.non_finite(), 13u);
  EXPECT_EQ(r.over_limit(), 14u);
  EXPECT_EQ(r.stale(), 15u);
  EXPECT_EQ(r.future(), 16u);
  EXPECT_EQ(r.foreign_writer(), 17u);
  EXPECT_THROW(rejected_summary({{"no_such_reason", 1}}), std::logic_error);
}

TEST(RunSummary, KeysAreWrittenInTheSchemasOrder) {
  KnownRun run;  // every key present: distributed, free run, one element per list
  run.make_distributed("freerun");
  run.timing.processes.resize(1);
  run.metrics.joints.resize(1);
  run.metrics.events.resize(1);
  run.verdict.expectations.resize(1);
  run.verdict.divergence = plant::Divergence{};
  std::vector<std::string> expected;
  for (const std::string& path : summary_key_paths()) {
    std::string key = path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
    if (key.size() > 2 && key.compare(key.size() - 2, 2, "[]") == 0) key.resize(key.size() - 2);
    expected.push_back(key);
  }
  EXPECT_EQ(keys_in_order(run.json()), expected);
}

TEST(RunSummary, KeyPathsNameListsAndNestedFields) {
  const std::vector<std::string> paths = summary_key_paths();
  for (const char* p : {"scenario", "joints[]", "joints[].rms_error", "joints[].model_rms_error",
                        "events[].settle_time_s", "faults[].handover_jump_nm", "timing",
                        "timing.processes[]", "timing.processes[].host", "timing.latency_us.p50",
                        "timing.first_step_s", "rejected.foreign_writer"}) {
    EXPECT_NE(std::find(paths.begin(), paths.end(), p), paths.end()) << p;
  }
  EXPECT_EQ(std::find(paths.begin(), paths.end(), "joints"), paths.end());  // "joints[]"
}

TEST(RunSummary, WithProcessesItIsProtobufsOwnPrinting) {
  KnownRun run;
  run.make_distributed("freerun");
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string json;
  ASSERT_TRUE(google::protobuf::util::MessageToJsonString(run.summary(), &json, options).ok());
  EXPECT_EQ(run.json(), json);
}

TEST(RunSummary, RoundTripJsonMessageJson) {
  KnownRun inprocess;
  KnownRun freerun;
  freerun.make_distributed("freerun");
  for (const KnownRun* run : {&inprocess, &freerun}) {
    const std::string json = run->json();
    const summary::RunSummary back = parse_summary(json, "runs/x/summary.json");
    EXPECT_EQ(summary_json(back), json);
    EXPECT_EQ(back.SerializeAsString(), run->summary().SerializeAsString());
  }
}

TEST(RunSummary, AMissingKeyIsRefusedNamingTheFileAndTheField) {
  const std::string json = KnownRun().json();
  const std::string second_joint = json.substr(json.find("\"joint\": 2"));
  std::string no_rms = json;
  no_rms.replace(json.find("\"joint\": 2"), second_joint.size(),
                 replaced(second_joint, "\"rms_error\": 0.5,", ""));
  EXPECT_EQ(refusal(no_rms), "runs/x/summary.json: field joints[1].rms_error is missing");
  EXPECT_EQ(refusal(replaced(json, "\"complete\": true,", "")),
            "runs/x/summary.json: field complete is missing");
  EXPECT_EQ(refusal(replaced(json, "\"wall_time_s\": 0.5,", "")),
            "runs/x/summary.json: field timing.wall_time_s is missing");
  EXPECT_EQ(refusal(replaced(json, "\"settle_time_s\": 0.25", "\"x\": 0")),
            "runs/x/summary.json: field events[0].settle_time_s is missing");
  EXPECT_EQ(refusal("{}"), "runs/x/summary.json: field scenario is missing");
}

TEST(RunSummary, AWrongTypeIsRefusedNamingTheFileAndTheField) {
  const std::string json = KnownRun().json();
  EXPECT_EQ(refusal(replaced(json, "\"steps_recorded\": 3", "\"steps_recorded\": \"3\"")),
            "runs/x/summary.json: field steps_recorded: a string, expected a number");
  EXPECT_EQ(refusal(replaced(json, "\"samples_lost\": 0", "\"samples_lost\": 0.5")),
            "runs/x/summary.json: field samples_lost: invalid value 0.5 for type TYPE_UINT32");
  EXPECT_EQ(refusal(replaced(json, "\"rms_error\": 0.5", "\"rms_error\": true")),
            "runs/x/summary.json: field joints[1].rms_error: invalid value true for type "
            "TYPE_DOUBLE");
  EXPECT_EQ(refusal(replaced(json, "\"model_rms_error\": 1.25", "\"model_rms_error\": \"1.25\"")),
            "runs/x/summary.json: field joints[0].model_rms_error: a string, expected a number or "
            "null");
  EXPECT_EQ(refusal(replaced(json, "\"scenario\": \"known\"", "\"scenario\": null")),
            "runs/x/summary.json: field scenario: null, expected a string");
  EXPECT_EQ(refusal(replaced(json, "\"complete\": true", "\"complete\": null")),
            "runs/x/summary.json: field complete: null, expected a boolean");
  EXPECT_EQ(refusal(replaced(json, "\"faults\": [", "\"faults\": null, \"x\": [")),
            "runs/x/summary.json: field faults: null, expected a list");
  EXPECT_EQ(refusal("[1, 2]"), "runs/x/summary.json: a list, not an object");
  EXPECT_EQ(refusal("{\"scenario\": "),
            "runs/x/summary.json: not valid JSON: Unexpected end of string. Expected a value.");
}

TEST(RunSummary, UnknownKeysAreIgnoredAndNullInADoubleFieldReadsAsNaN) {
  const std::string json = KnownRun().json();
  const summary::RunSummary s =
      parse_summary(replaced(replaced(json, "\"rms_error\": 0.5", "\"rms_error\": null"), "{",
                             "{\"added_later\": [1, {\"a\": 2}],"),
                    "runs/x/summary.json");
  EXPECT_TRUE(std::isnan(s.joints(1).rms_error()));
  EXPECT_EQ(s.scenario(), "known");
}

// JSON has no NaN: a non-finite number is written null, as summary.json always had it (a
// diverged run's RMS), whether the field is a plain double or a nullable Value; it reads back NaN.
TEST(RunSummary, ANonFiniteDoubleIsWrittenNullAndReadsBackAsNaN) {
  KnownRun run;
  run.metrics.joints[1].rms_error = std::numeric_limits<double>::quiet_NaN();
  run.metrics.joints[1].max_abs_torque = std::numeric_limits<double>::infinity();
  run.metrics.joints[1].model_rms_error = std::numeric_limits<double>::infinity();  // a Value
  run.cfg.name = "NaN";  // a string that looks like one stays a string
  const std::string json = run.json();
  EXPECT_NE(json.find("\"rms_error\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"max_abs_torque\": null"), std::string::npos) << json;
  EXPECT_EQ(json.find("Infinity"), std::string::npos) << json;
  const summary::RunSummary s = parse_summary(json, "runs/x/summary.json");
  EXPECT_TRUE(std::isnan(s.joints(1).rms_error()));
  EXPECT_TRUE(std::isnan(s.joints(1).max_abs_torque()));
  EXPECT_TRUE(s.joints(1).model_rms_error().has_null_value());
  EXPECT_DOUBLE_EQ(s.joints(0).rms_error(), run.metrics.joints[0].rms_error);
  EXPECT_EQ(s.scenario(), "NaN");
}

TEST(RunSummary, ReadingAMissingRunDirectoryNamesTheFile) {
  try {
    read_run_summary("/nonexistent/run");
    FAIL() << "read";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "/nonexistent/run/summary.json: cannot open (is /nonexistent/run a run "
                 "directory?)");
  }
}

TEST(RunSummary, ACountBeyondTheSchemasUint32IsRefused) {
  KnownRun run;
  run.metrics.joints[0].guard_events = 1ull << 32;
  EXPECT_THROW(run.summary(), InputError);
}

TEST(RunSummary, TheVerdictHasItsStatusExitCodeReasonsChecksAndDivergence) {
  KnownRun run;
  run.verdict.status = VerdictStatus::kDiverged;
  run.verdict.problems = {"diverged: joint 2 at step 58: qdot = nan rad/s (bound 200)"};
  run.verdict.allowed = {"joint 1 lost at step 500 (scripted fault), back at step 800"};
  run.verdict.expectations = {{"max_error_after_transient_rad", 1, 0, 0.01, 0.004, true},
                              {"settle_within_s", 0, 2, 0.1, std::nullopt, false}};
  run.verdict.divergence = plant::Divergence{58, 2, true, std::nan("")};
  const std::string json = run.json();
  const Struct s = parsed(json);
  const Struct& v = at(s, "verdict").struct_value();
  EXPECT_EQ(at(v, "status").string_value(), "diverged");
  EXPECT_EQ(at(v, "exit_code").number_value(), 3);
  ASSERT_EQ(at(v, "problems").list_value().values_size(), 1);
  EXPECT_EQ(at(v, "problems").list_value().values(0).string_value(),
            "diverged: joint 2 at step 58: qdot = nan rad/s (bound 200)");
  EXPECT_EQ(at(v, "allowed").list_value().values(0).string_value(),
            "joint 1 lost at step 500 (scripted fault), back at step 800");
  const auto& checks = at(v, "expectations").list_value();
  ASSERT_EQ(checks.values_size(), 2);
  const Struct& c1 = checks.values(0).struct_value();
  EXPECT_EQ(at(c1, "name").string_value(), "max_error_after_transient_rad");
  EXPECT_EQ(at(c1, "joint").number_value(), 1);
  EXPECT_EQ(at(c1, "limit").number_value(), 0.01);
  EXPECT_EQ(at(c1, "value").number_value(), 0.004);
  EXPECT_TRUE(at(c1, "met").bool_value());
  const Struct& c2 = checks.values(1).struct_value();
  EXPECT_EQ(at(c2, "event").number_value(), 2);
  EXPECT_TRUE(at(c2, "value").has_null_value());
  EXPECT_FALSE(at(c2, "met").bool_value());
  const Struct& d = at(v, "divergence").struct_value();
  EXPECT_EQ(at(d, "joint").number_value(), 2);
  EXPECT_EQ(at(d, "step").number_value(), 58);
  EXPECT_EQ(at(d, "quantity").string_value(), "qdot");
  EXPECT_TRUE(at(d, "value").has_null_value());
  // And back: what `armloop compare` reads.
  const summary::RunSummary back = parse_summary(json, "runs/x/summary.json");
  EXPECT_EQ(back.verdict().status(), "diverged");
  EXPECT_EQ(back.verdict().problems_size(), 1);
  EXPECT_EQ(back.verdict().divergence().step(), 58u);
}

TEST(RunSummary, ASummaryWrittenBeforeVerdictsStillReads) {
  std::string json = KnownRun().json();
  const auto from = json.find("\"verdict\": {");
  const auto to = json.find("\"record_sha256\"");
  ASSERT_NE(from, std::string::npos);
  json.erase(from, to - from);
  EXPECT_EQ(refusal(json), "(accepted)");
  EXPECT_EQ(parse_summary(json, "old/summary.json").verdict().status(), "");
}

TEST(RunSummary, ComparisonTableOfTwoRuns) {
  const KnownRun a;
  KnownRun b;
  b.cfg.name = "a-scenario-name-longer-than-the-column";
  b.metrics.joints.resize(1);
  b.metrics.joints[0].rms_error = std::nan("");
  b.metrics.events.resize(1);
  b.verdict.status = VerdictStatus::kDiverged;
  const std::string table =
      comparison_table({a.summary(), b.summary()}, {"runs/known", "runs/known-longer-name"});
  // Every name in full (issue 21: they were cut at 22 characters), each column as wide as its
  // widest cell, the metric names too.
  const std::string expected =
      "run                                    runs/known                  runs/known-longer-name\n"
      "mode                                    inprocess                               inprocess\n"
      "scenario                                    known  a-scenario-name-longer-than-the-column\n"
      "controller                                      -                                       -\n"
      "verdict                                        ok                                diverged\n"
      "joint 1 rms_error                       7.463e-04                                       -\n"
      "joint 1 max_abs_error_after_transient   1.250e-01                               1.250e-01\n"
      "joint 1 final_abs_error                 1.000e-05                               1.000e-05\n"
      "joint 1 max_abs_torque                  1.235e+02                               1.235e+02\n"
      "joint 1 torque_total_variation          2.448e+02                               2.448e+02\n"
      "joint 1 adaptation_active_fraction      5.000e-01                               5.000e-01\n"
      "joint 1 gain_max_rel_change             1.500e-08                               1.500e-08\n"
      "joint 1 model_rms_error                 1.250e+00                               1.250e+00\n"
      "joint 1 persistence_rms_error           2.000e-06                               2.000e-06\n"
      "joint 1 jacobian_sign_agreement         7.500e-01                               7.500e-01\n"
      "joint 2 rms_error                       5.000e-01                                       -\n"
      "joint 2 max_abs_error_after_transient   1.250e-01                                       -\n"
      "joint 2 final_abs_error                 1.000e-05                                       -\n"
      "joint 2 max_abs_torque                  1.235e+02                                       -\n"
      "joint 2 torque_total_variation          2.448e+02                                       -\n"
      "joint 2 adaptation_active_fraction      5.000e-01                                       -\n"
      "joint 2 gain_max_rel_change             1.500e-08                                       -\n"
      "joint 2 model_rms_error                         -                                       -\n"
      "joint 2 persistence_rms_error           2.000e-06                                       -\n"
      "joint 2 jacobian_sign_agreement                 -                                       -\n"
      "event 1 settle_time_s                   2.500e-01                               2.500e-01\n"
      "event 2 settle_time_s                           -                                       -\n";
  EXPECT_EQ(table, expected);
}

}  // namespace
}  // namespace armloop::supervisor
