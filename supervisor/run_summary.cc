#include "supervisor/run_summary.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/type.pb.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/type_resolver.h>
#include <google/protobuf/util/type_resolver_util.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/errors.h"

namespace armloop::supervisor {
namespace {

namespace pb = google::protobuf;
using pb::FieldDescriptor;
using pb::Value;

// --- struct -> message helpers ------------------------------------------------------------------

void set_number(Value& v, std::optional<double> x) {
  if (x && std::isfinite(*x)) {
    v.set_number_value(*x);
  } else {
    v.set_null_value(pb::NULL_VALUE);
  }
}
void set_step(Value& v, const std::optional<std::uint64_t>& step) {
  set_number(v, step ? std::optional<double>(static_cast<double>(*step)) : std::nullopt);
}

// Counts are uint32 in the schema (JSON numbers; a uint64 prints as a string).
std::uint32_t u32(std::uint64_t n, const char* field) {
  if (n > std::numeric_limits<std::uint32_t>::max()) {
    throw InputError("summary.json: " + std::string(field) + " = " + std::to_string(n) +
                     " does not fit the schema's uint32");
  }
  return static_cast<std::uint32_t>(n);
}

// --- printing -----------------------------------------------------------------------------------

constexpr const char* kTypeUrlPrefix = "type.googleapis.com";

std::string type_url(const pb::Descriptor* d) {
  return std::string(kTypeUrlPrefix) + "/" + d->full_name();
}

// The one list that is absent when empty (distributed runs only); the printer writes every other
// empty list as [].
const FieldDescriptor* processes_field() {
  return summary::TimingSummary::descriptor()->FindFieldByNumber(
      summary::TimingSummary::kProcessesFieldNumber);
}

// Fields a summary written before them lacks, read as empty: the verdict (its status "" shows as
// "-" in `armloop compare`) and an event's left_band.
bool added_later(const FieldDescriptor* f) {
  return f == summary::RunSummary::descriptor()->FindFieldByNumber(
                  summary::RunSummary::kVerdictFieldNumber) ||
         f == summary::EventSummary::descriptor()->FindFieldByNumber(
                  summary::EventSummary::kLeftBandFieldNumber);
}

// The generated types as protobuf's JSON printer sees them (what MessageToJsonString uses), less
// the `hidden` fields. always_print_primitive_fields writes an empty repeated field as [] and has
// no per-field exception: a list that must be absent when empty is hidden from its type instead.
class TypesWithout : public pb::util::TypeResolver {
 public:
  explicit TypesWithout(std::vector<const FieldDescriptor*> hidden)
      : hidden_(std::move(hidden)),
        base_(pb::util::NewTypeResolverForDescriptorPool(kTypeUrlPrefix,
                                                         pb::DescriptorPool::generated_pool())) {}

  pb::util::Status ResolveMessageType(const std::string& url, pb::Type* type) override {
    pb::util::Status status = base_->ResolveMessageType(url, type);
    if (!status.ok()) return status;
    for (const FieldDescriptor* f : hidden_) {
      if (url != type_url(f->containing_type())) continue;
      auto& fields = *type->mutable_fields();
      for (int i = 0; i < fields.size(); ++i) {
        if (fields.Get(i).number() == f->number()) {
          fields.DeleteSubrange(i, 1);
          break;
        }
      }
    }
    return status;
  }
  pb::util::Status ResolveEnumType(const std::string& url, pb::Enum* type) override {
    return base_->ResolveEnumType(url, type);
  }

