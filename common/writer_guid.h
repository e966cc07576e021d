// A DDS writer's identity as the wire carries it (RTPS GUID: 12-byte participant prefix, 4-byte
// entity id), for the ownership handshake (docs/faults.md, "Ownership"): a controller's claim in
// ParticipantStatus.command_writer, the supervisor's decision in ScenarioEvent.writer, the owner
// each JointState names. Pure: no DDS here (common/dds_participant.h converts Fast DDS's types).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace armloop {

using WriterGuid = std::array<std::uint8_t, 16>;

inline bool is_null(const WriterGuid& g) {
  for (std::uint8_t b : g) {
    if (b != 0) return false;
  }
  return true;
}

// True if both GUIDs are of one participant (the same 12-byte RTPS prefix): a writer and a reader
// of one process, e.g. the plant's state writer and its command readers.
inline bool same_participant(const WriterGuid& a, const WriterGuid& b) {
  for (std::size_t i = 0; i < 12; ++i) {
    if (a[i] != b[i]) return false;
  }
  return true;
}

// The 64-bit id the command gates compare (FNV-1a over the 16 bytes): what
// dds::writer_id(SampleInfo::publication_handle) gives for the same writer.
inline std::uint64_t writer_id(const WriterGuid& g) {
  std::uint64_t id = 1469598103934665603ULL;
  for (std::uint8_t b : g) id = (id ^ b) * 1099511628211ULL;
  return id;
}

// Fast DDS's spelling, as its tools and logs print a GUID: "01.0f.a3.…|0.0.1.3" (prefix bytes in
// hex, dot-separated; entity id bytes in hex).
inline std::string guid_text(const WriterGuid& g) {
  std::string out;
  char b[4];
  for (std::size_t i = 0; i < 16; ++i) {
    std::snprintf(b, sizeof b, "%x", static_cast<unsigned>(g[i]));
    if (i < 12) {
      if (i > 0) out += '.';
      if (g[i] < 16) out += '0';
      out += b;
    } else {
      out += i == 12 ? '|' : '.';
      out += b;
    }
  }
  return out;
}

}  // namespace armloop
