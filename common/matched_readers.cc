#include "common/matched_readers.h"

#include <algorithm>

#include "common/dds_participant.h"

namespace armloop::dds {

void MatchedReaders::on_publication_matched(
    eprosima::fastdds::dds::DataWriter* writer,
    const eprosima::fastdds::dds::PublicationMatchedStatus& s) {
  note(writer_guid(writer), writer_guid(s.last_subscription_handle), s.current_count_change);
}

void MatchedReaders::note(const WriterGuid& writer, const WriterGuid& reader, int change) {
  const std::pair<WriterGuid, WriterGuid> m{writer, reader};
  const std::lock_guard<std::mutex> guard(mutex_);
  const auto it = std::find(matches_.begin(), matches_.end(), m);
  if (change > 0 && it == matches_.end()) matches_.push_back(m);
  if (change < 0 && it != matches_.end()) matches_.erase(it);
}

bool MatchedReaders::matched_with(const eprosima::fastdds::dds::DataWriter* writer,
                                  const WriterGuid& peer) const {
  return matched_with(writer_guid(writer), peer);
}

bool MatchedReaders::matched_with(const WriterGuid& writer, const WriterGuid& peer) const {
  const std::lock_guard<std::mutex> guard(mutex_);
  return std::any_of(matches_.begin(), matches_.end(), [&](const auto& m) {
    return m.first == writer && same_participant(m.second, peer);
  });
}

}  // namespace armloop::dds
