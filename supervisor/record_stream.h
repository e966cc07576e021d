// record.pb as a stream (idl/record.proto; docs/faults.md, "Durable records"): written entry by
// entry while the run goes on, read back whole or up to the last whole entry of an interrupted
// run.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "idl/record.pb.h"
#include "supervisor/record_sink.h"
#include "supervisor/run_record.h"

namespace armloop::supervisor {

// What the header says of the run (RecordHeader).
struct RecordInfo {
  std::string scenario;  // the scenario's name
  std::string mode;      // inprocess | lockstep | freerun
  int joint_count = 0;
  double dt = 0;
  std::uint64_t steps_expected = 0;
  std::vector<std::string> controller;  // per joint
  std::string scenario_text;            // the file's text, as the run read it
  std::string source_path;
  std::optional<std::uint64_t> seed_override;
  std::uint64_t run_id = 0;
};

// Writes record.pb: the header at once, then each step and event as handed over, the footer at
// on_end. Buffered (64 KiB): flush() hands what is written to the kernel, which keeps it through
// a kill of the process (no fsync: a crash of the machine may lose it).
class RecordStreamWriter : public RecordSink {
 public:
  // Creates `path` (truncated) and writes the header. Throws InputError naming the file.
  RecordStreamWriter(const std::string& path, const RecordInfo& info);
  ~RecordStreamWriter() override;
  RecordStreamWriter(const RecordStreamWriter&) = delete;
  RecordStreamWriter& operator=(const RecordStreamWriter&) = delete;

  void on_step(const StepRow& step, const JointRow* joints, bool complete) override;
  void on_event(const EventRow& event) override;
  // The footer (steps written, samples_lost, complete, guard events, refused commands,
  // divergence); flushed and closed. Throws InputError on a write failure.
  void on_end(const RecordEnd& end) override;
  // Throws InputError on a write failure.
  void flush();
  std::uint64_t steps_written() const { return steps_; }

 private:
  void write_entry();  // entry_, length-delimited

  std::string path_;
  std::FILE* out_ = nullptr;
  int joints_;
  std::uint64_t steps_expected_;
  record::RecordEntry entry_;  // reused: its step's joints keep their storage
  std::string buf_;
  std::uint64_t steps_ = 0;
  bool failed_ = false;
};

// A record file read back.
struct RecordFile {
  RecordInfo info;
  RunRecord record;             // its rows and events; from the footer samples_lost and the rest
  bool ended = false;           // the footer is there
  std::uint64_t last_step = 0;  // of the last row (0 without rows)
  std::uint64_t entries = 0;
  std::uint64_t bytes_read = 0;       // up to the end of the last whole entry
  std::uint64_t bytes_truncated = 0;  // a last entry cut short (an interrupted run's tail)
};

// Reads `path`; with `on_row`, each row goes there and is not kept (file.record.streamed_steps
// counts them). A last entry cut short (the file of a killed writer) is left out and counted in
// bytes_truncated. Throws InputError naming the file and the byte offset when it has no header,
// or an entry does not parse, or a step has another joint count than the header.
RecordFile read_record_file(
    const std::string& path,
    const std::function<void(const StepRow&, const JointRow*)>& on_row = nullptr);

// The header's fields from a run's configuration.
void write_header(const RecordInfo& info, record::RecordHeader& header);

}  // namespace armloop::supervisor
