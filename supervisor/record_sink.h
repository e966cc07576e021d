// Where a record goes, step by step: the recorder (step_recorder.h) hands each step's row, each
// fault event and the record's end to a RecordSink as soon as they are final, in step order. The
// supervisor streams them to record.pb (record_stream.h); RecordCollector keeps them in memory as
// a RunRecord (tests, and reading a record file back). Pure.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plant_service/divergence.h"
#include "supervisor/run_record.h"

namespace armloop::supervisor {

// What the record knows once the last step was handed on.
struct RecordEnd {
  std::uint64_t steps_expected = 0;  // N
  std::uint64_t end_step = 0;        // the steps the record covers: N, or up to the diverged state
  std::uint64_t samples_lost = 0;    // steps 0..end_step−1 not complete
  std::vector<std::uint64_t> guard_events;  // per joint
  std::vector<std::pair<std::string, std::uint64_t>> rejected;
  std::optional<plant::Divergence> divergence;
};

class RecordSink {
 public:
  virtual ~RecordSink() = default;
  // Step `step`'s row: `joints` holds one JointRow per joint. `complete`: every sample of the step
  // came (else it counts in samples_lost).
  virtual void on_step(const StepRow& step, const JointRow* joints, bool complete) = 0;
  // A fault event (run_record.h: joint_lost, handover, joint_live), once, as it is found.
  virtual void on_event(const EventRow& event) = 0;
  // The end: nothing follows.
  virtual void on_end(const RecordEnd& end) = 0;
};

// The record's events: the scenario's before end_step (the run reached them), then the fault
// events, ordered by step (a stable sort: the scenario's first within a step).
std::vector<EventRow> record_events(std::vector<EventRow> scenario, std::vector<EventRow> faults,
                                    std::uint64_t end_step);

// The record in memory.
class RecordCollector : public RecordSink {
 public:
  // `labels`: one per joint; `scenario_events`: the scenario's (take() keeps those the run
  // reached, before the fault events).
  RecordCollector(int joints, std::vector<std::string> labels,
                  std::vector<EventRow> scenario_events);

  void on_step(const StepRow& step, const JointRow* joints, bool complete) override;
  void on_event(const EventRow& event) override;
  void on_end(const RecordEnd& end) override;

  bool ended() const { return ended_; }
  // The record (once): the scenario's events before end_step, then the fault events, ordered by
  // step. Without on_end (an interrupted record), end_step is the step after the last row and
  // samples_lost counts the rows marked incomplete and the steps missing between rows.
  RunRecord take(std::uint64_t steps_expected);

 private:
  RunRecord rec_;
  std::vector<EventRow> scenario_events_, fault_events_;
  std::uint64_t incomplete_ = 0;
  bool ended_ = false;
  RecordEnd end_;
};

}  // namespace armloop::supervisor
