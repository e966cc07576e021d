// Scenario parameters declared once, in the spirit of ros2_controllers'
// generate_parameter_library: one table per scenario message (per owner, where two services share
// a message), each scalar parameter a ParamSpec with its proto field name, default (or
// "required"), bounds (open or closed ends), unit, a one-line doc and the paper's symbol and
// equation. The resolvers read the parameters through the table (ParamReader: protobuf
// reflection, the default when the file leaves the field unset, the bounds checked with one
// message format, "must be in (0, 3600] s, got 5"), and docs/scenario-parameters.md is generated
// from the same tables (write_param_markdown; a lint test keeps the committed page equal to it).
//
// The owners' tables: run_contract/run_params.h (the run's basics), plant_service/plant_params.h,
// controller_service/controller_params.h, supervisor/metrics_params.h; supervisor/scenario_params.h
// lists them all with the scenario's structural fields (lists, choices of a oneof, maps).
#pragma once

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "run_contract/field_check.h"

namespace armloop::contract {

// A bound's value: a number, or a quantity of the run, known once the scenario is read.
enum class BoundRef : std::uint8_t {
  kNumber,
  kDuration,  // the scenario's duration_s; messages and docs name it: "[0, duration_s)"
  kJoints,    // the arm's joint count; messages give its value ("1..2"), the docs write "n"
};

struct Bound {
  enum class End : std::uint8_t { kNone, kOpen, kClosed };
  End end = End::kNone;
  double value = 0.0;
  BoundRef ref = BoundRef::kNumber;
  constexpr bool any() const { return end != End::kNone; }
};

// Bounds as they read, lower then upper: {gt(0), le(3600)} is (0, 3600]; {ge(1), le(kJoints)} is
// 1..n. gt/lt are open ends, ge/le closed ones.
constexpr Bound gt(double v) { return {Bound::End::kOpen, v, BoundRef::kNumber}; }
constexpr Bound ge(double v) { return {Bound::End::kClosed, v, BoundRef::kNumber}; }
constexpr Bound lt(double v) { return {Bound::End::kOpen, v, BoundRef::kNumber}; }
constexpr Bound le(double v) { return {Bound::End::kClosed, v, BoundRef::kNumber}; }
constexpr Bound lt(BoundRef r) { return {Bound::End::kOpen, 0.0, r}; }
constexpr Bound le(BoundRef r) { return {Bound::End::kClosed, 0.0, r}; }
inline constexpr BoundRef kDuration = BoundRef::kDuration;
inline constexpr BoundRef kJoints = BoundRef::kJoints;
inline constexpr Bound kNoBound{};

struct ParamDefault {
  enum class Kind : std::uint8_t {
    kValue,     // `value` (a number; `text`, when given, is how the docs show it) or `text` (a
                // string)
    kRequired,  // the file must give it (a proto3 number without presence: its zero fails the
                // bounds; a string: it must not be empty)
    kNone,      // unset means "off"; `text` says what happens then
    kComputed,  // the resolver computes it; `text` says how
    kPreset,    // the neuro-PID variant's preset: `value` is the paper's, `text` the others'
  };
  Kind kind = Kind::kValue;
  double value = 0.0;
  const char* text = "";
};

constexpr ParamDefault dflt(double v, const char* shown = "") {
  return {ParamDefault::Kind::kValue, v, shown};
}
constexpr ParamDefault dflt_str(const char* s) { return {ParamDefault::Kind::kValue, 0.0, s}; }
constexpr ParamDefault required() { return {ParamDefault::Kind::kRequired, 0.0, ""}; }
constexpr ParamDefault none(const char* meaning) {
  return {ParamDefault::Kind::kNone, 0.0, meaning};
}
constexpr ParamDefault computed(const char* how) {
  return {ParamDefault::Kind::kComputed, 0.0, how};
}
constexpr ParamDefault preset(double paper, const char* others = "") {
  return {ParamDefault::Kind::kPreset, paper, others};
}
constexpr ParamDefault preset_str(const char* shown) {
  return {ParamDefault::Kind::kPreset, 0.0, shown};
}

// The proto field's type (checked against the descriptor by table_problems).
enum class ParamType : std::uint8_t { kDouble, kUInt32, kUInt64, kBool, kString };

struct ParamSpec {
  const char* field;  // the proto field's name (a map table: the key)
  ParamType type;
  ParamDefault def;
  Bound lo;                   // lower bound (kNoBound: none)
  Bound hi;                   // upper bound
  const char* unit;           // "s", "kg", "N·m"; "" for none
  const char* doc;            // one line; also the reason of "required (...)" for a required string
  const char* symbol = "";    // the paper's symbol: "α_u"
  const char* equation = "";  // and its equation: "eq. 16"
  const char* rule = "";      // a further rule its resolver checks by hand ("at least one step")

