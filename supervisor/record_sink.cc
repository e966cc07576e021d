#include "supervisor/record_sink.h"

#include <algorithm>
#include <stdexcept>

namespace armloop::supervisor {

std::vector<EventRow> record_events(std::vector<EventRow> scenario, std::vector<EventRow> faults,
                                    std::uint64_t end_step) {
  // The scenario's events that the run reached (a diverged or interrupted run ends early), as
  // in-process; then the fault events, ordered by step.
  std::vector<EventRow> events;
  for (EventRow& e : scenario) {
    if (e.step < end_step) events.push_back(std::move(e));
  }
  for (EventRow& e : faults) events.push_back(std::move(e));
  std::stable_sort(events.begin(), events.end(),
                   [](const EventRow& a, const EventRow& b) { return a.step < b.step; });
  return events;
}

RecordCollector::RecordCollector(int joints, std::vector<std::string> labels,
                                 std::vector<EventRow> scenario_events)
    : scenario_events_(std::move(scenario_events)) {
  rec_.joint_count = joints;
  rec_.controller = std::move(labels);
}

void RecordCollector::on_step(const StepRow& step, const JointRow* joints, bool complete) {
  rec_.steps.push_back(step);
  rec_.joints.insert(rec_.joints.end(), joints, joints + rec_.joint_count);
  if (!complete) ++incomplete_;
}

void RecordCollector::on_event(const EventRow& event) { fault_events_.push_back(event); }

void RecordCollector::on_end(const RecordEnd& end) {
  end_ = end;
  ended_ = true;
}

RunRecord RecordCollector::take(std::uint64_t steps_expected) {
  RunRecord rec = std::move(rec_);
  rec_ = RunRecord{};
  rec.steps_expected = steps_expected;
  std::uint64_t end_step = rec.steps.empty() ? 0 : rec.steps.back().step + 1;
  if (ended_) {
    end_step = end_.end_step;
    rec.steps_expected = end_.steps_expected;
    rec.samples_lost = end_.samples_lost;
    rec.guard_events = end_.guard_events;
    rec.rejected = end_.rejected;
    rec.divergence = end_.divergence;
  } else {
    // Steps without a state are not in the rows: the gaps between rows, and the rows given up.
    rec.samples_lost = incomplete_ + (end_step - rec.steps.size());
    rec.guard_events.assign(static_cast<std::size_t>(rec.joint_count), 0);
  }
  rec.events = record_events(std::move(scenario_events_), std::move(fault_events_), end_step);
  scenario_events_.clear();
  fault_events_.clear();
  return rec;
}

}  // namespace armloop::supervisor
