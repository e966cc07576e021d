#include "common/matched_readers.h"

#include <gtest/gtest.h>

namespace armloop::dds {
namespace {

// A GUID of participant `p` (every prefix byte p), entity `e`.
WriterGuid guid(std::uint8_t p, std::uint8_t e) {
  WriterGuid g{};
  for (std::size_t i = 0; i < 12; ++i) g[i] = p;
  g[15] = e;
  return g;
}

TEST(SameParticipant, ComparesThePrefixOnly) {
  EXPECT_TRUE(same_participant(guid(1, 2), guid(1, 7)));
  EXPECT_FALSE(same_participant(guid(1, 2), guid(3, 2)));
  WriterGuid other = guid(1, 2);
  other[11] = 9;  // the last prefix byte differs
  EXPECT_FALSE(same_participant(guid(1, 2), other));
}

TEST(MatchedReaders, NamesThePeerNotTheCount) {
  MatchedReaders m;
  const WriterGuid command_writer = guid(1, 1);
  const WriterGuid plant = guid(2, 0), echo = guid(3, 0), supervisor = guid(4, 0);
  // Two readers matched (the count a ready condition used to ask for), neither the plant's.
  m.note(command_writer, guid(3, 5), +1);
  m.note(command_writer, guid(4, 5), +1);
  EXPECT_TRUE(m.matched_with(command_writer, echo));
  EXPECT_TRUE(m.matched_with(command_writer, supervisor));
  EXPECT_FALSE(m.matched_with(command_writer, plant));
  // The plant's reader matches: any GUID of its participant names it.
  m.note(command_writer, guid(2, 9), +1);
  EXPECT_TRUE(m.matched_with(command_writer, guid(2, 3)));
  // Another writer of the same process is not matched with it.
  EXPECT_FALSE(m.matched_with(guid(1, 2), plant));
}

TEST(MatchedReaders, UnmatchRemovesOnlyThatReader) {
  MatchedReaders m;
  const WriterGuid w = guid(1, 1);
  m.note(w, guid(2, 5), +1);
  m.note(w, guid(2, 6), +1);  // a second reader of the same participant
  m.note(w, guid(2, 5), +1);  // said twice: still one match
  m.note(w, guid(2, 5), -1);
  EXPECT_TRUE(m.matched_with(w, guid(2, 0)));  // reader 6 is left
  m.note(w, guid(2, 6), -1);
  EXPECT_FALSE(m.matched_with(w, guid(2, 0)));
  m.note(w, guid(2, 6), -1);  // an unmatch never matched: nothing
  EXPECT_FALSE(m.matched_with(w, guid(2, 0)));
}

}  // namespace
}  // namespace armloop::dds
