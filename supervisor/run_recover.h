// `armloop recover RUN_DIR` (docs/faults.md, "Durable records"): the run directory of a run whose
// supervisor was killed holds record.pb as far as it was streamed, and nothing else. This reads it
// up to its last whole entry, judges the run from the scenario its header carries and writes
// record.csv, events.csv and summary.json with the verdict `interrupted`, so that `armloop diff`,
// `compare` and the metrics read it like any other run.
#pragma once

#include <cstdint>
#include <string>

#include "supervisor/verdict.h"

namespace armloop::supervisor {

struct Recovered {
  Verdict verdict;
  std::uint64_t steps = 0;            // rows recovered
  std::uint64_t steps_expected = 0;   // N
  std::uint64_t stopped_at = 0;       // the step after the last one recovered
  std::uint64_t bytes_truncated = 0;  // a last entry cut short, left out
};

// Throws InputError naming the directory or file: not a directory, no record.pb (not a run
// directory), a summary.json already there (nothing to recover), a record without a header, an
// entry that does not parse (with its byte offset), a header without the scenario's text, a
// scenario that no longer resolves.
Recovered recover_run(const std::string& dir);

}  // namespace armloop::supervisor
