#include "supervisor/run_writer.h"

#include <openssl/evp.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <google/protobuf/util/json_util.h>

#include "common/errors.h"
#include "supervisor/record_stream.h"
#include "supervisor/run_summary.h"

namespace armloop::supervisor {
namespace {

void put(std::string& line, double v) { append_csv_number(line, v); }

std::ofstream open_out(const std::string& path, std::ios::openmode mode = std::ios::out) {
  std::ofstream out(path, mode);
  if (!out) throw InputError(path + ": cannot write");
  return out;
}

// One row of record.csv (without its newline): record_row_values, each printed %.17g (so the
// 0/1 of adapt prints as 0 or 1).
void csv_line(std::string& line, std::vector<double>& values, const StepRow& step,
              const JointRow* rows, int joints) {
  record_row_values(step, rows, joints, values.data());
  line.clear();
  for (std::size_t c = 0; c < values.size(); ++c) {
    if (c > 0) line += ',';
    put(line, values[c]);
  }
}

void write_csv(const std::string& path, const RunRecord& rec) {
  auto out = open_out(path);
  out << record_csv_header(rec.joint_count) << '\n';
  std::string line;
  std::vector<double> values(record_row_width(rec.joint_count));
  const auto n = static_cast<std::size_t>(rec.joint_count);
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    csv_line(line, values, rec.steps[k], &rec.joints[k * n], rec.joint_count);
    out << line << '\n';
  }
  if (!out) throw InputError(path + ": write failed");
}

// The analysis probe's column, apart from record.csv: a distributed plant cannot be copied, so
// record.csv holds only what every mode records and stays comparable byte for byte (issue 21).
bool has_true_sensitivity(const RunRecord& rec) {
  return std::any_of(rec.joints.begin(), rec.joints.end(),
                     [](const JointRow& r) { return std::isfinite(r.sens_true); });
}

void write_sensitivity_csv(const std::string& path, const RunRecord& rec) {
  auto out = open_out(path);
  out << sensitivity_csv_header(rec.joint_count) << '\n';
  std::string line;
  const auto n = static_cast<std::size_t>(rec.joint_count);
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    line.clear();
    put(line, rec.steps[k].t);
    for (std::size_t i = 0; i < n; ++i) {
      line += ',';
      put(line, rec.joints[k * n + i].sens_true);
    }
    out << line << '\n';
  }
  if (!out) throw InputError(path + ": write failed");
}

void write_pb(const std::string& path, const RunConfig& cfg, const std::string& mode,
              const RunRecord& rec) {
  RecordStreamWriter out(path, record_info(cfg, mode, rec.controller));
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    out.on_step(rec.steps[k], &rec.joints[k * static_cast<std::size_t>(rec.joint_count)], true);
  }
  for (const auto& e : rec.events) out.on_event(e);
  RecordEnd end;
  end.steps_expected = rec.steps_expected;
  end.end_step = rec.divergence ? rec.divergence->step : rec.steps_expected;
  end.samples_lost = rec.samples_lost;
  end.guard_events = rec.guard_events;
  end.rejected = rec.rejected;
  end.divergence = rec.divergence;
  out.on_end(end);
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

// %.17g: doubles round-trip exactly, so records can be compared bit for bit. std::to_chars with
// precision 17 prints what printf's %.17g prints (the standard says "as if by printf"; nan, inf
// and signs alike) without the locale and format parsing (scripts/bench-python: the 40 s
// scenario's run with its files 283 -> 162 ms, docs/performance.md).
void append_csv_number(std::string& line, double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  // 24 characters at most (-2.2250738585072014e-308); a record must never get an empty field.
  if (ec != std::errc()) throw std::logic_error("record.csv: a number does not fit 32 characters");
  line.append(buf, end);
}

RecordInfo record_info(const RunConfig& cfg, const std::string& mode,
                       const std::vector<std::string>& labels) {
  RecordInfo info;
  info.scenario = cfg.name;
  info.mode = mode;
  info.joint_count = cfg.joint_count();
  info.dt = cfg.dt();
  info.steps_expected = cfg.steps;
  info.controller = labels;
  return info;
}

