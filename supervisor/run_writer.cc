#include "supervisor/run_writer.h"

#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/delimited_message_util.h>
#include <google/protobuf/util/json_util.h>
#include <openssl/evp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "common/errors.h"
#include "idl/record.pb.h"
#include "supervisor/fault_report.h"

namespace armloop::supervisor {
namespace {

using google::protobuf::ListValue;
using google::protobuf::Struct;
using google::protobuf::Value;

Value number(double v) {
  Value x;
  if (std::isfinite(v)) {
    x.set_number_value(v);
  } else {
    x.set_null_value(google::protobuf::NULL_VALUE);
  }
  return x;
}
Value number_or_null(const std::optional<double>& v) {
  Value x;
  if (v && std::isfinite(*v)) {
    x.set_number_value(*v);
  } else {
    x.set_null_value(google::protobuf::NULL_VALUE);
  }
  return x;
}
// {"p50": ..., "p99": ..., "p999": ..., "max": ...}
Value quantiles(double p50, double p99, double p999, double max) {
  Value v;
  auto& f = *v.mutable_struct_value()->mutable_fields();
  f["p50"] = number(p50);
  f["p99"] = number(p99);
  f["p999"] = number(p999);
  f["max"] = number(max);
  return v;
}
Value text(const std::string& s) {
  Value x;
  x.set_string_value(s);
  return x;
}
Value boolean(bool b) {
  Value x;
  x.set_bool_value(b);
  return x;
}

// %.17g: doubles round-trip exactly, so records can be compared bit for bit.
void put(std::string& line, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  line += buf;
}

std::ofstream open_out(const std::string& path, std::ios::openmode mode = std::ios::out) {
  std::ofstream out(path, mode);
  if (!out) throw InputError(path + ": cannot write");
  return out;
}

void write_csv(const std::string& path, const RunRecord& rec) {
  auto out = open_out(path);
  out << record_csv_header(rec.joint_count) << '\n';
  std::string line;
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    line.clear();
    put(line, rec.steps[k].t);
    for (int i = 0; i < rec.joint_count; ++i) {
      const JointRow& r = rec.at(k, i);
      for (double v : {r.q, r.qdot, r.q_d, r.q_hat, r.u, r.k1, r.k2, r.k3}) {
        line += ',';
        put(line, v);
      }
      line += r.adapt ? ",1" : ",0";
      for (double v : {r.q_meas, r.qdot_meas, r.e_m, r.e_u, r.sens_model, r.sens_true}) {
        line += ',';
        put(line, v);
      }
    }
    line += ',';
    put(line, rec.steps[k].payload_kg);
    out << line << '\n';
  }
  if (!out) throw InputError(path + ": write failed");
}

void write_pb(const std::string& path, const RunConfig& cfg, const std::string& mode,
              const RunRecord& rec) {
  auto out = open_out(path, std::ios::out | std::ios::binary);
  google::protobuf::io::OstreamOutputStream stream(&out);
  using google::protobuf::util::SerializeDelimitedToZeroCopyStream;
  record::RecordHeader header;
  header.set_scenario(cfg.name);
  header.set_mode(mode);
  header.set_joint_count(static_cast<unsigned>(rec.joint_count));
  header.set_dt(cfg.dt());
  header.set_steps_expected(rec.steps_expected);
  for (const auto& c : rec.controller) header.add_controller(c);
  SerializeDelimitedToZeroCopyStream(header, &stream);
  record::StepRecord step;
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    step.Clear();
    step.set_step(rec.steps[k].step);
    step.set_t(rec.steps[k].t);
    step.set_payload_kg(rec.steps[k].payload_kg);
    for (int i = 0; i < rec.joint_count; ++i) {
      const JointRow& r = rec.at(k, i);
      auto* j = step.add_joint();
      j->set_q(r.q);
      j->set_qdot(r.qdot);
      j->set_q_measured(r.q_meas);
      j->set_qdot_measured(r.qdot_meas);
      j->set_q_d(r.q_d);
      j->set_q_hat(r.q_hat);
      j->set_u(r.u);
      j->set_k1(r.k1);
      j->set_k2(r.k2);
      j->set_k3(r.k3);
      j->set_adaptation_active(r.adapt);
      j->set_model_error(r.e_m);
      j->set_command_error(r.e_u);
      j->set_true_sensitivity(r.sens_true);
      j->set_model_sensitivity(r.sens_model);
    }
    SerializeDelimitedToZeroCopyStream(step, &stream);
  }
  record::RecordFooter footer;
  footer.set_steps_recorded(rec.steps.size());
  footer.set_samples_lost(rec.samples_lost);
  footer.set_complete(rec.samples_lost == 0 && rec.steps.size() == rec.steps_expected);
  for (const auto& e : rec.events) {
    auto* ev = footer.add_events();
    ev->set_step(e.step);
    ev->set_t(e.t);
    ev->set_kind(e.kind);
    ev->set_value(e.value);
    ev->set_joint(static_cast<unsigned>(e.joint));
  }
  SerializeDelimitedToZeroCopyStream(footer, &stream);
}

