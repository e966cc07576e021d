#include "supervisor/record_stream.h"

#include <google/protobuf/io/coded_stream.h>

#include <cerrno>
#include <cstring>
#include <memory>

#include "common/errors.h"

namespace armloop::supervisor {
namespace {

constexpr std::size_t kBuffer = 1 << 16;
// No entry of a record is near this: a larger length is a corrupt file, not a big step.
constexpr std::uint64_t kMaxEntry = 64u << 20;

void to_sample(const JointRow& r, record::JointSample& j) {
  j.set_q(r.q);
  j.set_qdot(r.qdot);
  j.set_q_measured(r.q_meas);
  j.set_qdot_measured(r.qdot_meas);
  j.set_q_d(r.q_d);
  j.set_q_hat(r.q_hat);
  j.set_u(r.u);
  j.set_k1(r.k1);
  j.set_k2(r.k2);
  j.set_k3(r.k3);
  j.set_adaptation_active(r.adapt);
  j.set_model_error(r.e_m);
  j.set_command_error(r.e_u);
  j.set_true_sensitivity(r.sens_true);
  j.set_model_sensitivity(r.sens_model);
}

JointRow from_sample(const record::JointSample& j) {
  JointRow r;
  r.q = j.q();
  r.qdot = j.qdot();
  r.q_meas = j.q_measured();
  r.qdot_meas = j.qdot_measured();
  r.q_d = j.q_d();
  r.q_hat = j.q_hat();
  r.u = j.u();
  r.k1 = j.k1();
  r.k2 = j.k2();
  r.k3 = j.k3();
  r.adapt = j.adaptation_active();
  r.e_m = j.model_error();
  r.e_u = j.command_error();
  r.sens_true = j.true_sensitivity();
  r.sens_model = j.model_sensitivity();
  return r;
}

void to_event(const EventRow& e, record::EventRecord& ev) {
  ev.set_step(e.step);
  ev.set_t(e.t);
  ev.set_kind(e.kind);
  ev.set_value(e.value);
  ev.set_joint(static_cast<unsigned>(e.joint));
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

void write_header(const RecordInfo& info, record::RecordHeader& header) {
  header.set_scenario(info.scenario);
  header.set_mode(info.mode);
  header.set_joint_count(static_cast<unsigned>(info.joint_count));
  header.set_dt(info.dt);
  header.set_steps_expected(info.steps_expected);
  for (const auto& c : info.controller) header.add_controller(c);
  header.set_scenario_text(info.scenario_text);
  header.set_source_path(info.source_path);
  if (info.seed_override) header.set_seed_override(*info.seed_override);
  header.set_run_id(info.run_id);
}

RecordStreamWriter::RecordStreamWriter(const std::string& path, const RecordInfo& info)
    : path_(path), joints_(info.joint_count), steps_expected_(info.steps_expected) {
  out_ = std::fopen(path.c_str(), "wb");
  if (out_ == nullptr) throw InputError(path + ": cannot write: " + std::strerror(errno));
  std::setvbuf(out_, nullptr, _IOFBF, kBuffer);
  record::RecordHeader header;
  write_header(info, header);
  buf_.clear();
  {
    google::protobuf::io::StringOutputStream s(&buf_);
    google::protobuf::io::CodedOutputStream c(&s);
    c.WriteVarint32(static_cast<std::uint32_t>(header.ByteSizeLong()));
    header.SerializeWithCachedSizes(&c);
  }
  failed_ = std::fwrite(buf_.data(), 1, buf_.size(), out_) != buf_.size();
  try {
    flush();
  } catch (const InputError&) {
    std::fclose(out_);  // no destructor runs for a constructor that throws
    out_ = nullptr;
    throw;
  }
  // One step's joints, made once and reused.
  for (int i = 0; i < joints_; ++i) entry_.mutable_step()->add_joint();
}

RecordStreamWriter::~RecordStreamWriter() {
  if (out_ != nullptr) std::fclose(out_);
}

void RecordStreamWriter::write_entry() {
  const std::size_t size = entry_.ByteSizeLong();
  buf_.resize(size + 10);
  auto* p = reinterpret_cast<std::uint8_t*>(buf_.data());
  std::uint8_t* end = google::protobuf::io::CodedOutputStream::WriteVarint32ToArray(
      static_cast<std::uint32_t>(size), p);
  end = entry_.SerializeWithCachedSizesToArray(end);
  const auto n = static_cast<std::size_t>(end - p);
  if (std::fwrite(p, 1, n, out_) != n) failed_ = true;
}

void RecordStreamWriter::on_step(const StepRow& step, const JointRow* joints, bool complete) {
  record::StepRecord* s = entry_.mutable_step();  // keeps its joints: no allocation
  s->set_step(step.step);
  s->set_t(step.t);
  s->set_payload_kg(step.payload_kg);
  s->set_incomplete(!complete);
  for (int i = 0; i < joints_; ++i) to_sample(joints[i], *s->mutable_joint(i));
  write_entry();
  ++steps_;
}

void RecordStreamWriter::on_event(const EventRow& event) {
  record::EventRecord ev;
  to_event(event, ev);
  record::RecordEntry e;
  *e.mutable_event() = ev;
  e.Swap(&entry_);
  write_entry();
  e.Swap(&entry_);  // the step with its joints back
}

void RecordStreamWriter::on_end(const RecordEnd& end) {
  entry_.Clear();
  record::RecordFooter* f = entry_.mutable_footer();
  f->set_steps_recorded(steps_);
  f->set_samples_lost(end.samples_lost);
  f->set_complete(end.samples_lost == 0 && steps_ == steps_expected_);
  for (std::uint64_t g : end.guard_events) f->add_guard_events(g);
  for (const auto& [reason, count] : end.rejected) {
    auto* r = f->add_rejected();
    r->set_reason(reason);
    r->set_count(count);
  }
  if (end.divergence) {
    auto* d = f->mutable_divergence();
    d->set_step(end.divergence->step);
    d->set_joint(static_cast<unsigned>(end.divergence->joint));
    d->set_rate(end.divergence->rate);
    d->set_value(end.divergence->value);
  }
  write_entry();
  flush();
  const bool closed = std::fclose(out_) == 0;
  out_ = nullptr;
  if (!closed) throw InputError(path_ + ": write failed");
}

void RecordStreamWriter::flush() {
  if (out_ != nullptr && std::fflush(out_) != 0) failed_ = true;
  if (failed_) throw InputError(path_ + ": write failed: " + std::strerror(errno));
}

RecordFile read_record_file(const std::string& path,
                            const std::function<void(const StepRow&, const JointRow*)>& on_row) {
  std::unique_ptr<std::FILE, FileCloser> in(std::fopen(path.c_str(), "rb"));
  if (!in) throw InputError(path + ": cannot read: " + std::strerror(errno));
  std::setvbuf(in.get(), nullptr, _IOFBF, kBuffer);
  RecordFile file;
  std::string buf;
  std::uint64_t offset = 0;
  // One length-delimited message into buf: false at the end of the file (or a cut-short tail,
  // counted in bytes_truncated).
  const auto next = [&]() -> bool {
    std::uint64_t size = 0;
    int shift = 0, got = 0;
    while (true) {
      const int c = std::fgetc(in.get());
      if (c == EOF) {
        file.bytes_truncated = static_cast<std::uint64_t>(got);
        return false;
      }
      ++got;
      size |= static_cast<std::uint64_t>(c & 0x7f) << shift;
      if (!(c & 0x80)) break;
      shift += 7;
      if (shift > 35)
        throw InputError(path + ": byte " + std::to_string(offset) +
                         ": not a record entry (bad length)");
    }
    if (size > kMaxEntry) {
      throw InputError(path + ": byte " + std::to_string(offset) + ": not a record entry (length " +
                       std::to_string(size) + ")");
    }
    buf.resize(static_cast<std::size_t>(size));
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), in.get());
    if (n < buf.size()) {
      file.bytes_truncated = static_cast<std::uint64_t>(got) + n;
      return false;
    }
    return true;
  };
  const auto corrupt = [&](const std::string& what) {
    return InputError(path + ": byte " + std::to_string(offset) + ": " + what);
  };
  record::RecordHeader header;
  if (!next() || !header.ParseFromString(buf) || header.joint_count() == 0) {
    throw InputError(path + ": not a record (no header)");
  }
  offset = static_cast<std::uint64_t>(std::ftell(in.get()));
  RecordInfo& info = file.info;
  info.scenario = header.scenario();
  info.mode = header.mode();
  info.joint_count = static_cast<int>(header.joint_count());
  info.dt = header.dt();
  info.steps_expected = header.steps_expected();
  info.controller.assign(header.controller().begin(), header.controller().end());
  info.scenario_text = header.scenario_text();
  info.source_path = header.source_path();
  if (header.has_seed_override()) info.seed_override = header.seed_override();
  info.run_id = header.run_id();
  const int n = info.joint_count;
  // The events, split as the collector wants them: the scenario's and the faults'.
  std::vector<EventRow> scenario_events, fault_events;
  RecordCollector rows(n, info.controller, {});
  record::RecordEntry entry;
  std::vector<JointRow> joints(static_cast<std::size_t>(n));
  std::uint64_t streamed = 0, incomplete = 0;  // rows given to on_row
  while (!file.ended && next()) {
    if (!entry.ParseFromString(buf)) throw corrupt("the entry does not parse");
    if (entry.has_step()) {
      const record::StepRecord& s = entry.step();
      if (s.joint_size() != n) {
        throw corrupt("a step of " + std::to_string(s.joint_size()) + " joints in a record of " +
                      std::to_string(n));
      }
      for (int i = 0; i < n; ++i) joints[static_cast<std::size_t>(i)] = from_sample(s.joint(i));
      const StepRow row{s.step(), s.t(), s.payload_kg()};
      if (on_row) {
        on_row(row, joints.data());
        ++streamed;
        if (s.incomplete()) ++incomplete;
      } else {
        rows.on_step(row, joints.data(), !s.incomplete());
      }
      file.last_step = s.step();
    } else if (entry.has_event()) {
      const record::EventRecord& e = entry.event();
      EventRow ev{e.step(), e.t(), e.kind(), e.value(), static_cast<int>(e.joint())};
      (is_fault_event(ev.kind) ? fault_events : scenario_events).push_back(std::move(ev));
    } else if (entry.has_footer()) {
      const record::RecordFooter& f = entry.footer();
      RecordEnd end;
      end.steps_expected = info.steps_expected;
      end.end_step = info.steps_expected;
      end.samples_lost = f.samples_lost();
      end.guard_events.assign(f.guard_events().begin(), f.guard_events().end());
      for (const auto& r : f.rejected()) end.rejected.emplace_back(r.reason(), r.count());
      if (f.has_divergence()) {
        const record::DivergenceRecord& d = f.divergence();
        end.divergence =
            plant::Divergence{d.step(), static_cast<int>(d.joint()), d.rate(), d.value()};
        end.end_step = d.step();
      }
      rows.on_end(end);
      file.ended = true;
    } else {
      throw corrupt("an empty entry");
    }
    ++file.entries;
    offset = static_cast<std::uint64_t>(std::ftell(in.get()));
  }
  file.bytes_read = offset;
  if (file.ended && std::fgetc(in.get()) != EOF) throw corrupt("data after the footer");
  file.record = rows.take(info.steps_expected);
  const bool any_row = on_row ? streamed > 0 : !file.record.steps.empty();
  if (on_row) {
    file.record.streamed_steps = streamed;
    if (!file.ended)
      file.record.samples_lost = incomplete + (any_row ? file.last_step + 1 : 0) - streamed;
  }
  const std::uint64_t end_step =
      file.ended ? (file.record.divergence ? file.record.divergence->step : info.steps_expected)
                 : (any_row ? file.last_step + 1 : 0);
  file.record.events = record_events(std::move(scenario_events), std::move(fault_events), end_step);
  return file;
}

}  // namespace armloop::supervisor
