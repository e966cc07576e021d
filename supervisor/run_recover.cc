#include "supervisor/run_recover.h"

#include <spdlog/fmt/fmt.h>

#include <filesystem>

#include "common/errors.h"
#include "supervisor/record_stream.h"
#include "supervisor/run_config.h"
#include "supervisor/run_finish.h"

namespace armloop::supervisor {

Recovered recover_run(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a directory");
  const std::string pb = dir + "/record.pb";
  if (!fs::exists(pb, ec)) throw InputError(dir + ": not a run directory (no record.pb)");
  if (fs::exists(dir + "/summary.json", ec)) {
    throw InputError(dir + ": the run has its summary.json: nothing to recover");
  }
  // The header first: the scenario to judge the run by.
  RecordInfo info;
  {
    const RecordFile head = read_record_file(pb, [](const StepRow&, const JointRow*) {});
    info = head.info;
  }
  if (info.scenario_text.empty()) {
    throw InputError(pb +
                     ": the header carries no scenario (not a streamed record): cannot judge it");
  }
  RunConfig cfg;
  try {
    cfg = parse_scenario(info.scenario_text, info.source_path, info.seed_override, nullptr,
                         GainCheckOnLoad::kSkip);  // the run is made: read it as it was
  } catch (const ConfigError& e) {
    throw InputError(pb + ": the run's scenario: " + e.what());
  }
  if (cfg.joint_count() != info.joint_count || cfg.steps != info.steps_expected) {
    throw InputError(pb + ": the header's scenario does not match its record (" +
                     std::to_string(cfg.joint_count()) + " joints, " + std::to_string(cfg.steps) +
                     " steps; the record: " + std::to_string(info.joint_count) + ", " +
                     std::to_string(info.steps_expected) + ")");
  }
  Recovered r;
  r.steps_expected = info.steps_expected;
  const auto end_of = [&](const RecordFile& file) {
    r.steps = file.record.steps_recorded();
    r.stopped_at = r.steps == 0 ? 0 : file.last_step + 1;
    r.bytes_truncated = file.bytes_truncated;
    RunEnd end;
    end.interrupted = true;
    end.failure = fmt::format(
        "the supervisor stopped {}; recovered {} steps of {}",
        file.ended ? "while writing the run directory" : fmt::format("at step {}", r.stopped_at),
        r.steps, r.steps_expected);
    return end;
  };
  RunTiming timing;  // the supervisor took it along
  RunRecord rec;
  r.verdict = finish_streamed_run(
      dir, cfg, info.mode, timing, end_of, false, [](const std::string&) {}, rec);
  return r;
}

}  // namespace armloop::supervisor
