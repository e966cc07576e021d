// Weight checkpoints read back: only a regular file of bounded size (a FIFO or /dev/zero named by
// load_weights once hung or crashed a run), syntax errors at the checkpoint's file:line:column,
// and every error of a scenario's checkpoint at the scenario's line of load_weights, before any
// process starts (read_checkpoints).
#include "controller_service/weights_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/errors.h"
#include "controller_service/controller_setup.h"

namespace armloop::controller {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class WeightsIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test process: ctest runs the cases of this fixture in parallel.
    dir_ = ::testing::TempDir() + "armloop-weights-io-test-" + std::to_string(::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A scenario in the temp folder whose joints load `weights` (relative to it).
  std::string scenario(const std::string& weights) const {
    const std::string path = dir_ + "/s.textproto";
    std::ofstream(path) << "name: \"t\"\nduration_s: 1\n"
                        << "controller { joint: 0 neuro_pid { variant: \"paper\"\n"
                        << "  load_weights: \"" << weights << "\" } }\n";
    return path;
  }
  template <typename F>
  static std::string error_of(F f) {
    try {
      f();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
  // read_checkpoints of the scenario at `path`, as the launcher calls it before starting.
  static void read_all(const std::string& path) {
    const auto src = contract::ScenarioSource::parse(contract::read_scenario_text(path), path);
    const contract::RunBasics b = contract::resolve_basics(src);
    read_checkpoints(b, resolve_controllers(src, b));
  }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ + "/" + name) << text;
  }

  std::string dir_;
};

TEST_F(WeightsIoTest, ACheckpointWrittenIsReadBackWhole) {
  const std::string path = scenario("w.textproto");
  const auto src = contract::ScenarioSource::parse(contract::read_scenario_text(path), path);
  const contract::RunBasics b = contract::resolve_basics(src);
  const auto specs = resolve_controllers(src, b);
  auto fresh = specs[0];
  fresh.load_weights.clear();
  const auto c = build_controller(b, fresh, 0);
  const auto& pid = dynamic_cast<const NeuroPid&>(*c);
  write("w.textproto", format_weights(pid, 1, "t"));
  EXPECT_EQ(read_checkpoints(b, specs)[0], format_weights(pid, 1, "t"));
  EXPECT_EQ(load_weights(dir_ + "/w.textproto", pid).phi.w1, pid.learned().phi.w1);
}

TEST_F(WeightsIoTest, OnlyARegularFileOfBoundedSizeIsRead) {
  const std::string fifo = dir_ + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(error_of([&] { read_weights_text(fifo); }),
              HasSubstr(fifo + ": a FIFO, not a regular file"));
  EXPECT_THAT(error_of([&] { read_weights_text("/dev/zero"); }),
              HasSubstr("/dev/zero: a character device, not a regular file"));
  const std::string huge = dir_ + "/huge.textproto";
  write("huge.textproto", "");
  fs::resize_file(huge, std::uintmax_t{8} << 30);  // sparse: 8 GiB, nothing written
  EXPECT_THAT(error_of([&] { read_weights_text(huge); }),
              HasSubstr(huge + ": 8589934592 bytes, more than the 1 MiB a weight checkpoint"));
  EXPECT_THAT(error_of([&] { read_weights_text(dir_ + "/none"); }), HasSubstr("cannot open"));
}

TEST_F(WeightsIoTest, EveryBadCheckpointIsNamedAtTheScenariosLineAndItsOwn) {
  // The scenario names the file on its line 4.
  const std::string at = dir_ + "/s.textproto:4: controller[0].neuro_pid.load_weights: ";
  EXPECT_THAT(error_of([&] { read_all(scenario("/dev/zero")); }),
              HasSubstr(at + "/dev/zero: a character device, not a regular file"));
  write("bad.textproto", "variant: \"paper\"\nphi_w1: [1,\n  oops ]\n");
  EXPECT_THAT(error_of([&] { read_all(scenario("bad.textproto")); }),
              HasSubstr(at + dir_ + "/bad.textproto:3:3: Expected double, got: oops"));
  write("short.textproto", "variant: \"paper\"\nphi_w1: [1, 2]\n");
  EXPECT_THAT(error_of([&] { read_all(scenario("short.textproto")); }),
              HasSubstr(at + dir_ + "/short.textproto: phi_w1 has 2 values, expected"));
  write("other.textproto", "variant: \"normalized\"\n");
  EXPECT_THAT(error_of([&] { read_all(scenario("other.textproto")); }),
              HasSubstr("weights of variant 'normalized', the controller is 'paper'"));
  // ConfigError: bad input, exit 2.
  EXPECT_THROW(read_all(scenario("/dev/zero")), ConfigError);
}

// neuro_ff's model goes through the same file: what one run learned and saved, the next starts
// from, whole (the generalization scenario starts from nominal's model); a checkpoint of another
// size or kind is refused at the scenario's line.
TEST_F(WeightsIoTest, ANeuroFfModelIsSavedAndStartedFromWhole) {
  const std::string path = dir_ + "/ff.textproto";
  std::ofstream(path) << "name: \"t\"\nduration_s: 1\n"
                      << "controller { joint: 0 neuro_ff {\n"
                      << "  load_weights: \"m-{joint}.textproto\" } }\n";
  const auto src = contract::ScenarioSource::parse(contract::read_scenario_text(path), path);
  const contract::RunBasics b = contract::resolve_basics(src);
  const auto specs = resolve_controllers(src, b);
  ASSERT_EQ(specs[1].load_weights, dir_ + "/m-2.textproto");
  // A model that has learned something: a few steps on a moving reference.
  auto fresh = specs[1];
  fresh.load_weights.clear();
  auto learner = build_controller(b, fresh, 1);
  ArmSignals arm;
  arm.q = arm.qdot = arm.q_d = arm.qdot_d = arm.qddot_d = JointVector::Zero(2);
  for (std::uint64_t k = 0; k < 50; ++k) {
    arm.q_d[1] = 0.01 * static_cast<double>(k);
    arm.qdot_d[1] = 5.0;
    arm.qddot_d[1] = 1.0;
    JointInput in;
    in.step = k;
    in.q = arm.q_d[1] + 0.001;
    in.qdot = 4.0 + 0.01 * static_cast<double>(k);
    in.q_d = arm.q_d[1];
    in.q_d_next = arm.q_d[1] + 0.01;
    in.arm = &arm;
    learner->step(in);
  }
  const auto& learned = dynamic_cast<const NeuroFf&>(*learner);
  ASSERT_NE(learned.model().gain(), 1.0);
  write("m-2.textproto", format_weights(learned, 2, "t"));
  const auto resumed = build_controller(b, specs[1], 1);
  const auto& model = dynamic_cast<const NeuroFf&>(*resumed).model();
  EXPECT_EQ(model.hidden_weights(), learned.model().hidden_weights());
  EXPECT_EQ(model.output_weights(), learned.model().output_weights());
  EXPECT_EQ(model.gain(), learned.model().gain());

  const std::string at = path + ":4: controller[0].neuro_ff.load_weights: ";
  write("m-1.textproto", "variant: \"paper\"\n");
  EXPECT_THAT(error_of([&] { read_all(path); }),
              HasSubstr(at + dir_ +
                        "/m-1.textproto: weights of variant 'paper', the controller "
                        "is 'neuro_ff'"));
  write("m-1.textproto", "variant: \"neuro_ff\"\nmodel_inputs: 7\n");
  EXPECT_THAT(error_of([&] { read_all(path); }), HasSubstr("a model of 7 inputs"));
  // With adaptive feedback the neuro-PID's learned gains and weights travel beside the model.
  {
    auto adaptive_spec = fresh;
    adaptive_spec.ff.adaptive_feedback = true;
    auto adaptive = build_controller(b, adaptive_spec, 1);
    for (std::uint64_t k = 0; k < 50; ++k) {
      arm.q_d[1] = 0.01 * static_cast<double>(k);
      JointInput in;
      in.step = k;
      in.q = arm.q_d[1] + 0.001;
      in.qdot = 4.0;
      in.q_d = arm.q_d[1];
      in.q_d_next = arm.q_d[1] + 0.01;
      in.arm = &arm;
      adaptive->step(in);
    }
    const auto& ad = dynamic_cast<const NeuroFf&>(*adaptive);
    ASSERT_NE(ad.adaptive_feedback()->learned().gains, adaptive_spec.ff.gains);
    const std::string ad_text = format_weights(ad, 2, "t");
    EXPECT_NE(ad_text.find("variant: \"neuro_ff/adaptive\""), std::string::npos);
    auto again = build_controller(b, adaptive_spec, 1);
    auto& resumed_ad = dynamic_cast<NeuroFf&>(*again);
    parse_ff_weights(ad_text, "m.textproto", resumed_ad);
    EXPECT_EQ(resumed_ad.adaptive_feedback()->learned().gains,
              ad.adaptive_feedback()->learned().gains);
    EXPECT_EQ(resumed_ad.adaptive_feedback()->learned().phi.w1,
              ad.adaptive_feedback()->learned().phi.w1);
    EXPECT_EQ(resumed_ad.model().gain(), ad.model().gain());
    // A fixed-feedback checkpoint does not fit an adaptive controller (its gains are not in it).
    EXPECT_THAT(
        error_of([&] { parse_ff_weights(format_weights(learned, 2, "t"), "m", resumed_ad); }),
        HasSubstr("weights of variant 'neuro_ff', the controller is 'neuro_ff/adaptive'"));
  }

  std::string text = format_weights(learned, 1, "t");
  text.replace(text.find("input_gain: "), std::string("input_gain: ").size(), "input_gain: 9");
  write("m-1.textproto", text);
  EXPECT_THAT(error_of([&] { read_all(path); }), HasSubstr("outside [gain_min, gain_max]"));
}

}  // namespace
}  // namespace armloop::controller
