// CommandFaults: a joint's scripted drop_commands and delay_commands windows (docs/faults.md,
// "Scripted faults") decide which commands go out at which answered step; and, on random scripts,
// the same commands in the same order as the controller node's code it was taken from.
#include "controller_service/command_faults.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "tests/common/allocation_counter.h"

namespace armloop::controller {
namespace {

using contract::FaultSpec;
using Steps = std::vector<std::uint32_t>;

constexpr int kJoint = 2;

FaultSpec drop(std::uint64_t step, std::uint64_t window_steps, int joint = kJoint) {
  FaultSpec f;
  f.kind = FaultSpec::Kind::kDropCommands;
  f.step = step;
  f.joint = joint;
  f.window_steps = window_steps;
  return f;
}

FaultSpec delay(std::uint64_t step, std::uint64_t window_steps, std::uint64_t delay_steps,
                int joint = kJoint) {
  FaultSpec f = drop(step, window_steps, joint);
  f.kind = FaultSpec::Kind::kDelayCommands;
  f.delay_steps = delay_steps;
  return f;
}

// The command answering step k, told apart by its step and its torque.
msg::JointCommand command(std::uint64_t k) {
  msg::JointCommand c;
  c.joint(static_cast<std::uint16_t>(kJoint));
  c.run_id(42);
  c.step(static_cast<std::uint32_t>(k));
  c.torque(0.5 * static_cast<double>(k));
  c.diagnostics().k1(static_cast<double>(k));
  return c;
}

// What went out, in order: the steps the commands answer; each is checked to be the command as
// it was answered.
class Sent : public CommandOutlet {
 public:
  void write(const msg::JointCommand& c) override {
    EXPECT_EQ(c.torque(), 0.5 * c.step()) << c.step();
    EXPECT_EQ(c.diagnostics().k1(), static_cast<double>(c.step())) << c.step();
    steps.push_back(c.step());
  }
  Steps steps;
};

// Per answered step k in [0, steps), the commands that went out when k was answered.
std::vector<Steps> drive(CommandFaults& faults, std::uint64_t steps) {
  std::vector<Steps> out;
  for (std::uint64_t k = 0; k < steps; ++k) {
    Sent sent;
    faults.send(k, command(k), sent);
    out.push_back(sent.steps);
  }
  return out;
}

TEST(CommandFaultsTest, WithoutAWindowEveryCommandGoesOutWhenAnswered) {
  CommandFaults faults({}, kJoint);
  EXPECT_TRUE(faults.windows().empty());
  const std::vector<Steps> out = drive(faults, 5);
  for (std::uint32_t k = 0; k < 5; ++k) EXPECT_EQ(out[k], Steps{k});
}

TEST(CommandFaultsTest, OnlyThisJointsDropAndDelayWindowsApply) {
  FaultSpec kill, corrupt;
  kill.kind = FaultSpec::Kind::kKillController;  // the launcher's, not the controller's
  kill.joint = kJoint;
  corrupt.kind = FaultSpec::Kind::kCorruptCommands;
  corrupt.joint = kJoint;
  CommandFaults faults({kill, drop(3, 2, 1), corrupt, delay(5, 2, 1, 3), drop(8, 1)}, kJoint);
  ASSERT_EQ(faults.windows().size(), 1u);
  EXPECT_EQ(faults.windows()[0].step, 8u);
  const std::vector<Steps> out = drive(faults, 10);
  for (std::uint32_t k = 0; k < 10; ++k) EXPECT_EQ(out[k], k == 8 ? Steps{} : Steps{k}) << k;
}

TEST(CommandFaultsTest, ADropWindowLosesTheCommandsOfItsSteps) {
  CommandFaults faults({drop(10, 5)}, kJoint);  // steps 10..14
  const std::vector<Steps> out = drive(faults, 20);
  for (std::uint32_t k = 0; k < 20; ++k) {
    EXPECT_EQ(out[k], k >= 10 && k < 15 ? Steps{} : Steps{k}) << k;
  }
}

TEST(CommandFaultsTest, ADelayWindowSendsEachCommandDelayStepsLateAndTheRestAtItsEnd) {
  CommandFaults faults({delay(10, 6, 2)}, kJoint);  // steps 10..15, 2 steps late
  const std::vector<Steps> out = drive(faults, 20);
  EXPECT_EQ(out[9], Steps{9});
  EXPECT_EQ(out[10], Steps{});  // held
  EXPECT_EQ(out[11], Steps{});
  EXPECT_EQ(out[12], Steps{10});  // 12 held, 10 out
  EXPECT_EQ(out[13], Steps{11});
  EXPECT_EQ(out[14], Steps{12});
  EXPECT_EQ(out[15], Steps{13});
  EXPECT_EQ(out[16], (Steps{14, 15, 16}));  // the end: what is held, oldest first, then 16
  EXPECT_EQ(out[17], Steps{17});            // flushed once
}

TEST(CommandFaultsTest, AWindowShorterThanItsDelaySendsAllItsCommandsAtItsEnd) {
  CommandFaults faults({delay(10, 3, 5)}, kJoint);  // steps 10..12, 5 steps late
  const std::vector<Steps> out = drive(faults, 15);
  for (std::uint32_t k = 10; k < 13; ++k) EXPECT_EQ(out[k], Steps{}) << k;
  EXPECT_EQ(out[13], (Steps{10, 11, 12, 13}));
  EXPECT_EQ(out[14], Steps{14});
}

TEST(CommandFaultsTest, AHeldCommandIsACopyTheCallerMayReuse) {
  CommandFaults faults({delay(0, 2, 1)}, kJoint);
  msg::JointCommand reused = command(0);
  Sent sent;
  faults.send(0, reused, sent);
  reused = command(1);  // the node fills one command object every step
  faults.send(1, reused, sent);
  reused = command(2);
  faults.send(2, reused, sent);
  EXPECT_EQ(sent.steps, (Steps{0, 1, 2}));  // Sent checks each one's torque and k1
}

TEST(CommandFaultsTest, TheLongestDelayKeepsEveryHeldCommandInItsRing) {
  const std::uint64_t d = contract::kMaxCommandDelaySteps;  // 256: the ring has d + 1 slots
  CommandFaults faults({delay(100, 600, d)}, kJoint);       // steps 100..699
  const std::vector<Steps> out = drive(faults, 701);
  for (std::uint32_t k = 100; k < 700; ++k) {
    EXPECT_EQ(out[k], k < 100 + d ? Steps{} : Steps{static_cast<std::uint32_t>(k - d)}) << k;
  }
  Steps end;  // 700 − d .. 699, then 700
  for (std::uint32_t s = 700 - d; s <= 700; ++s) end.push_back(s);
  EXPECT_EQ(out[700], end);
}

TEST(CommandFaultsTest, TheHeldCommandsWaitUntilNoWindowHoldsTheStep) {
  // A drop window right after a delay window: the delay window's last two commands go out only
  // after the drop window, at step 17.
  CommandFaults faults({delay(10, 4, 2), drop(14, 3)}, kJoint);
  const std::vector<Steps> out = drive(faults, 19);
  EXPECT_EQ(out[12], Steps{10});
  EXPECT_EQ(out[13], Steps{11});
  for (std::uint32_t k = 14; k < 17; ++k) EXPECT_EQ(out[k], Steps{}) << k;
  EXPECT_EQ(out[17], (Steps{12, 13, 17}));
  EXPECT_EQ(out[18], Steps{18});
}

TEST(CommandFaultsTest, AtMostKMaxWindowsApply) {
  std::vector<FaultSpec> script;
  for (std::uint64_t w = 0; w < CommandFaults::kMaxWindows + 6; ++w)
    script.push_back(drop(2 * w, 1));
  CommandFaults faults(script, kJoint);
  EXPECT_EQ(faults.windows().size(), CommandFaults::kMaxWindows);
  const std::uint64_t last = 2 * (CommandFaults::kMaxWindows - 1);  // the 64th window's step
  const std::vector<Steps> out = drive(faults, last + 3);
  EXPECT_EQ(out[last], Steps{});
  EXPECT_EQ(out[last + 2], Steps{static_cast<std::uint32_t>(last + 2)});  // the 65th: ignored
}

// Counts without allocating (Sent's vector would).
class Counted : public CommandOutlet {
 public:
  void write(const msg::JointCommand& /*c*/) override { ++count; }
  std::uint64_t count = 0;
};

TEST(CommandFaultsTest, SendingAllocatesNothing) {
  CommandFaults faults({drop(10, 20), delay(50, 300, 200), delay(400, 10, 3)}, kJoint);
  msg::JointCommand c = command(0);
  Counted outlet;
  const std::uint64_t before = testing::allocations();
  for (std::uint64_t k = 0; k < 500; ++k) {
    c.step(static_cast<std::uint32_t>(k));
    faults.send(k, c, outlet);
  }
  EXPECT_EQ(testing::allocations(), before);
  EXPECT_EQ(outlet.count, 500u - 20u);  // every command but the dropped ones, once
}

// ---------------------------------------------------------------------------------------------
// The same commands as the controller node: ControllerRun::send_command and the windows it took
// from the script, as they were before the extraction (controller_service/controller_node.cc),
// with the DataWriter replaced by the outlet, against CommandFaults, on seeded random scripts
// (overlapping and back-to-back windows, other joints', delays up to the longest).

class NodeBefore {
 public:
  NodeBefore(const std::vector<FaultSpec>& script, int joint) {
    for (const contract::FaultSpec& f : script) {
      if (f.joint == joint && (f.kind == contract::FaultSpec::Kind::kDropCommands ||
                               f.kind == contract::FaultSpec::Kind::kDelayCommands)) {
        if (windows_.size() < flushed_.size()) windows_.push_back(f);
      }
    }
  }
  void send_command(std::uint64_t k, const msg::JointCommand& command_, CommandOutlet& out) {
    for (const contract::FaultSpec& w : windows_) {
      if (k < w.step || k >= w.step + w.window_steps) continue;
      if (w.kind == contract::FaultSpec::Kind::kDropCommands) return;
      delayed_[k % delayed_.size()] = command_;  // sent when step k + delay_steps is answered
      if (k >= w.step + w.delay_steps) {
        out.write(delayed_[(k - w.delay_steps) % delayed_.size()]);
      }
      return;
    }
    // Past a delay window: what is still held goes out now, oldest first.
    for (const contract::FaultSpec& w : windows_) {
      if (w.kind != contract::FaultSpec::Kind::kDelayCommands ||
          flushed_[static_cast<std::size_t>(&w - &windows_[0])] || k < w.step + w.window_steps) {
        continue;
      }
      flushed_[static_cast<std::size_t>(&w - &windows_[0])] = true;
      const std::uint64_t end = w.step + w.window_steps;
      for (std::uint64_t s = end > w.delay_steps ? end - w.delay_steps : 0; s < end; ++s) {
        if (s >= w.step) out.write(delayed_[s % delayed_.size()]);
      }
    }
    out.write(command_);
  }