void write_events(const std::string& path, const RunRecord& rec) {
  auto out = open_out(path);
  out << "t,step,kind,value,joint\n";
  for (const auto& e : rec.events) {
    std::string line;
    put(line, e.t);
    line += "," + std::to_string(e.step) + "," + e.kind + ",";
    put(line, e.value);
    line += "," + std::to_string(e.joint);
    out << line << '\n';
  }
}

}  // namespace

std::string record_csv_header(int joint_count) {
  std::string h = "t";
  for (int i = 1; i <= joint_count; ++i) {
    const std::string j = std::to_string(i);
    for (const char* c : {"q", "qdot", "qd", "qhat", "u"}) h += std::string(",") + c + j;
    for (const char* c : {"k1_", "k2_", "k3_"}) h += std::string(",") + c + j;
    h += ",adapt" + j;
    for (const char* c : {"qmeas", "qdotmeas", "em", "eu", "sens_model", "sens_true"}) {
      h += std::string(",") + c + j;
    }
  }
  return h + ",payload_kg";
}

std::string sha256_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    EVP_DigestUpdate(ctx, buf, static_cast<std::size_t>(in.gcount()));
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx, digest, &len);
  EVP_MD_CTX_free(ctx);
  std::ostringstream hex;
  for (unsigned int i = 0; i < len; ++i) {
    hex << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(digest[i]);
  }
  return hex.str();
}

