// The scenario's parameter tables (run_contract/param_table.h): every table against
// idl/scenario.proto (a renamed or retyped field fails here), every field of the scenario in a
// table or among the structural fields, the reads by reflection (the file's value, the default,
// the bounds with one message and the line of the field), and the tables' defaults and bounds
// equal to what the classes they fill assume.
#include "run_contract/param_table.h"

#include <gmock/gmock.h>
#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/wrappers.pb.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "common/errors.h"
#include "controller_service/controller_params.h"
#include "plant_service/arm_params.h"
#include "plant_service/plant_params.h"
#include "plant_service/safe_hold.h"
#include "run_contract/run_params.h"
#include "run_contract/scenario_file.h"
#include "supervisor/run_config.h"
#include "supervisor/scenario_params.h"

namespace armloop::contract {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using PT = ParamType;

std::string config_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

ScenarioSource parse(const std::string& text) { return ScenarioSource::parse(text, "t.textproto"); }

// A checker for messages that come from no file: "here" stands for the place.
const FieldCheck& nowhere() {
  static const FieldCheck check([](const google::protobuf::Message&, const std::string&, int,
                                   const std::string&) { return std::string("here"); },
                                ".");
  return check;
}

std::string joined(const std::vector<std::string>& problems) {
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  return all;
}

// ---------------------------------------------------------------------------------------------
// The tables against the proto

TEST(ParamTableTest, EveryTableMatchesItsMessageAndEveryFieldIsDeclaredOnce) {
  const auto tables = supervisor::scenario_param_tables();
  for (const ParamTable& t : tables) EXPECT_THAT(table_problems(t), IsEmpty()) << t.message;
  EXPECT_EQ(joined(coverage_problems(*scenario::Scenario::descriptor(), tables,
                                     supervisor::scenario_structural_fields())),
            "");
}

TEST(ParamTableTest, AFieldTheProtoDoesNotHaveFailsTheTableAndTheRead) {
  // As if idl/scenario.proto had renamed hold_max_s.
  static constexpr ParamSpec kRenamed[] = {
      {"hold_max", PT::kDouble, dflt(0.5), ge(0), le(3600), "s", "renamed"}};
  constexpr ParamTable renamed = param_table("armloop.scenario.Faults", "test", kRenamed);
  EXPECT_THAT(joined(table_problems(renamed)),
              HasSubstr("armloop.scenario.Faults (test): hold_max: no such field"));
  const scenario::Faults faults;
  EXPECT_THROW(ParamReader(nowhere(), faults, "faults").read<double>(kRenamed[0]),
               std::logic_error);

  static constexpr ParamSpec kNoMessage[] = {
      {"x", PT::kDouble, dflt(0), kNoBound, kNoBound, "", "x"}};
  EXPECT_THAT(joined(table_problems(param_table("armloop.scenario.Fautls", "test", kNoMessage))),
              HasSubstr("no such message"));
}

TEST(ParamTableTest, TableProblemsNameWhatIsWrong) {
  static constexpr ParamSpec kBad[] = {
      // The field is a uint32.
      {"detect_periods", PT::kDouble, dflt(3), ge(1), le(1000), "", "retyped"},
      // The default is outside the bounds.
      {"hold_max_s", PT::kDouble, dflt(5), ge(0), le(1), "s", "out"},
      // An integer's ends are closed.
      {"ramp_steps", PT::kUInt32, dflt(50), kNoBound, lt(100000), "", "open"},
      // Twice.
      {"hold_max_s", PT::kDouble, dflt(0.5), ge(0), le(1), "s", "twice"},
      // The lower bound above the upper.
      {"checkpoint_period_s", PT::kDouble, dflt(0.5), ge(2), le(1), "s", "crossed"},
  };
  const std::string problems =
      joined(table_problems(param_table("armloop.scenario.Faults", "test", kBad)));
  EXPECT_THAT(problems, HasSubstr("detect_periods: the field is a uint32, the table says double"));
  EXPECT_THAT(problems, HasSubstr("hold_max_s: the default 5 is outside the bounds"));
  EXPECT_THAT(problems, HasSubstr("ramp_steps: an integer's bounds are closed"));
  EXPECT_THAT(problems, HasSubstr("hold_max_s: declared twice"));
  EXPECT_THAT(problems, HasSubstr("checkpoint_period_s: the lower bound is not below the upper"));

  // "required" for a proto3 number without presence means its zero fails the bounds.
  static constexpr ParamSpec kZeroPasses[] = {
      {"t_s", PT::kDouble, required(), ge(0), kNoBound, "s", "zero passes"}};
  EXPECT_THAT(joined(table_problems(param_table("armloop.scenario.Fault", "test", kZeroPasses))),
              HasSubstr("t_s: required, but its zero"));
}

TEST(ParamTableTest, AFieldInNoTableOrInTwoIsNamed) {
  auto tables = supervisor::scenario_param_tables();
  const auto structure = supervisor::scenario_structural_fields();
  std::vector<ParamTable> without_measurement;
  for (const ParamTable& t : tables) {
    if (std::string(t.message) != "armloop.scenario.Measurement") without_measurement.push_back(t);
  }
  EXPECT_THAT(
      joined(coverage_problems(*scenario::Scenario::descriptor(), without_measurement, structure)),
      HasSubstr("armloop.scenario.Measurement.q_noise_rad: in no parameter table"));
  tables.push_back(plant::params::kMeasurement);
  EXPECT_THAT(joined(coverage_problems(*scenario::Scenario::descriptor(), tables, structure)),
              HasSubstr("armloop.scenario.Measurement.q_noise_rad: declared more than once"));
  std::ostringstream page;
  EXPECT_THROW(write_param_markdown(page, *scenario::Scenario::descriptor(), without_measurement,
                                    structure, ""),
               std::logic_error);
}

// ---------------------------------------------------------------------------------------------
// Reading

TEST(ParamTableTest, UnsetFieldsReadTheirDefaults) {
  const ScenarioSource src = parse("name: \"t\"\nduration_s: 1\n");
  const scenario::Scenario& s = src.proto();
  const ParamReader arm(src.check(), s.arm(), "arm", {1.0, 2});
  EXPECT_DOUBLE_EQ(arm.read<double>(params::kArm["gravity"]), 9.81);
  EXPECT_DOUBLE_EQ(arm.read<double>(params::kArm["dt"]), 0.002);
  EXPECT_EQ(arm.read<std::uint32_t>(params::kArm["payload_link"]), 0u);
  const ParamReader faults(src.check(), s.faults(), "faults");
  EXPECT_EQ(faults.read<std::uint32_t>(plant::params::kFaults["detect_periods"]), 3u);
  EXPECT_EQ(faults.read<std::string>(plant::params::kFaults["fallback"]), "brake");
  EXPECT_FALSE(faults.read_optional<double>(plant::params::kFaults["lockstep_timeout_s"]));
  EXPECT_FALSE(faults.has(plant::params::kFaults["hold_max_s"]));
  // A default that is none or computed has no value to give: the resolver supplies it.
  EXPECT_THROW(faults.read<double>(plant::params::kFaults["lockstep_timeout_s"]), std::logic_error);
  // A proto3 zero is "unset": corrupt_commands { count: 0 } is the default 1000.
  scenario::CorruptCommands corrupt;
  EXPECT_EQ(read_param<std::uint32_t>(nowhere(), corrupt, params::kCorruptCommands["count"], "c"),
            1000u);
}

TEST(ParamTableTest, SetFieldsReadByReflection) {
  const ScenarioSource src = parse(
      "name: \"t\"\nseed: 12345678901234\nduration_s: 1\narm { dt: 0.001 }\n"
      "faults { detect_periods: 7 fallback: \"zero\" brake_damping: [1.5, 2.5] }\n");
  const scenario::Scenario& s = src.proto();
  const ParamReader top(src.check(), s, "");
  EXPECT_EQ(top.read<std::uint64_t>(params::kScenario["seed"]), 12345678901234u);
  EXPECT_EQ(top.read<std::string>(params::kScenario["name"]), "t");
  EXPECT_DOUBLE_EQ(read_param<double>(src.check(), s.arm(), params::kArm["dt"], "arm"), 0.001);
  const ParamReader faults(src.check(), s.faults(), "faults");
  EXPECT_EQ(faults.read<std::uint32_t>(plant::params::kFaults["detect_periods"]), 7u);
  EXPECT_EQ(faults.read<std::string>(plant::params::kFaults["fallback"]), "zero");
  // A list: its elements by index.
  const ParamSpec& damping = plant::params::kFaults["brake_damping"];
  EXPECT_EQ(faults.size(damping), 2);
  EXPECT_DOUBLE_EQ(faults.read<double>(damping, 1), 2.5);
  EXPECT_EQ(faults.path_of(damping, 1), "faults.brake_damping[1]");
  // Reading a number as another type is a programming error.
  EXPECT_THROW(faults.read<double>(plant::params::kFaults["detect_periods"]), std::logic_error);
}

TEST(ParamTableTest, BoolFieldsWithAndWithoutPresence) {
  static constexpr ParamSpec kValue{"value", PT::kBool, dflt(1), kNoBound, kNoBound, "", "a bool"};
  google::protobuf::BoolValue flag;  // proto3: no presence, unset is false
  EXPECT_TRUE(read_param<bool>(nowhere(), flag, kValue, "flag"));  // the default
  flag.set_value(true);
  EXPECT_TRUE(read_param<bool>(nowhere(), flag, kValue, "flag"));
  static constexpr ParamSpec kDeprecated{
      "deprecated", PT::kBool, dflt(0), kNoBound, kNoBound, "", "a bool with presence"};
  google::protobuf::FieldOptions options;  // proto2: an explicit false is set
  EXPECT_FALSE(ParamReader(nowhere(), options, "o").has(kDeprecated));
  options.set_deprecated(false);
  EXPECT_TRUE(ParamReader(nowhere(), options, "o").has(kDeprecated));
  EXPECT_FALSE(read_param<bool>(nowhere(), options, kDeprecated, "o"));
  options.set_deprecated(true);
  EXPECT_TRUE(read_param<bool>(nowhere(), options, kDeprecated, "o"));
}

TEST(ParamTableTest, BoundsOpenAndClosedWithOneMessage) {
  static constexpr ParamSpec kOpenClosed{"hold_max_s", PT::kDouble, dflt(0.5), gt(0),
                                         le(1),        "s",         "(0, 1]"};
  static constexpr ParamSpec kClosedOpen{"hold_max_s", PT::kDouble, dflt(0.5), ge(0),
                                         lt(1),        "s",         "[0, 1)"};
  scenario::Faults f;
  const auto read = [&](const ParamSpec& spec, double v) {
    f.set_hold_max_s(v);
    return config_error([&] { read_param<double>(nowhere(), f, spec, "faults"); });
  };
  EXPECT_EQ(read(kOpenClosed, 0.0), "here: faults.hold_max_s: must be in (0, 1] s, got 0");
  EXPECT_EQ(read(kOpenClosed, 1.0), "(no ConfigError)");
  EXPECT_EQ(read(kOpenClosed, 1.5), "here: faults.hold_max_s: must be in (0, 1] s, got 1.5");
  EXPECT_EQ(read(kClosedOpen, 0.0), "(no ConfigError)");
  EXPECT_EQ(read(kClosedOpen, 1.0), "here: faults.hold_max_s: must be in [0, 1) s, got 1");
  EXPECT_EQ(read(kClosedOpen, std::nan("")),
            "here: faults.hold_max_s: must be in [0, 1) s, got nan");

  static constexpr ParamSpec kAtLeast{"hold_max_s", PT::kDouble, dflt(0.5), ge(0),
                                      kNoBound,     "kg",        ">= 0"};
  EXPECT_EQ(read(kAtLeast, -1.0), "here: faults.hold_max_s: must be >= 0 kg, got -1");
  static constexpr ParamSpec kFinite{"hold_max_s", PT::kDouble, dflt(0.5), kNoBound,
                                     kNoBound,     "s",         "finite"};
  EXPECT_EQ(read(kFinite, -1e300), "(no ConfigError)");
  EXPECT_EQ(read(kFinite, INFINITY), "here: faults.hold_max_s: must be finite, got inf");

  // Integers: closed ends, as ranges.
  const auto read_uint = [&](const ParamSpec& spec, std::uint32_t v) {
    f.set_detect_periods(v);
    return config_error([&] { read_param<std::uint32_t>(nowhere(), f, spec, "faults"); });
  };
  static constexpr ParamSpec kRange{"detect_periods", PT::kUInt32, dflt(3),  ge(1),
                                    le(1000),         "",          "1..1000"};
  EXPECT_EQ(read_uint(kRange, 0), "here: faults.detect_periods: must be 1..1000, got 0");
  EXPECT_EQ(read_uint(kRange, 1000), "(no ConfigError)");
  EXPECT_EQ(read_uint(kRange, 1001), "here: faults.detect_periods: must be 1..1000, got 1001");
  static constexpr ParamSpec kAtMost{"detect_periods", PT::kUInt32, dflt(3), kNoBound, le(5),
                                     "steps",          "<= 5"};
  EXPECT_EQ(read_uint(kAtMost, 6), "here: faults.detect_periods: must be <= 5 steps, got 6");
}

TEST(ParamTableTest, BoundsThatAreQuantitiesOfTheRun) {
  scenario::Fault fault;
  fault.set_t_s(2.0);
  fault.set_joint(3);
  const ParamReader rd(nowhere(), fault, "faults.script[0]", {2.0, 2});
  // duration_s is named (and carries its own unit); the joint count is given as a number.
  EXPECT_EQ(config_error([&] { rd.read<double>(params::kFault["t_s"]); }),
            "here: faults.script[0].t_s: must be in [0, duration_s), got 2");
  EXPECT_EQ(config_error([&] { rd.read<std::uint32_t>(params::kFault["joint"]); }),
            "here: faults.script[0].joint: must be 1..2, got 3");
  EXPECT_EQ(bounds_text(params::kFault["joint"], nullptr), "1..n");
  EXPECT_EQ(bounds_text(params::kFault["t_s"], nullptr), "[0, duration_s)");
  // A quantity the reader was not given is a programming error.
  const ParamReader unlimited(nowhere(), fault, "faults.script[0]");
  EXPECT_THROW(unlimited.read<double>(params::kFault["t_s"]), std::logic_error);
}

TEST(ParamTableTest, MessagesNameTheFileAndTheLineOfTheField) {
  const ScenarioSource src = parse(
      "name: \"t\"\nduration_s: 1\nfaults {\n  fallback: \"hold\"\n  hold_max_s: -1\n}\n"
      "arm {\n  links {\n    length_m: 1\n  }\n}\n");
  const scenario::Scenario& s = src.proto();
  EXPECT_EQ(config_error([&] {
              read_param<double>(src.check(), s.faults(), plant::params::kFaults["hold_max_s"],
                                 "faults");
            }),
            "t.textproto:5: faults.hold_max_s: must be in [0, 3600] s, got -1");
  // An unset field of a list's element: at the element's line, whether the reader is told the
  // element or not (the element is the enclosing message the file has).
  ParamReader link(src.check(), s.arm().links(0), "arm.links[0]");
  EXPECT_EQ(config_error([&] { link.read<double>(params::kLink["mass_kg"]); }),
            "t.textproto:8: arm.links[0].mass_kg: must be > 0 kg, got 0");
  link.in_element(s.arm(), "links", 0);
  EXPECT_EQ(config_error([&] { link.read<double>(params::kLink["mass_kg"]); }),
            "t.textproto:8: arm.links[0].mass_kg: must be > 0 kg, got 0");
  // A required string.
  const ScenarioSource unnamed = parse("duration_s: 1\n");
  EXPECT_EQ(config_error([&] {
              read_param<std::string>(unnamed.check(), unnamed.proto(), params::kScenario["name"],
                                      "");
            }),
            "t.textproto:1: name: required (the run's name)");
}

// ---------------------------------------------------------------------------------------------
// The tables' defaults and bounds against the classes they fill

// The neuro-PID's constants and scales, with where each goes in NeuroPidParams.
std::vector<const controller::params::NeuroNumber*> neuro_numbers() {
  std::vector<const controller::params::NeuroNumber*> numbers;
  for (const auto& n : controller::params::kNeuroConstants) numbers.push_back(&n);
  for (const auto& n : controller::params::kNeuroScales) numbers.push_back(&n);
  return numbers;
}

TEST(ParamTableTest, DefaultsAreTheClassesDefaults) {
  const plant::ArmParams arm;
  EXPECT_DOUBLE_EQ(params::kArm["gravity"].def.value, arm.gravity);
  EXPECT_DOUBLE_EQ(params::kArm["dt"].def.value, arm.dt);
  EXPECT_DOUBLE_EQ(params::kArm["payload_link"].def.value, arm.payload_link);
  const plant::SafeHoldParams hold;
  EXPECT_DOUBLE_EQ(plant::params::kFaults["detect_periods"].def.value,
                   static_cast<double>(hold.loss_after_steps));
  EXPECT_DOUBLE_EQ(plant::params::kFaults["ramp_steps"].def.value,
                   static_cast<double>(hold.ramp_steps));
  const supervisor::RunConfig run;
  EXPECT_DOUBLE_EQ(supervisor::params::kScenario["transient_s"].def.value, run.transient_s);
  EXPECT_DOUBLE_EQ(supervisor::params::kScenario["settle_band_rad"].def.value, run.settle_band_rad);
  EXPECT_EQ(std::llround(params::kFaults["checkpoint_period_s"].def.value / arm.dt),
            static_cast<long long>(RunBasics{}.checkpoint_period_steps));
  const controller::ControllerSpec spec;
  EXPECT_DOUBLE_EQ(controller::params::kComputedTorque["omega_rad_s"].def.value, spec.ct_omega);
}

// neuro_ff's numbers: the table's defaults are NeuroFfParams{}'s, its bounds validate()'s, and
// every number of the table goes somewhere.
TEST(ParamTableTest, TheNeuroFfDefaultsAndBoundsAreTheParams) {
  const controller::NeuroFfParams defaults;
  const auto valid = [](const controller::params::FfNumber& n, double v) {
    controller::NeuroFfParams p;
    p.*n.member = v;
    try {
      p.validate();
    } catch (const ConfigError&) {
      return false;
    }
    return true;
  };
  for (const auto& n : controller::params::kNeuroFfNumbers) {
    const ParamSpec& s = n.spec;
    EXPECT_DOUBLE_EQ(s.def.value, defaults.*n.member) << s.field;
    EXPECT_FALSE(valid(n, INFINITY)) << s.field;
    EXPECT_FALSE(valid(n, std::nan(""))) << s.field;
    for (const bool lower : {true, false}) {
      const Bound& b = lower ? s.lo : s.hi;
      if (!b.any()) continue;
      const double toward_inside = lower ? INFINITY : -INFINITY;
      EXPECT_EQ(valid(n, b.value), b.end == Bound::End::kClosed) << s.field << " " << b.value;
      EXPECT_FALSE(valid(n, std::nextafter(b.value, -toward_inside))) << s.field;
      EXPECT_TRUE(valid(n, std::nextafter(b.value, toward_inside))) << s.field;
    }
  }
  std::size_t doubles = 0;
  for (const ParamSpec& s : controller::params::kNeuroFf) doubles += s.type == PT::kDouble;
  EXPECT_EQ(std::size(controller::params::kNeuroFfNumbers), doubles);
}

// The neuro-PID's numbers default to the variant's preset: the table's value is the paper's, its
// text the normalized preset's where it differs.
TEST(ParamTableTest, TheNeuroPidPresetsAreTheTablesDefaults) {
  const controller::NeuroPidParams paper = controller::NeuroPidParams::paper();
  const controller::NeuroPidParams normalized = controller::NeuroPidParams::normalized();
  const std::vector<const controller::params::NeuroNumber*> numbers = neuro_numbers();
  for (const auto* n : numbers) {
    const ParamDefault& d = n->spec.def;
    ASSERT_EQ(d.kind, ParamDefault::Kind::kPreset) << n->spec.field;
    EXPECT_DOUBLE_EQ(paper.*n->member, d.value) << n->spec.field;
    const double other = *d.text == '\0' ? d.value : std::stod(d.text);
    EXPECT_DOUBLE_EQ(normalized.*n->member, other) << n->spec.field << ": " << d.text;
  }
  // Every number of the NeuroPid table goes somewhere.
  for (const ParamSpec& s : controller::params::kNeuroPid) {
    if (s.type != PT::kDouble) continue;
    bool bound = false;
    for (const auto& n : controller::params::kNeuroConstants) bound = bound || &n.spec == &s;
    EXPECT_TRUE(bound) << s.field << " is in no NeuroNumber";
  }
  EXPECT_EQ(std::size(controller::params::kNeuroScales), controller::params::kNeuroPidScale.count);
}

// NeuroPidParams::validate() checks the neuro-PID's numbers first (with its words, which tests
// pin); its bounds must be the tables'.
TEST(ParamTableTest, TheNeuroPidBoundsAreValidatesBounds) {
  const std::vector<const controller::params::NeuroNumber*> numbers = neuro_numbers();
  const auto valid = [](const controller::params::NeuroNumber* n, double v) {
    controller::NeuroPidParams p = controller::NeuroPidParams::paper();
    p.*n->member = v;
    try {
      p.validate();
    } catch (const ConfigError&) {
      return false;
    }
    return true;
  };
  for (const auto* n : numbers) {
    const ParamSpec& s = n->spec;
    if (*s.rule != '\0') continue;  // a relation to another number (theta_max > theta_min)
    EXPECT_FALSE(valid(n, INFINITY)) << s.field;
    EXPECT_FALSE(valid(n, std::nan(""))) << s.field;
    EXPECT_FALSE(s.hi.any()) << s.field << ": check the upper bound here too";
    if (!s.lo.any()) {
      EXPECT_TRUE(valid(n, -1e300)) << s.field;
      continue;
    }
    const double lo = s.lo.value;
    EXPECT_EQ(valid(n, lo), s.lo.end == Bound::End::kClosed) << s.field;
    EXPECT_FALSE(valid(n, std::nextafter(lo, -INFINITY))) << s.field;
    EXPECT_TRUE(valid(n, std::nextafter(lo, INFINITY))) << s.field;
  }
}

// The options' presets and choices as the table gives them are what the resolver accepts.
TEST(ParamTableTest, TheNeuroPidOptionsPresetsAndChoices) {
  const auto resolve = [](const std::string& variant, const std::string& option) {
    return supervisor::parse_scenario(
               "name: \"t\"\nduration_s: 0.1\ncontroller { neuro_pid {\n"
               "  variant: \"" +
                   variant + "\"\n" + option + "} }\n",
               "t.textproto")
        .controllers[0]
        .neuro;
  };
  const auto same = [](const controller::NeuroPidParams& a, const controller::NeuroPidParams& b) {
    return a.gain_sign == b.gain_sign && a.gain_form == b.gain_form &&
           a.hidden_rule == b.hidden_rule && a.predictor == b.predictor &&
           a.sensitivity == b.sensitivity && a.stop_rule == b.stop_rule &&
           a.takeover == b.takeover && a.normalized_units == b.normalized_units &&
           a.surface_per_step == b.surface_per_step;
  };
  const auto option = [](const std::string& key, const std::string& value) {
    return "  option { key: \"" + key + "\" value: \"" + value + "\" }\n";
  };
  for (const ParamSpec& s : controller::params::kNeuroPidOption) {
    // "literal (paper), descent (normalized)" or "freeze (both)".
    const std::string presets = s.def.text;
    for (const std::string variant : {"paper", "normalized"}) {
      std::string value;
      std::istringstream words(presets);
      for (std::string word, prev; words >> word; prev = word) {
        if (word == "(" + variant + ")," || word == "(" + variant + ")" || word == "(both)") {
          value = prev.back() == ',' ? prev.substr(0, prev.size() - 1) : prev;
        }
      }
      ASSERT_FALSE(value.empty()) << s.field << ": no " << variant << " preset in '" << presets;
      EXPECT_TRUE(same(resolve(variant, option(s.field, value)), resolve(variant, "")))
          << s.field << ": " << variant << "'s preset is not " << value;
    }
    // "paper, model_error, band or never".
    std::string choices = s.rule;
    for (auto at = choices.find(" or "); at != std::string::npos; at = choices.find(" or ")) {
      choices.replace(at, 4, ", ");
    }
    std::istringstream list(choices);
    int n = 0;
    for (std::string choice; std::getline(list, choice, ',');) {
      choice.erase(0, choice.find_first_not_of(' '));
      EXPECT_NO_THROW(resolve("paper", option(s.field, choice))) << s.field << ": " << choice;
      ++n;
    }
    EXPECT_GE(n, 2) << s.field;
  }
  EXPECT_THAT(config_error([&] { resolve("paper", option("warp", "x")); }),
              HasSubstr("unknown option 'warp' (gain_sign, gain_form, hidden_rule, predictor, "
                        "sensitivity, stop_rule, takeover, units, surface_time)"));
}

// ---------------------------------------------------------------------------------------------
// Text

TEST(ParamTableTest, NumbersAndDefaultsAsTheDocsWriteThem) {
  EXPECT_EQ(doc_number(5e-4), "5e-4");
  EXPECT_EQ(doc_number(1e-8), "1e-8");
  EXPECT_EQ(doc_number(9.81), "9.81");
  EXPECT_EQ(doc_number(0.002), "0.002");
  EXPECT_EQ(doc_number(1e6), "1e6");
  EXPECT_EQ(doc_number(100000), "100000");
  EXPECT_EQ(doc_number(-0.5), "-0.5");
  EXPECT_EQ(default_text(params::kScenario["duration_s"]), "required");
  EXPECT_EQ(default_text(params::kScenario["torque_limit"]), "none (no clamp)");
  EXPECT_EQ(default_text(plant::params::kFaults["fallback"]), "`\"brake\"`");
  EXPECT_EQ(default_text(controller::params::kNeuroPid["alpha_u"]),
            "0.008 (paper), 0.02 (normalized)");
  EXPECT_EQ(bounds_text(params::kScenario["duration_s"], nullptr), "(0, 3600]");
  const RunLimits limits{1.0, 2};
  EXPECT_EQ(bounds_text(params::kScenario["duration_s"], &limits), "in (0, 3600] s");
  EXPECT_EQ(bounds_text(controller::params::kPidGains["k1"], nullptr), "finite");
}

TEST(ParamTableTest, ThePageHasARowPerField) {
  std::ostringstream page;
  supervisor::write_scenario_parameters(page);
  const std::string md = page.str();
  EXPECT_THAT(md, HasSubstr("| `duration_s` | double | required | (0, 3600]; at least one step; "
                            "steps × joints at most 4 000 000 (what the record holds) | "
                            "s | run length; steps = round(duration_s / dt) |  | "
                            "run_contract/run_basics.cc |"));
  EXPECT_THAT(md, HasSubstr("| `alpha_u` | optional double | 0.008 (paper), 0.02 (normalized) | "
                            "> 0 |  | learning rate of the PID gains | α_u, eq. 16 |"));
  EXPECT_THAT(
      md, HasSubstr("At `controller[].fixed_pid.gains`, `controller[].neuro_pid.initial_gains`, "
                    "`controller[].neuro_ff.gains`."));
  EXPECT_THAT(md, HasSubstr("| `scale[\"theta_min\"]` | double | -0.5 |"));
  EXPECT_THAT(md, HasSubstr("| `links` | repeated Link |"));
  EXPECT_THAT(md, HasSubstr("\\|u\\| clamp"));  // a | in a cell is escaped
}

}  // namespace
}  // namespace armloop::contract