namespace {

// Every column of record.csv, in order: its name (per joint: this prefix and the joint's number),
// unit and meaning. The header and columns.json are both made from it.
struct ColumnSpec {
  const char* name;
  const char* unit;
  const char* meaning;
};
constexpr ColumnSpec kTimeColumn{"t", "s", "time of step k, k·dt"};
constexpr ColumnSpec kJointColumns[] = {
    {"q", "rad", "true joint angle q(k)"},
    {"qdot", "rad/s", "true joint rate q̇(k)"},
    {"qd", "rad", "reference angle q_d(k)"},
    {"qhat", "rad",
     "the model's prediction of q(k+1), made at step k (eqs. 4, 8); nan without a model"},
    {"u", "N·m", "torque applied over step k (the command, limited; the fallback while held)"},
    {"k1_", "N·m/rad",
     "PID gain K1 (eq. 3): u = K1·ε + K2·Σε + K3·Δε with ε = q − q_d, so that stabilizing gains "
     "are negative (K1 = −12000 pulls q back to q_d)"},
    {"k2_", "N·m/rad", "PID gain K2, on the sum of ε over the steps so far (eq. 3)"},
    {"k3_", "N·m/rad", "PID gain K3, on the step difference ε(k) − ε(k−1) (eq. 3)"},
    {"adapt", "0/1", "1: the gains adapted at this step (eq. 16; the stop rule let it)"},
    {"qmeas", "rad", "the measured angle the controller saw (noise, quantization)"},
    {"qdotmeas", "rad/s", "the measured rate the controller saw"},
    {"em", "rad", "model error e_m(k) = q(k) − q̂(k), q̂(k) predicted at k − 1 (eq. 13)"},
    {"eu", "controller's",
     "virtual command error e*_u(k+1) (eqs. 7, 12): dimensionless for the normalized variant; "
     "for the paper's, rad²/(N·m) of tracking term plus ρ·u in N·m, as printed"},
    {"sens_model", "rad/(N·m)", "the controller's ∂q̂(k+1)/∂u(k) (eqs. 9-11, or ½dt²/J)"},
};
constexpr ColumnSpec kPayloadColumn{"payload_kg", "kg", "payload at the tip during step k"};
// sensitivity.csv: t, then this per joint.
constexpr ColumnSpec kSensitivityColumn{
    "sens_true", "rad/(N·m)",
    "the plant's ∂q_i(k+1)/∂u_i(k), a central difference (±1 N·m) on copies of the plant at step "
    "k; compare with record.csv's sens_model"};

std::string joint_name(const ColumnSpec& c, int joint) {
  return joint == 0 ? c.name : c.name + std::to_string(joint);
}

void add_column(record::RecordColumns& table, const ColumnSpec& c, int joint) {
  record::RecordColumn& col = *table.add_columns();
  col.set_name(joint_name(c, joint));
  col.set_unit(c.unit);
  col.set_meaning(c.meaning);
  col.set_joint(static_cast<std::uint32_t>(joint));
}

}  // namespace

std::string record_csv_header(int joint_count) {
  std::string h = kTimeColumn.name;
  for (int i = 1; i <= joint_count; ++i) {
    for (const ColumnSpec& c : kJointColumns) h += "," + joint_name(c, i);
  }
  return h + "," + kPayloadColumn.name;
}

std::size_t record_row_width(int joint_count) {
  return 2 + std::size(kJointColumns) * static_cast<std::size_t>(joint_count);
}

void record_row_values(const StepRow& step, const JointRow* joints, int joint_count, double* out) {
  *out++ = step.t;
  for (int i = 0; i < joint_count; ++i) {
    const JointRow& r = joints[i];
    for (double v : {r.q, r.qdot, r.q_d, r.q_hat, r.u, r.k1, r.k2, r.k3, r.adapt ? 1.0 : 0.0,
                     r.q_meas, r.qdot_meas, r.e_m, r.e_u, r.sens_model}) {
      *out++ = v;
    }
  }
  *out = step.payload_kg;
}

std::string sensitivity_csv_header(int joint_count) {
  std::string h = kTimeColumn.name;
  for (int i = 1; i <= joint_count; ++i) h += "," + joint_name(kSensitivityColumn, i);
  return h;
}

std::string record_columns_json(int joint_count, bool with_sensitivity) {
  record::RunColumns all;
  record::RecordColumns& table = *all.add_files();
  table.set_file("record.csv: one row per step k, 17 significant digits (doubles round-trip)");
  add_column(table, kTimeColumn, 0);
  for (int i = 1; i <= joint_count; ++i) {
    for (const ColumnSpec& c : kJointColumns) add_column(table, c, i);
  }
  add_column(table, kPayloadColumn, 0);
  if (with_sensitivity) {
    record::RecordColumns& probe = *all.add_files();
    probe.set_file(
        "sensitivity.csv: in-process runs only, one row per step k of record.csv, 17 significant "
        "digits");
    add_column(probe, kTimeColumn, 0);
    for (int i = 1; i <= joint_count; ++i) add_column(probe, kSensitivityColumn, i);
  }
  std::string out;
  google::protobuf::util::JsonPrintOptions o;
  o.add_whitespace = true;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;  // joint 0 too
  if (!google::protobuf::util::MessageToJsonString(all, &out, o).ok()) {
    throw InputError("columns.json: the JSON printer refused the column table");
  }
  return out;
}