 private:
  std::vector<const FieldDescriptor*> hidden_;
  std::unique_ptr<pb::util::TypeResolver> base_;
};

// --- reading ------------------------------------------------------------------------------------

// "(joints[1].rms_error): invalid value ..." -> "field joints[1].rms_error: invalid value ..."
std::string parse_error(const std::string& path, const std::string& message) {
  std::string m = message.substr(0, message.find('\n'));
  if (!m.empty() && m[0] == '(') {
    const std::size_t close = m.find("): ");
    if (close != std::string::npos) {
      m = "field " + m.substr(1, close - 1) + ": " + m.substr(close + 3);
    }
  }
  return path + ": " + m;
}

const char* kind_name(const Value& v) {
  switch (v.kind_case()) {
    case Value::kNullValue:
      return "null";
    case Value::kNumberValue:
      return "a number";
    case Value::kStringValue:
      return "a string";
    case Value::kBoolValue:
      return "a boolean";
    case Value::kStructValue:
      return "an object";
    case Value::kListValue:
      return "a list";
    case Value::KIND_NOT_SET:
      break;
  }
  return "nothing";
}

// How the JSON printer writes a non-finite double.
bool is_non_finite(const Value& v) {
  return v.has_string_value() && (v.string_value() == "NaN" || v.string_value() == "Infinity" ||
                                  v.string_value() == "-Infinity");
}

// What JsonStringToMessage lets pass: a key the schema requires missing, a JSON value of another
// kind than the field's (null for a string, bool or count; "3" for a count; anything but a
// number or null in a Value field). Null in a double field becomes NaN in `m`.
void check_fields(const pb::Struct& json, pb::Message& m, const std::string& where,
                  const std::string& path) {
  const pb::Descriptor* d = m.GetDescriptor();
  const pb::Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    const std::string at = where.empty() ? f->name() : where + "." + f->name();
    const auto it = json.fields().find(f->name());
    if (it == json.fields().end()) {
      if (f->has_optional_keyword() || f == processes_field() || added_later(f)) continue;
      throw InputError(path + ": field " + at + " is missing");
    }
    const Value& v = it->second;
    const auto wrong = [&](const char* expected) {
      return InputError(path + ": field " + at + ": " + kind_name(v) + ", expected " + expected);
    };
    if (f->message_type() == Value::descriptor()) {
      if (!v.has_number_value() && !v.has_null_value()) throw wrong("a number or null");
    } else if (f->is_repeated()) {  // lists of objects, and of strings (verdict.problems)
      if (!v.has_list_value()) throw wrong("a list");
      for (int k = 0; k < v.list_value().values_size(); ++k) {
        const Value& e = v.list_value().values(k);
        const std::string ek = at + "[" + std::to_string(k) + "]";
        if (f->cpp_type() == FieldDescriptor::CPPTYPE_STRING) {
          if (!e.has_string_value()) {
            throw InputError(path + ": field " + ek + ": " + kind_name(e) + ", expected a string");
          }
          continue;
        }
        if (!e.has_struct_value()) {
          throw InputError(path + ": field " + ek + ": " + kind_name(e) + ", expected an object");
        }
        check_fields(e.struct_value(), *r->MutableRepeatedMessage(&m, f, k), ek, path);
      }
    } else if (f->message_type() != nullptr) {
      if (!v.has_struct_value()) throw wrong("an object");
      check_fields(v.struct_value(), *r->MutableMessage(&m, f), at, path);
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_STRING) {
      if (!v.has_string_value()) throw wrong("a string");
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_BOOL) {
      if (!v.has_bool_value()) throw wrong("a boolean");
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE && v.has_null_value()) {
      r->SetDouble(&m, f, std::numeric_limits<double>::quiet_NaN());
    } else if (!v.has_number_value() &&
               !(f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE && is_non_finite(v))) {
      throw wrong("a number");  // protobuf's parser takes "3" for a count too
    }
  }
}

void add_key_paths(const pb::Descriptor* d, const std::string& prefix,
                   std::vector<std::string>& out) {
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    const pb::Descriptor* type = f->message_type();
    if (type == nullptr || type == Value::descriptor()) {
      out.push_back(prefix + f->name());
    } else {
      const std::string key = prefix + f->name() + (f->is_repeated() ? "[]" : "");
      out.push_back(key);
      add_key_paths(type, key + ".", out);
    }
  }
}

// --- armloop compare ----------------------------------------------------------------------------

// The joint metrics the table shows, in its order.
constexpr int kComparedJointFields[] = {
    summary::JointSummary::kRmsErrorFieldNumber,
    summary::JointSummary::kMaxAbsErrorAfterTransientFieldNumber,
    summary::JointSummary::kFinalAbsErrorFieldNumber,
    summary::JointSummary::kMaxAbsTorqueFieldNumber,
    summary::JointSummary::kTorqueTotalVariationFieldNumber,
    summary::JointSummary::kAdaptationActiveFractionFieldNumber,
    summary::JointSummary::kGainMaxRelChangeFieldNumber,
    summary::JointSummary::kModelRmsErrorFieldNumber,
    summary::JointSummary::kPersistenceRmsErrorFieldNumber,
    summary::JointSummary::kJacobianSignAgreementFieldNumber,
};

