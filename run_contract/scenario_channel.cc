#include "run_contract/scenario_channel.h"

#include <optional>
#include <stdexcept>

#include "common/dds_status.h"
#include "common/dds_topics.h"
#include "common/stop_signal.h"

namespace armloop::contract {

ReceivedScenario wait_for_scenario(dds::Participant& participant,
                                   std::chrono::milliseconds timeout) {
  auto* reader =
      participant.reader(participant.topic<msg::RunScenarioPubSubType>(dds::kScenarioTopic),
                         dds::durable_reader_qos());
  msg::RunScenario sample;
  WriterGuid writer{};
  const auto take = [&] {
    dds::fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      writer = dds::writer_guid(info.publication_handle);
      return true;
    }
    return false;
  };
  const bool got =
      dds::wait_until([&] { return take(); }, [] { return stop_requested(); }, timeout);
  if (!got) {
    throw std::runtime_error(stop_requested()
                                 ? "stopped while waiting for the scenario"
                                 : "no scenario on " + std::string(dds::kScenarioTopic) +
                                       " within " + std::to_string(timeout.count() / 1000) +
                                       " s (is armloop-supervisor running on domain " +
                                       std::to_string(participant.domain_id()) + "?)");
  }
  ScenarioSource source = ScenarioSource::parse(
      sample.scenario_text(), sample.source_path(),
      sample.seed_override() ? std::optional<std::uint64_t>(sample.seed()) : std::nullopt);
  RunBasics basics = resolve_basics(source);
  return {std::move(sample), std::move(source), std::move(basics), writer};
}

bool ReceivedScenario::from_supervisor(const WriterGuid& other) const {
  return same_participant(other, writer);
}

}  // namespace armloop::contract