bool holds_interrupted_run(const std::string& dir) {
  std::error_code ec;
  return std::filesystem::exists(dir + "/record.pb", ec) &&
         !std::filesystem::exists(dir + "/summary.json", ec);
}

void check_run_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // The outermost folder this check creates: removed again, so that a run refused later (a bad
  // scenario) leaves no run directory behind.
  fs::path created;
  for (fs::path p = fs::absolute(dir, ec); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created = p;
    if (p == p.parent_path()) break;
  }
  if (holds_interrupted_run(dir)) {
    throw InputError(dir +
                     ": holds an interrupted run (record.pb without summary.json: its supervisor "
                     "was killed); `armloop recover " +
                     dir + "` writes its summary, or remove the directory");
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the run directory: " + ec.message());
  const auto undo = [&] {
    if (!created.empty()) fs::remove_all(created, ec);
  };
  if (!fs::is_directory(dir, ec)) {
    undo();
    throw InputError(dir + ": not a directory");
  }
  const std::string probe = dir + "/.armloop-write-probe";
  bool written = false;
  {
    std::ofstream out(probe);
    out << "probe\n";
    out.flush();
    written = static_cast<bool>(out);
  }
  fs::remove(probe, ec);
  undo();
  if (!written) throw InputError(dir + ": the run directory is not writable");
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
                      const RunRecord& rec, const RunMetrics& metrics, const RunTiming& timing,
                      const Verdict& verdict, RecordFiles files) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the run directory: " + ec.message());
  const std::string csv = dir + "/record.csv";
  const bool probe = files == RecordFiles::kWriteAll && has_true_sensitivity(rec);
  if (files == RecordFiles::kWriteAll) {
    write_csv(csv, rec);
    write_pb(dir + "/record.pb", cfg, mode, rec);
  }
  // An older in-process run's probe would pass for this run's.
  if (probe) {
    write_sensitivity_csv(dir + "/sensitivity.csv", rec);
  } else {
    std::filesystem::remove(dir + "/sensitivity.csv", ec);
  }
  write_events(dir + "/events.csv", rec);
  {  // the columns' units and meanings, beside the data (issue 21)
    auto columns = open_out(dir + "/columns.json");
    columns << record_columns_json(rec.joint_count, probe);
    if (!columns) throw InputError(dir + "/columns.json: write failed");
  }
  const std::string sha = sha256_file(csv);
  const std::string json = summary_json(run_summary(cfg, mode, rec, metrics, timing, verdict, sha));
  auto out = open_out(dir + "/summary.json");
  out << json;
  if (!out) throw InputError(dir + "/summary.json: write failed");
  return sha;
}

StreamedRecord stream_run_record(const std::string& dir, const RunConfig& cfg) {
  const std::string pb = dir + "/record.pb";
  // Pass 1: the events and the footer (the metrics' settling windows, the fault report's steps).
  StreamedRecord out;
  out.file = read_record_file(pb, [](const StepRow&, const JointRow*) {});
  RunRecord& rec = out.file.record;
  const int n = rec.joint_count;
  if (n != cfg.joint_count()) {
    throw InputError(pb + ": " + std::to_string(n) + " joints, the scenario " +
                     std::to_string(cfg.joint_count()));
  }
  // The rows the fault report reads: each hand-over's step and the one before it.
  std::vector<std::uint64_t> keep;
  for (const EventRow& e : rec.events) {
    if (e.kind == kHandoverEvent && e.step > 0) {
      keep.push_back(e.step - 1);
      keep.push_back(e.step);
    }
  }
  std::sort(keep.begin(), keep.end());
  // Pass 2: the rows, one at a time: record.csv, the metrics.
  const std::string csv = dir + "/record.csv";
  auto csv_out = open_out(csv);
  csv_out << record_csv_header(n) << '\n';
  MetricsAccumulator metrics(cfg, n, rec.events);
  std::string line;
  std::vector<double> values(record_row_width(n));
  const RecordFile rows = read_record_file(pb, [&](const StepRow& step, const JointRow* joints) {
    csv_line(line, values, step, joints, n);
    csv_out << line << '\n';
    metrics.add(step, joints);
    if (std::binary_search(keep.begin(), keep.end(), step.step)) {
      rec.steps.push_back(step);
      rec.joints.insert(rec.joints.end(), joints, joints + n);
    }
  });
  csv_out.flush();
  if (!csv_out) throw InputError(csv + ": write failed");
  if (rows.record.streamed_steps != rec.streamed_steps)
    throw InputError(pb + ": changed while read");
  out.metrics = metrics.finish(rec.guard_events);
  return out;
}

}  // namespace armloop::supervisor