// A double or Value field as "%.3e"; "-" if null or not finite.
std::string cell(const pb::Message& m, const FieldDescriptor* f) {
  const pb::Reflection* r = m.GetReflection();
  double v = 0;
  if (f->type() == FieldDescriptor::TYPE_DOUBLE) {
    v = r->GetDouble(m, f);
  } else {
    const auto& x = static_cast<const Value&>(r->GetMessage(m, f));
    if (!x.has_number_value()) return "-";
    v = x.number_value();
  }
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

// printf's "%-Ns" and " %Ns".
std::string or_dash(const std::string& s) { return s.empty() ? "-" : s; }

std::string left(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

}  // namespace

// --- struct -> message --------------------------------------------------------------------------

summary::JointSummary joint_summary(const JointMetrics& j, const std::string& controller) {
  summary::JointSummary s;
  s.set_joint(static_cast<std::uint32_t>(j.joint));
  s.set_controller(controller);
  s.set_rms_error(j.rms_error);
  s.set_max_abs_error(j.max_abs_error);
  s.set_max_abs_error_after_transient(j.max_abs_error_after_transient);
  s.set_final_abs_error(j.final_abs_error);
  s.set_max_abs_torque(j.max_abs_torque);
  s.set_torque_total_variation(j.torque_total_variation);
  s.set_adaptation_active_fraction(j.adaptation_active_fraction);
  s.set_gain_max_rel_change(j.gain_max_rel_change);
  s.set_persistence_rms_error(j.persistence_rms_error);
  s.set_guard_events(u32(j.guard_events, "joints[].guard_events"));
  set_number(*s.mutable_model_rms_error(), j.model_rms_error);
  set_number(*s.mutable_jacobian_sign_agreement(), j.jacobian_sign_agreement);
  return s;
}

summary::EventSummary event_summary(const EventMetrics& e) {
  summary::EventSummary s;
  s.set_t(e.t);
  s.set_step(u32(e.step, "events[].step"));
  s.set_kind(e.kind);
  s.set_value(e.value);
  s.set_left_band(e.left_band);
  set_number(*s.mutable_settle_time_s(), e.settle_time_s);
  return s;
}

summary::VerdictSummary verdict_summary(const Verdict& v) {
  summary::VerdictSummary s;
  s.set_status(verdict_name(v.status));
  s.set_exit_code(static_cast<std::uint32_t>(verdict_exit_code(v.status)));
  for (const std::string& p : v.problems) s.add_problems(p);
  for (const std::string& a : v.allowed) s.add_allowed(a);
  for (const ExpectationCheck& c : v.expectations) {
    summary::ExpectationSummary& x = *s.add_expectations();
    x.set_name(c.name);
    x.set_joint(static_cast<std::uint32_t>(c.joint));
    x.set_event(static_cast<std::uint32_t>(c.event));
    x.set_limit(c.limit);
    x.set_met(c.met);
    set_number(*x.mutable_value(), c.value);
  }
  if (v.divergence) {
    summary::DivergenceSummary& d = *s.mutable_divergence();
    d.set_joint(static_cast<std::uint32_t>(v.divergence->joint));
    d.set_step(u32(v.divergence->step, "verdict.divergence.step"));
    d.set_quantity(v.divergence->quantity());
    set_number(*d.mutable_value(), v.divergence->value);
  }
  return s;
}

void add_metrics(const RunMetrics& m, const std::vector<std::string>& labels,
                 summary::RunSummary& s) {
  for (const JointMetrics& j : m.joints) {
    *s.add_joints() = joint_summary(j, labels.at(static_cast<std::size_t>(j.joint - 1)));
  }
  for (const EventMetrics& e : m.events) *s.add_events() = event_summary(e);
}

summary::FaultSummary fault_summary(const FaultEntry& f) {
  summary::FaultSummary s;
  s.set_joint(static_cast<std::uint32_t>(f.joint));
  s.set_lost_step(u32(f.lost_step, "faults[].lost_step"));
  s.set_last_command_step(u32(f.last_command_step, "faults[].last_command_step"));
  s.set_detect_periods(u32(f.detect_periods(), "faults[].detect_periods"));
  s.set_scripted(f.scripted);
  set_step(*s.mutable_handover_step(), f.handover_step);
  set_step(*s.mutable_live_step(), f.live_step);
  set_number(*s.mutable_handover_jump_nm(), f.handover_jump);
  return s;
}

summary::ProcessSummary process_summary(const ProcessInfo& p) {
  summary::ProcessSummary s;
  s.set_participant(p.participant);
  s.set_host(p.host);
  s.set_pid(p.pid);
  s.set_startup_s(p.startup_s);
  return s;
}

void add_loop_timing(const LoopTiming& l, bool freerun, summary::TimingSummary& t) {
  summary::Quantiles& latency = *t.mutable_latency_us();
  latency.set_p50(l.latency_p50_us);
  latency.set_p99(l.latency_p99_us);
  latency.set_p999(l.latency_p999_us);
  latency.set_max(l.latency_max_us);
  summary::PeriodSummary& period = *t.mutable_period_us();
  period.set_mean(l.period_mean_us);
  period.set_stddev(l.period_stddev_us);
  period.set_max(l.period_max_us);
  if (freerun) {
    summary::Quantiles& jitter = *t.mutable_jitter_us();
    jitter.set_p50(l.jitter_p50_us);
    jitter.set_p99(l.jitter_p99_us);
    jitter.set_p999(l.jitter_p999_us);
    jitter.set_max(l.jitter_max_us);
  }
  t.set_missed_deadlines(u32(l.missed_deadlines, "timing.missed_deadlines"));
  t.set_soft_timeouts(u32(l.soft_timeouts, "timing.soft_timeouts"));
  t.set_max_command_age_steps(u32(l.max_command_age_steps, "timing.max_command_age_steps"));
}

summary::TimingSummary timing_summary(const RunTiming& t, const std::string& mode) {
  summary::TimingSummary s;
  s.set_wall_time_s(t.wall_time_s);
  s.set_steps_per_second(t.steps_per_second);
  for (const ProcessInfo& p : t.processes) *s.add_processes() = process_summary(p);
  if (t.loop) add_loop_timing(*t.loop, mode == "freerun", s);
  if (t.first_step_s) s.set_first_step_s(*t.first_step_s);
  return s;
}

summary::RejectedCommands rejected_summary(
    const std::vector<std::pair<std::string, std::uint64_t>>& rejected) {
  summary::RejectedCommands s;
  for (const auto& [reason, n] : rejected) {
    const FieldDescriptor* f = s.GetDescriptor()->FindFieldByName(reason);
    if (f == nullptr || f->type() != FieldDescriptor::TYPE_UINT32) {
      throw std::logic_error("idl/summary.proto: RejectedCommands has no field '" + reason + "'");
    }
    s.GetReflection()->SetUInt32(&s, f, u32(n, "rejected"));
  }
  return s;
}

summary::RunSummary run_summary(const RunConfig& cfg, const std::string& mode, const RunRecord& rec,
                                const RunMetrics& metrics, const RunTiming& timing,
                                const Verdict& verdict, const std::string& record_sha256) {
  summary::RunSummary s;
  s.set_scenario(cfg.name);
  s.set_mode(mode);
  s.set_controller(cfg.controller_label());
  s.set_dt(cfg.dt());
  s.set_transient_s(cfg.transient_s);
  s.set_settle_band_rad(cfg.settle_band_rad);
  s.set_steps_expected(u32(rec.steps_expected, "steps_expected"));
  s.set_steps_recorded(u32(rec.steps_recorded(), "steps_recorded"));
  s.set_samples_lost(u32(rec.samples_lost, "samples_lost"));
  s.set_complete(rec.samples_lost == 0 && rec.steps_recorded() == rec.steps_expected);
  *s.mutable_verdict() = verdict_summary(verdict);
  s.set_record_sha256(record_sha256);
  add_metrics(metrics, rec.controller, s);
  for (const FaultEntry& f : fault_entries(cfg, rec)) *s.add_faults() = fault_summary(f);
  *s.mutable_timing() = timing_summary(timing, mode);
  if (!rec.rejected.empty()) *s.mutable_rejected() = rejected_summary(rec.rejected);
  return s;
}

// --- the file -----------------------------------------------------------------------------------

namespace {

void add_double_fields(const pb::Descriptor* d, std::set<std::string>& out) {
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) out.insert(f->name());
    if (f->message_type() != nullptr && f->message_type() != Value::descriptor()) {
      add_double_fields(f->message_type(), out);
    }
  }
}