  constexpr bool integer() const {
    return type == ParamType::kUInt32 || type == ParamType::kUInt64;
  }
  constexpr bool number() const { return type != ParamType::kString; }
};

// The parameters of one message that one resolver reads. A message two services share has a table
// per service (Arm: the run's basics and the plant's initial payload).
struct ParamTable {
  const char* message;   // the proto message's full name: "armloop.scenario.Arm"
  const char* resolver;  // the file that reads and checks them: "run_contract/run_basics.cc"
  const ParamSpec* specs = nullptr;
  std::size_t count = 0;
  const char* map_field = nullptr;  // set: the specs are the keys of this map field

  constexpr const ParamSpec* begin() const { return specs; }
  constexpr const ParamSpec* end() const { return specs + count; }
  constexpr const ParamSpec* find(std::string_view field) const {
    for (std::size_t i = 0; i < count; ++i) {
      if (field == specs[i].field) return &specs[i];
    }
    return nullptr;
  }
  // The spec of `field`; a name the table lacks throws std::logic_error. The resolvers bind their
  // specs at namespace scope (const ParamSpec& k = t["dt"]), so a missing name stops the program
  // at start-up and every test with it. (Not in a constant expression: GCC 12 does not evaluate
  // this loop as one under -fsanitize=undefined, which checks the pointer for null.)
  constexpr const ParamSpec& operator[](std::string_view field) const {
    const ParamSpec* s = find(field);
    if (s == nullptr) throw std::logic_error("no such parameter in the table");
    return *s;
  }
};

template <std::size_t N>
constexpr ParamTable param_table(const char* message, const char* resolver,
                                 const ParamSpec (&specs)[N]) {
  return {message, resolver, specs, N, nullptr};
}
template <std::size_t N>
constexpr ParamTable map_key_table(const char* message, const char* map_field, const char* resolver,
                                   const ParamSpec (&specs)[N]) {
  return {message, resolver, specs, N, map_field};
}

// What the run quantities of the bounds are for the scenario being read (BoundRef).
struct RunLimits {
  double duration_s = std::numeric_limits<double>::quiet_NaN();
  int joints = 0;
};

// Reads the parameters of one message `msg` at `path` in the scenario ("arm",
// "controller[1].neuro_pid"; "" for the top level) by reflection. Failures are ConfigError
// "file:line: path.field: reason" through the FieldCheck: the line of the field when the file
// sets it, else the line of the element given by in_element() (a proto3 field left at zero is
// not in the file, its list element is), else the field's.
class ParamReader {
 public:
  ParamReader(const FieldCheck& check, const google::protobuf::Message& msg, std::string path,
              RunLimits limits = {});
  // `msg` is element `index` of `parent`'s list `field` ("arm.links[1]": arm, "links", 1).
  ParamReader& in_element(const google::protobuf::Message& parent, std::string field, int index);

