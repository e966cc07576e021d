#include "supervisor/scenario_channel.h"

#include <optional>
#include <stdexcept>

#include "common/dds_status.h"
#include "common/dds_topics.h"
#include "common/stop_signal.h"
#include "supervisor/scenario_loader.h"

namespace armloop::supervisor {

ReceivedScenario wait_for_scenario(dds::Participant& participant,
                                   std::chrono::milliseconds timeout) {
  auto* reader =
      participant.reader(participant.topic<msg::RunScenarioPubSubType>(dds::kScenarioTopic),
                         dds::durable_reader_qos());
  ReceivedScenario received;
  const bool got = dds::wait_until([&] { return dds::take_valid(reader, received.sample); },
                                   [] { return stop_requested(); }, timeout);
  if (!got) {
    throw std::runtime_error(stop_requested()
                                 ? "stopped while waiting for the scenario"
                                 : "no scenario on " + std::string(dds::kScenarioTopic) +
                                       " within " + std::to_string(timeout.count() / 1000) +
                                       " s (is armloop-supervisor running on domain " +
                                       std::to_string(participant.domain_id()) + "?)");
  }
  const auto& s = received.sample;
  received.cfg =
      parse_scenario(s.scenario_text(), s.source_path(),
                     s.seed_override() ? std::optional<std::uint64_t>(s.seed()) : std::nullopt);
  return received;
}

}  // namespace armloop::supervisor