// JSON has no NaN: the printer writes a non-finite double as the string "NaN", "Infinity" or
// "-Infinity", which a script reading the number cannot use. The schema's doubles are written
// null instead, as summary.json always had them (a diverged run's RMS, an incomplete run's
// torque variation); parse_summary reads null back as NaN. Only the keys of double fields are
// touched (no string field of the schema shares a name with one). (Plain string search: GCC 12
// warns inside std::regex under the sanitizers.)
std::string non_finite_as_null(std::string json) {
  static const std::vector<std::string> keys = [] {
    std::set<std::string> names;
    add_double_fields(summary::RunSummary::descriptor(), names);
    std::vector<std::string> out;
    for (const std::string& n : names) out.push_back("\"" + n + "\": ");
    return out;
  }();
  for (const char* printed : {"\"NaN\"", "\"Infinity\"", "\"-Infinity\""}) {
    for (const std::string& key : keys) {
      const std::string from = key + printed, to = key + "null";
      for (auto at = json.find(from); at != std::string::npos;
           at = json.find(from, at + to.size())) {
        json.replace(at, from.size(), to);
      }
    }
  }
  return json;
}

}  // namespace

std::string summary_json(const summary::RunSummary& s) {
  std::vector<const FieldDescriptor*> hidden;
  if (s.timing().processes().empty()) hidden.push_back(processes_field());
  TypesWithout types(hidden);
  pb::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string json;
  const pb::util::Status status = pb::util::BinaryToJsonString(
      &types, type_url(s.GetDescriptor()), s.SerializeAsString(), &json, options);
  if (!status.ok()) throw InputError("summary.json: cannot encode: " + status.ToString());
  return non_finite_as_null(json);
}

