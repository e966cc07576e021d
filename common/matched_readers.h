// Which readers each of this process's writers is matched with, and of which participant: what a
// ready condition names. A count of matches ("joint 1's state writer has a reader") is met by any
// participant on the topic, an outside reader that joined first as well (the open profile lets
// anyone read), and Fast DDS sends a volatile reader only the samples written after the writer
// matched it. So a run could start with the plant's state 0 never sent to controller 1, or
// controller 1's command 0 never sent to the plant: the plant then waited the loss timeout (5 s)
// at step 0 and lost the joint (CI, hosts_link_down: an `armloop echo joint_command` watcher had
// made controller 1's count of command readers). The conditions now name the peer: the plant's
// participant, the supervisor's, joint j's owner (docs/interfaces.md, "Ready").
//
// One per process, declared before the dds::Participant whose writers call it (as LoopListener):
// the participant deletes its writers before this goes. Start-up and hand-over only: the
// callback runs at each match and unmatch, never per sample.
#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include <mutex>
#include <utility>
#include <vector>

#include "common/writer_guid.h"

namespace armloop::dds {

class MatchedReaders : public eprosima::fastdds::dds::DataWriterListener {
 public:
  MatchedReaders() = default;
  MatchedReaders(const MatchedReaders&) = delete;
  MatchedReaders& operator=(const MatchedReaders&) = delete;

  // Fast DDS's call at each match (+1) and unmatch (-1) of `writer`: the reader's GUID is the
  // status's last_subscription_handle.
  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;

  // True if `writer` is matched right now with a reader of the participant of `peer` (any GUID of
  // that participant: only its 12-byte prefix is compared).
  bool matched_with(const eprosima::fastdds::dds::DataWriter* writer, const WriterGuid& peer) const;

  // The pure part, for the tests: a match (+1) or an unmatch (-1) of `reader` by `writer`.
  void note(const WriterGuid& writer, const WriterGuid& reader, int change);
  bool matched_with(const WriterGuid& writer, const WriterGuid& peer) const;

 private:
  mutable std::mutex mutex_;  // Fast DDS's discovery thread writes, the service's thread reads
  std::vector<std::pair<WriterGuid, WriterGuid>> matches_;  // (local writer, remote reader)
};

}  // namespace armloop::dds