 private:
  std::vector<contract::FaultSpec> windows_;
  std::array<bool, 64> flushed_{};
  std::array<msg::JointCommand, contract::kMaxCommandDelaySteps + 1> delayed_;
};

// Every write, with the step it happened at and what it carried (a never-written ring slot
// carries a default command: step 0, torque 0).
struct Write {
  std::uint64_t at;
  std::uint32_t step;
  double torque;
  bool operator==(const Write& o) const {
    return at == o.at && step == o.step && torque == o.torque;
  }
};

class Trace : public CommandOutlet {
 public:
  void write(const msg::JointCommand& c) override { writes.push_back({at, c.step(), c.torque()}); }
  std::uint64_t at = 0;
  std::vector<Write> writes;
};

TEST(CommandFaultsTest, SendsAsTheControllerNodeDidOnRandomScripts) {
  std::uint64_t held_out = 0, silent = 0;
  for (std::uint32_t seed = 1; seed <= 100; ++seed) {
    std::mt19937_64 rng(seed);
    auto uniform = [&](std::uint64_t lo, std::uint64_t hi) {
      return std::uniform_int_distribution<std::uint64_t>(lo, hi)(rng);
    };
    const std::uint64_t steps = uniform(50, 1500);
    std::vector<FaultSpec> script;
    const std::uint64_t windows = seed % 10 == 0 ? 70 : uniform(0, 6);  // past kMaxWindows
    std::uint64_t at = 0;
    for (std::uint64_t w = 0; w < windows; ++w) {
      at += uniform(0, steps / 4);  // sorted by step, as resolve_basics leaves the script
      const int joint = uniform(0, 4) == 0 ? 1 : kJoint;
      const std::uint64_t length = uniform(1, seed % 3 == 0 ? 400 : 40);
      script.push_back(uniform(0, 2) == 0
                           ? drop(at, length, joint)
                           : delay(at, length,
                                   uniform(1, seed % 4 == 0 ? contract::kMaxCommandDelaySteps : 12),
                                   joint));
    }
    NodeBefore before(script, kJoint);
    CommandFaults after(script, kJoint);
    Trace expected, got;
    for (std::uint64_t k = 0; k < steps; ++k) {
      expected.at = got.at = k;
      const msg::JointCommand c = command(k);
      before.send_command(k, c, expected);
      const std::size_t written = got.writes.size();
      after.send(k, c, got);
      if (got.writes.size() == written) ++silent;
    }
    ASSERT_EQ(got.writes.size(), expected.writes.size()) << "seed " << seed;
    for (std::size_t i = 0; i < got.writes.size(); ++i) {
      ASSERT_EQ(got.writes[i], expected.writes[i]) << "seed " << seed << ", write " << i;
      if (got.writes[i].at != got.writes[i].step) ++held_out;
    }
  }
  // The scripts did hold commands back, and leave steps without a command.
  EXPECT_GT(held_out, 0u);
  EXPECT_GT(silent, 0u);
}

}  // namespace
}  // namespace armloop::controller
