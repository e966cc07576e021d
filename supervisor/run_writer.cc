#include "supervisor/run_writer.h"

#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/util/delimited_message_util.h>
#include <openssl/evp.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "common/errors.h"
#include "idl/record.pb.h"
#include "supervisor/run_summary.h"

namespace armloop::supervisor {
namespace {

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
                      const Verdict& verdict) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the run directory: " + ec.message());
  const std::string csv = dir + "/record.csv";
  write_csv(csv, rec);
  write_pb(dir + "/record.pb", cfg, mode, rec);
  write_events(dir + "/events.csv", rec);
  const std::string sha = sha256_file(csv);
  const std::string json = summary_json(run_summary(cfg, mode, rec, metrics, timing, verdict, sha));
  auto out = open_out(dir + "/summary.json");
  out << json;
  if (!out) throw InputError(dir + "/summary.json: write failed");
  return sha;
}

}  // namespace armloop::supervisor