  // The file sets it (a list: it has elements; a proto3 number without presence: it is not 0).
  bool has(const ParamSpec& spec) const;
  int size(const ParamSpec& spec) const;  // a list's length (1 for a set scalar, else 0)
  // The file's value as it is, or nullopt when it leaves the field unset. For a list: element
  // `index`.
  template <typename T>
  std::optional<T> get(const ParamSpec& spec, int index = -1) const;
  // The file's value, checked against the bounds, else the default. A required parameter left
  // unset fails ("required (doc)"; a proto3 number: its zero is checked and fails the bounds); a
  // spec whose default is none or computed throws std::logic_error (use read_optional).
  template <typename T>
  T read(const ParamSpec& spec, int index = -1) const;
  // The file's value, checked, or nullopt when unset.
  template <typename T>
  std::optional<T> read_optional(const ParamSpec& spec, int index = -1) const;
  // Checks `v` (the file's, or a value the resolver derived from it) against the spec's bounds:
  // "must be in (0, 3600] s, got 5", ">= 0 kg, got -1", "1..2, got 3", "finite, got inf".
  void check(const ParamSpec& spec, double v, int index = -1) const;
  [[noreturn]] void fail(const ParamSpec& spec, const std::string& reason, int index = -1) const;
  // "arm.links[1].length_m"; a list element: "faults.brake_damping[1]".
  std::string path_of(const ParamSpec& spec, int index = -1) const;

 private:
  const google::protobuf::FieldDescriptor& field(const ParamSpec& spec) const;

  const FieldCheck& check_;
  const google::protobuf::Message& msg_;
  std::string path_;
  RunLimits limits_;
  const google::protobuf::Message* element_parent_ = nullptr;
  std::string element_field_;
  int element_index_ = -1;
};

// The one-call form: ParamReader(check, msg, path_prefix).read<T>(spec, index); `index` picks
// an element of a list parameter (-1 for a scalar).
template <typename T>
T read_param(const FieldCheck& check, const google::protobuf::Message& msg, const ParamSpec& spec,
             const std::string& path_prefix, int index = -1) {
  return ParamReader(check, msg, path_prefix).read<T>(spec, index);
}

// The bounds as messages write them ("in (0, 3600] s", ">= 0 kg", "1..2", "in [0, duration_s)",
// "finite"; the unit is left out when a bound is duration_s), or, with `limits` null, as the
// docs do ("(0, 3600]", "1..n"; no unit). "" for a string or an unbounded integer.
std::string bounds_text(const ParamSpec& spec, const RunLimits* limits);
// The default as the docs write it: "0.002", "required", "none (no clamp)", "2e-2 (normalized)".
std::string default_text(const ParamSpec& spec);
// A number as the docs write it: 0.0005 -> "5e-4", 1e-08 -> "1e-8", 9.81 -> "9.81".
std::string doc_number(double v);

// What is wrong with `table` against its message in `pool`: an unknown message or field, a type
// that differs from the descriptor's, a lower bound above the upper, a default outside its bounds
// or of the wrong kind for the field, an integer with an open end, a required number whose zero
// passes the bounds, a name declared twice. Empty when the table is sound.
std::vector<std::string> table_problems(const ParamTable& table,
                                        const google::protobuf::DescriptorPool& pool =
                                            *google::protobuf::DescriptorPool::generated_pool());

// A field that is structure rather than a parameter (a nested message, a list of messages, the
// choices of a oneof, a map), with what it is, for the generated page.
struct StructuralField {
  const char* message;  // full name: "armloop.scenario.Scenario"
  const char* field;
  const char* note;
};

// Every field of every message reachable from `root` must be exactly one of: a parameter of a
// table (or the map field of a key table) or a structural field; returns what is not (a field in
// neither, in both, in two tables, a table or structural entry naming no reachable field).
std::vector<std::string> coverage_problems(const google::protobuf::Descriptor& root,
                                           const std::vector<ParamTable>& tables,
                                           const std::vector<StructuralField>& structure);

// Writes the Markdown page: `preamble`, then one section per message reachable from `root` (in
// the order a depth-first walk of the fields meets them) with where it appears in a scenario and
// a row per field: the parameters with type, default, bounds, unit, meaning, the paper's symbol
// and equation and the resolver; the structural fields with their note. Throws std::logic_error
// when coverage_problems or table_problems finds anything.
void write_param_markdown(std::ostream& out, const google::protobuf::Descriptor& root,
                          const std::vector<ParamTable>& tables,
                          const std::vector<StructuralField>& structure,
                          const std::string& preamble);

}  // namespace armloop::contract