std::string write_run(const std::string& dir, const RunConfig& cfg, const std::string& mode,
                      const RunRecord& rec, const RunMetrics& metrics, const RunTiming& timing) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the run directory: " + ec.message());
  const std::string csv = dir + "/record.csv";
  write_csv(csv, rec);
  write_pb(dir + "/record.pb", cfg, mode, rec);
  write_events(dir + "/events.csv", rec);
  const std::string sha = sha256_file(csv);

  Struct summary;
  auto& f = *summary.mutable_fields();
  f["scenario"] = text(cfg.name);
  f["mode"] = text(mode);
  f["controller"] = text(cfg.controller_label());
  f["dt"] = number(cfg.dt());
  f["transient_s"] = number(cfg.transient_s);
  f["settle_band_rad"] = number(cfg.settle_band_rad);
  f["steps_expected"] = number(static_cast<double>(rec.steps_expected));
  f["steps_recorded"] = number(static_cast<double>(rec.steps.size()));
  f["samples_lost"] = number(static_cast<double>(rec.samples_lost));
  f["complete"] = boolean(rec.samples_lost == 0 && rec.steps.size() == rec.steps_expected);
  f["record_sha256"] = text(sha);
  if (!rec.rejected.empty()) {
    Value rejected;
    auto& rf = *rejected.mutable_struct_value()->mutable_fields();
    for (const auto& [reason, count] : rec.rejected)
      rf[reason] = number(static_cast<double>(count));
    f["rejected"] = rejected;
  }
  ListValue joints;
  for (const JointMetrics& j : metrics.joints) {
    Value v;
    auto& jf = *v.mutable_struct_value()->mutable_fields();
    jf["joint"] = number(j.joint);
    jf["controller"] = text(rec.controller[static_cast<std::size_t>(j.joint - 1)]);
    jf["rms_error"] = number(j.rms_error);
    jf["max_abs_error"] = number(j.max_abs_error);
    jf["max_abs_error_after_transient"] = number(j.max_abs_error_after_transient);
    jf["final_abs_error"] = number(j.final_abs_error);
    jf["max_abs_torque"] = number(j.max_abs_torque);
    jf["torque_total_variation"] = number(j.torque_total_variation);
    jf["adaptation_active_fraction"] = number(j.adaptation_active_fraction);
    jf["gain_max_rel_change"] = number(j.gain_max_rel_change);
    jf["model_rms_error"] = number_or_null(j.model_rms_error);
    jf["persistence_rms_error"] = number(j.persistence_rms_error);
    jf["jacobian_sign_agreement"] = number_or_null(j.jacobian_sign_agreement);
    jf["guard_events"] = number(static_cast<double>(j.guard_events));
    *joints.add_values() = v;
  }
  *f["joints"].mutable_list_value() = joints;
  ListValue events;
  for (const EventMetrics& e : metrics.events) {
    Value v;
    auto& ef = *v.mutable_struct_value()->mutable_fields();
    ef["t"] = number(e.t);
    ef["step"] = number(static_cast<double>(e.step));
    ef["kind"] = text(e.kind);
    ef["value"] = number(e.value);
    ef["settle_time_s"] = number_or_null(e.settle_time_s);
    *events.add_values() = v;
  }
  *f["events"].mutable_list_value() = events;
  ListValue faults;  // docs/faults.md
  for (const FaultEntry& e : fault_entries(cfg, rec)) {
    Value v;
    auto& ff = *v.mutable_struct_value()->mutable_fields();
    ff["joint"] = number(e.joint);
    ff["lost_step"] = number(static_cast<double>(e.lost_step));
    ff["last_command_step"] = number(static_cast<double>(e.last_command_step));
    ff["detect_periods"] = number(static_cast<double>(e.detect_periods()));
    const auto step_or_null = [](const std::optional<std::uint64_t>& s) {
      return number_or_null(s ? std::optional<double>(static_cast<double>(*s)) : std::nullopt);
    };
    ff["handover_step"] = step_or_null(e.handover_step);
    ff["live_step"] = step_or_null(e.live_step);
    ff["handover_jump_nm"] = number_or_null(e.handover_jump);
    ff["scripted"] = boolean(e.scripted);
    *faults.add_values() = v;
  }
  *f["faults"].mutable_list_value() = faults;
  Value timing_v;
  auto& tf = *timing_v.mutable_struct_value()->mutable_fields();
  tf["wall_time_s"] = number(timing.wall_time_s);
  tf["steps_per_second"] = number(timing.steps_per_second);
  if (timing.first_step_s) tf["first_step_s"] = number(*timing.first_step_s);
  if (timing.loop) {
    const LoopTiming& l = *timing.loop;
    tf["latency_us"] =
        quantiles(l.latency_p50_us, l.latency_p99_us, l.latency_p999_us, l.latency_max_us);
    Value period;
    auto& pf = *period.mutable_struct_value()->mutable_fields();
    pf["mean"] = number(l.period_mean_us);
    pf["stddev"] = number(l.period_stddev_us);
    pf["max"] = number(l.period_max_us);
    tf["period_us"] = period;
    if (mode == "freerun") {
      tf["jitter_us"] =
          quantiles(l.jitter_p50_us, l.jitter_p99_us, l.jitter_p999_us, l.jitter_max_us);
    }
    tf["missed_deadlines"] = number(static_cast<double>(l.missed_deadlines));
    tf["soft_timeouts"] = number(static_cast<double>(l.soft_timeouts));
    tf["max_command_age_steps"] = number(static_cast<double>(l.max_command_age_steps));
  }
  if (!timing.processes.empty()) {
    ListValue processes;
    for (const ProcessInfo& p : timing.processes) {
      Value v;
      auto& pf = *v.mutable_struct_value()->mutable_fields();
      pf["participant"] = text(p.participant);
      pf["host"] = text(p.host);
      pf["pid"] = number(p.pid);
      pf["startup_s"] = number(p.startup_s);
      *processes.add_values() = v;
    }
    *tf["processes"].mutable_list_value() = processes;
  }
  f["timing"] = timing_v;

  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  if (!google::protobuf::util::MessageToJsonString(summary, &json, options).ok()) {
    throw InputError(dir + "/summary.json: cannot encode");
  }
  auto out = open_out(dir + "/summary.json");
  out << json;
  return sha;
}

}  // namespace armloop::supervisor
