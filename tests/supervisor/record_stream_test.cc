// record.pb as a stream (supervisor/record_stream.h): what the writer streams reads back bit for
// bit; a file cut anywhere (a killed supervisor) reads up to its last whole entry; a corrupt one is
// refused at its byte offset.
#include "supervisor/record_stream.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/errors.h"
#include "tests/common/allocation_counter.h"

namespace armloop::supervisor {
namespace {

namespace fs = std::filesystem;

// A folder of this test process (ctest runs the cases in parallel).
class RecordStream : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("armloop-record-stream-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    path_ = (dir_ / "record.pb").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  RecordInfo info() const {
    RecordInfo i;
    i.scenario = "s";
    i.mode = "lockstep";
    i.joint_count = 2;
    i.dt = 0.002;
    i.steps_expected = 10;
    i.controller = {"a", "b"};
    i.scenario_text = "name: \"s\"\n";
    i.source_path = "x/s.textproto";
    i.seed_override = 7;
    i.run_id = 99;
    return i;
  }

  // Steps 0..rows−1 (no row for step 4), a payload event first, a fault event after step 2.
  void write(std::uint64_t rows, bool end) {
    RecordStreamWriter w(path_, info());
    w.on_event({3, 0.006, "payload", 8.0, 0});
    for (std::uint64_t k = 0; k < rows; ++k) {
      if (k == 4) continue;
      JointRow j[2];
      for (int i = 0; i < 2; ++i) {
        j[i].q = 0.1 * static_cast<double>(k) + i;
        j[i].u = std::nan("");
        j[i].q_hat = 1.0 / 3.0 + static_cast<double>(k);
        j[i].adapt = k % 2 == 0;
      }
      w.on_step({k, 0.002 * static_cast<double>(k), 0.5}, j, k != 6);
      if (k == 2) w.on_event({1, 0.002, kJointLostEvent, 0.0, 2});
      w.flush();
    }
    if (end) {
      RecordEnd e;
      e.steps_expected = 10;
      e.end_step = 10;
      e.samples_lost = 2;
      e.guard_events = {3, 4};
      e.rejected = {{"stale", 5}};
      w.on_end(e);
    }
  }

  std::string bytes() const {
    std::ifstream in(path_, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  void put(const std::string& b) const {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out << b;
  }

  fs::path dir_;
  std::string path_;
};

TEST_F(RecordStream, WhatIsWrittenReadsBackBitForBit) {
  write(10, true);
  const RecordFile f = read_record_file(path_);
  EXPECT_TRUE(f.ended);
  EXPECT_EQ(f.bytes_truncated, 0u);
  EXPECT_EQ(f.info.scenario_text, "name: \"s\"\n");
  EXPECT_EQ(f.info.source_path, "x/s.textproto");
  EXPECT_EQ(f.info.seed_override, std::optional<std::uint64_t>(7));
  EXPECT_EQ(f.info.run_id, 99u);
  EXPECT_EQ(f.info.controller, (std::vector<std::string>{"a", "b"}));
  const RunRecord& r = f.record;
  ASSERT_EQ(r.steps.size(), 9u);
  EXPECT_EQ(r.steps[4].step, 5u);
  EXPECT_EQ(r.at(4, 1).q, 0.1 * 5 + 1);
  EXPECT_EQ(r.at(4, 1).q_hat, 1.0 / 3.0 + 5);
  EXPECT_TRUE(std::isnan(r.at(4, 1).u));
  EXPECT_FALSE(r.at(4, 1).adapt);
  EXPECT_EQ(r.samples_lost, 2u);  // the footer's
  EXPECT_EQ(r.guard_events, (std::vector<std::uint64_t>{3, 4}));
  EXPECT_EQ(r.rejected, (std::vector<std::pair<std::string, std::uint64_t>>{{"stale", 5}}));
  ASSERT_EQ(r.events.size(), 2u);  // ordered by step
  EXPECT_EQ(r.events[0].kind, kJointLostEvent);
  EXPECT_EQ(r.events[1].kind, "payload");
}

TEST_F(RecordStream, ACutFileReadsUpToItsLastWholeEntry) {
  write(8, false);  // a killed supervisor: no footer
  const std::string whole = bytes();
  const RecordFile all = read_record_file(path_);
  EXPECT_FALSE(all.ended);
  EXPECT_EQ(all.record.steps.size(), 7u);
  // Lost: step 4 (no row) and step 6 (incomplete).
  EXPECT_EQ(all.record.samples_lost, 2u);
  std::uint64_t previous = all.record.steps.size();
  // Cut anywhere after the header: never an error, never more rows than before.
  for (std::size_t cut = whole.size(); cut > 140; cut -= 7) {
    put(whole.substr(0, cut));
    const RecordFile f = read_record_file(path_);
    EXPECT_FALSE(f.ended);
    EXPECT_LE(f.record.steps.size(), previous) << "cut at " << cut;
    EXPECT_EQ(f.bytes_read + f.bytes_truncated, cut);
    previous = f.record.steps.size();
  }
  // Streamed without holding the rows: the same count.
  put(whole);
  std::uint64_t seen = 0;
  const RecordFile s = read_record_file(path_, [&](const StepRow&, const JointRow*) { ++seen; });
  EXPECT_EQ(seen, 7u);
  EXPECT_EQ(s.record.streamed_steps, std::optional<std::uint64_t>(7));
  EXPECT_TRUE(s.record.steps.empty());
  EXPECT_EQ(s.record.samples_lost, 2u);
  EXPECT_EQ(s.last_step, 7u);
}

TEST_F(RecordStream, ACorruptFileIsRefusedAtItsOffset) {
  write(5, true);
  std::string b = bytes();
  put("");
  EXPECT_THROW(read_record_file(path_), InputError);  // no header
  // An entry's body overwritten: it does not parse, named by its offset.
  const RecordFile ok = (put(b), read_record_file(path_));
  ASSERT_GT(ok.bytes_read, 200u);
  const std::size_t mid = b.size() / 2;
  for (std::size_t i = mid; i < mid + 16; ++i) b[i] = '\xff';
  put(b);
  try {
    read_record_file(path_);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("record.pb: byte "), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_record_file((dir_ / "none.pb").string()), InputError);
}

// The supervisor's per-sample path: after the first step, streaming a step allocates nothing
// (the entry's joints are made once, the buffer keeps its capacity, the FILE buffers).
TEST_F(RecordStream, StreamingAStepDoesNotAllocate) {
  RecordStreamWriter w(path_, info());
  JointRow j[2];
  w.on_step({0, 0.0, 0.0}, j, true);
  const std::uint64_t before = armloop::testing::allocations();
  for (std::uint64_t k = 1; k < 200; ++k) {
    j[0].q = static_cast<double>(k);
    w.on_step({k, 0.002 * static_cast<double>(k), 0.0}, j, k % 7 != 0);
  }
  w.flush();
  EXPECT_EQ(armloop::testing::allocations() - before, 0u);
  EXPECT_EQ(w.steps_written(), 200u);
}

}  // namespace
}  // namespace armloop::supervisor