summary::RunSummary parse_summary(const std::string& json, const std::string& path) {
  pb::Value any;
  pb::util::Status status = pb::util::JsonStringToMessage(json, &any);
  if (!status.ok())
    throw InputError(parse_error(path, "not valid JSON: " + std::string(status.message())));
  if (!any.has_struct_value()) throw InputError(path + ": " + kind_name(any) + ", not an object");
  summary::RunSummary s;
  pb::util::JsonParseOptions options;
  options.ignore_unknown_fields = true;
  status = pb::util::JsonStringToMessage(json, &s, options);
  if (!status.ok()) throw InputError(parse_error(path, std::string(status.message())));
  check_fields(any.struct_value(), s, "", path);
  return s;
}

summary::RunSummary read_run_summary(const std::string& run_dir) {
  const std::string path = run_dir + "/summary.json";
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open (is " + run_dir + " a run directory?)");
  std::stringstream text;
  text << in.rdbuf();
  return parse_summary(text.str(), path);
}

std::vector<std::string> summary_key_paths() {
  std::vector<std::string> out;
  add_key_paths(summary::RunSummary::descriptor(), "", out);
  return out;
}

std::string comparison_table(const std::vector<summary::RunSummary>& runs,
                             const std::vector<std::string>& labels) {
  // Rows of cells first, then every column as wide as its widest cell: no name is cut (issue 21:
  // three runs of one scenario read "payload:neuro_pid/pape" three times).
  std::vector<std::vector<std::string>> rows;
  const auto add = [&](const std::string& name, auto&& cell_of) {
    std::vector<std::string> row{name};
    for (std::size_t r = 0; r < runs.size(); ++r) row.push_back(cell_of(r));
    rows.push_back(std::move(row));
  };
  add("run", [&](std::size_t r) {
    return r < labels.size() ? labels[r] : "run " + std::to_string(r + 1);
  });
  add("mode", [&](std::size_t r) { return or_dash(runs[r].mode()); });
  add("scenario", [&](std::size_t r) { return or_dash(runs[r].scenario()); });
  add("controller", [&](std::size_t r) { return or_dash(runs[r].controller()); });
  add("verdict", [&](std::size_t r) { return or_dash(runs[r].verdict().status()); });
  const pb::Descriptor* joint = summary::JointSummary::descriptor();
  const int joints = runs.empty() ? 0 : runs[0].joints_size();
  for (int j = 0; j < joints; ++j) {
    for (const int number : kComparedJointFields) {
      const FieldDescriptor* f = joint->FindFieldByNumber(number);
      add("joint " + std::to_string(j + 1) + " " + f->name(), [&](std::size_t r) {
        return j < runs[r].joints_size() ? cell(runs[r].joints(j), f) : "-";
      });
    }
  }
  const FieldDescriptor* settle = summary::EventSummary::descriptor()->FindFieldByNumber(
      summary::EventSummary::kSettleTimeSFieldNumber);
  for (int e = 0;; ++e) {
    bool any = false;
    for (const auto& s : runs) any = any || e < s.events_size();
    if (!any) break;
    add("event " + std::to_string(e + 1) + " " + settle->name(), [&](std::size_t r) {
      return e < runs[r].events_size() ? cell(runs[r].events(e), settle) : "-";
    });
  }
  std::vector<std::size_t> width(runs.size() + 1, 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line = left(row[0], width[0]);
    for (std::size_t c = 1; c < row.size(); ++c) {
      line += "  " + std::string(width[c] - row[c].size(), ' ') + row[c];
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace armloop::supervisor
