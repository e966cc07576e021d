// LockstepBarrier: which joints a lockstep step waits for, the soft and loss timeouts, the resends
// to a rejoining controller, and how long the main thread may sleep; and, on random runs, the
// same decisions in the same order as the plant node's code it was taken from.
#include "plant_service/lockstep_barrier.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <ostream>
#include <random>
#include <tuple>
#include <vector>

#include "common/errors.h"

namespace armloop::plant {
namespace {

using Clock = LockstepBarrier::Clock;
using std::chrono::microseconds;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

const Clock::time_point kT0 = Clock::time_point{} + std::chrono::seconds(10);

Clock::time_point at(milliseconds ms) { return kT0 + ms; }

LockstepBarrierParams params(int n, bool end_run_on_loss = false) {
  LockstepBarrierParams p;
  p.joints = n;
  p.soft_timeout = milliseconds(100);
  p.loss_timeout = milliseconds(300);
  p.end_run_on_loss = end_run_on_loss;
  return p;
}

bool nothing_to_do(const BarrierActions& a) {
  return !a.loss_timeout && a.lose == 0 && a.late_rejoiners == 0 && a.resend == 0 &&
         !a.soft_timeout && !a.end_run && a.missing == 0;
}

TEST(LockstepBarrierTest, DefaultsAreThePlantNodesConstants) {
  const LockstepBarrierParams p;
  EXPECT_EQ(p.soft_timeout, milliseconds(100));
  EXPECT_EQ(p.loss_timeout, milliseconds(5000));
  EXPECT_EQ(p.resend_interval, milliseconds(20));
  EXPECT_EQ(p.max_wait, milliseconds(50));
  EXPECT_FALSE(p.end_run_on_loss);
  EXPECT_EQ(LockstepBarrier::kMinWait, microseconds(100));
  EXPECT_NO_THROW(p.validate());
}

TEST(LockstepBarrierTest, EveryJointAnsweringCompletesTheStep) {
  LockstepBarrier b(params(3));
  EXPECT_EQ(b.all_joints(), 0b111u);
  b.begin_step(7, 0, kT0);
  EXPECT_EQ(b.step(), 7u);
  EXPECT_EQ(b.expected(), 0b111u);
  EXPECT_EQ(b.have(), 0u);
  b.answered(2);
  b.answered(0);
  EXPECT_FALSE(b.complete());
  b.answered(1);
  EXPECT_TRUE(b.complete());
  EXPECT_EQ(b.have(), 0b111u);
  b.finish_step();
  b.begin_step(8, 0, at(milliseconds(1)));  // the next step waits for every joint again
  EXPECT_EQ(b.have(), 0u);
  EXPECT_FALSE(b.complete());
  b.answered_joints(0b101u);
  EXPECT_FALSE(b.complete());
  b.answered_joints(0b010u);
  EXPECT_TRUE(b.complete());
}

TEST(LockstepBarrierTest, ARepeatedOrOutOfRangeAnswerIsHarmless) {
  LockstepBarrier b(params(2));
  b.begin_step(0, 0, kT0);
  b.answered(0);
  b.answered(0);
  b.answered(-1);
  b.answered(2);
  b.answered(31);
  b.answered_joints(~0u & ~0b10u);  // bits of no joint
  EXPECT_EQ(b.have(), 0b01u);
  EXPECT_FALSE(b.complete());
  b.answered(1);
  b.answered(1);
  EXPECT_TRUE(b.complete());
  b.rejoin(-1);
  b.rejoin(2);
  EXPECT_EQ(b.rejoining(), 0u);
}

TEST(LockstepBarrierTest, ALostJointIsNotWaitedFor) {
  LockstepBarrier b(params(3));
  b.begin_step(4, 0b010u, kT0);
  EXPECT_EQ(b.expected(), 0b101u);
  b.answered(0);
  b.answered(2);
  EXPECT_TRUE(b.complete());
  // Its answer (a restarted controller not yet READY) counts as had, not as awaited.
  b.finish_step();
  b.begin_step(5, 0b010u, at(milliseconds(1)));
  b.answered(1);
  EXPECT_FALSE(b.complete());
  EXPECT_EQ(b.have(), 0b010u);
}

TEST(LockstepBarrierTest, EveryJointLostCompletesTheStepAtOnce) {
  LockstepBarrier b(params(2));
  b.begin_step(0, 0b11u, kT0);
  EXPECT_EQ(b.expected(), 0u);
  EXPECT_TRUE(b.complete());
}

TEST(LockstepBarrierTest, ARejoiningJointIsWaitedForUntilItAnswers) {
  LockstepBarrier b(params(3));
  b.begin_step(10, 0b100u, kT0);
  EXPECT_EQ(b.expected(), 0b011u);
  // READY seen while the step is under way: the step under way does not wait for it...
  b.rejoin(2);
  EXPECT_EQ(b.rejoining(), 0b100u);
  EXPECT_EQ(b.expected(), 0b011u);
  b.answered(0);
  b.answered(1);
  EXPECT_TRUE(b.complete());
  b.finish_step();
  EXPECT_EQ(b.rejoining(), 0b100u);  // it did not answer step 10
  // ...the next one does, though the safe hold still has it lost.
  b.begin_step(11, 0b100u, at(milliseconds(2)));
  EXPECT_EQ(b.expected(), 0b111u);
  b.answered(0);
  b.answered(1);
  EXPECT_FALSE(b.complete());
  b.answered(2);
  EXPECT_TRUE(b.complete());
  EXPECT_EQ(b.rejoining(), 0b100u);  // until the step is done
  b.finish_step();
  EXPECT_EQ(b.rejoining(), 0u);
  // Back in the loop: waited for as a live joint, or not at all while the hold still has it lost
  // (it hands over at the step it answered).
  b.begin_step(12, 0u, at(milliseconds(3)));
  EXPECT_EQ(b.expected(), 0b111u);
  b.begin_step(12, 0b100u, at(milliseconds(3)));
  EXPECT_EQ(b.expected(), 0b011u);
}

TEST(LockstepBarrierTest, TheSoftTimeoutIsSaidOncePerStepAndAgainOnTheNext) {
  LockstepBarrier b(params(2));
  b.begin_step(0, 0, kT0);
  EXPECT_TRUE(nothing_to_do(b.check_clock(at(milliseconds(50)))));
  EXPECT_TRUE(nothing_to_do(b.check_clock(at(milliseconds(100)))));  // not past it yet
  BarrierActions a = b.check_clock(at(milliseconds(100)) + nanoseconds(1));
  EXPECT_TRUE(a.soft_timeout);
  EXPECT_FALSE(a.loss_timeout);
  EXPECT_EQ(a.resend, 0u);
  a.soft_timeout = false;
  EXPECT_TRUE(nothing_to_do(a));
  EXPECT_FALSE(b.check_clock(at(milliseconds(150))).soft_timeout);
  EXPECT_FALSE(b.check_clock(at(milliseconds(299))).soft_timeout);
  b.answered(0);
  b.answered(1);
  b.finish_step();
  // The next step counts from its own start.
  b.begin_step(1, 0, at(milliseconds(299)));
  EXPECT_FALSE(b.check_clock(at(milliseconds(399))).soft_timeout);
  EXPECT_TRUE(b.check_clock(at(milliseconds(400))).soft_timeout);
  EXPECT_FALSE(b.check_clock(at(milliseconds(401))).soft_timeout);
}

TEST(LockstepBarrierTest, TheLossTimeoutLosesTheMissingJointsAndTheStepGoesOn) {
  LockstepBarrier b(params(4));
  b.begin_step(3, 0b1000u, kT0);  // joint 3 already lost
  b.answered(1);
  EXPECT_TRUE(b.check_clock(at(milliseconds(200))).soft_timeout);
  EXPECT_FALSE(b.check_clock(at(milliseconds(300))).loss_timeout);  // not past it yet
  const BarrierActions a = b.check_clock(at(milliseconds(300)) + nanoseconds(1));
  EXPECT_TRUE(a.loss_timeout);
  EXPECT_FALSE(a.end_run);
  EXPECT_EQ(a.missing, 0b0101u);
  EXPECT_EQ(a.lose, 0b0101u);
  EXPECT_EQ(a.late_rejoiners, 0u);
  EXPECT_FALSE(a.soft_timeout);
  EXPECT_EQ(a.resend, 0u);
  EXPECT_EQ(b.expected(), 0b0010u);  // the step goes on with the one that answered
  EXPECT_TRUE(b.complete());
}

TEST(LockstepBarrierTest, TheLossComesFirstAndAlone) {
  // Past every deadline at the first look: neither the soft warning nor a resend.
  LockstepBarrier b(params(2));
  b.rejoin(1);
  b.begin_step(0, 0b10u, kT0);
  const BarrierActions a = b.check_clock(at(milliseconds(1000)));
  EXPECT_TRUE(a.loss_timeout);
  EXPECT_FALSE(a.soft_timeout);
  EXPECT_EQ(a.resend, 0u);
  EXPECT_EQ(a.missing, 0b11u);
  EXPECT_EQ(a.lose, 0b01u);
  EXPECT_EQ(a.late_rejoiners, 0b10u);
  EXPECT_EQ(b.expected(), 0u);
  EXPECT_TRUE(b.complete());
}

TEST(LockstepBarrierTest, ARejoiningJointThatMissesTheLossTimeoutIsReportedNotLost) {
  LockstepBarrier b(params(3));
  b.rejoin(2);
  b.begin_step(20, 0b100u, kT0);
  EXPECT_EQ(b.expected(), 0b111u);
  b.answered(0);
  b.answered(1);
  const BarrierActions a = b.check_clock(at(milliseconds(301)));
  EXPECT_TRUE(a.loss_timeout);
  EXPECT_EQ(a.missing, 0b100u);
  EXPECT_EQ(a.late_rejoiners, 0b100u);
  EXPECT_EQ(a.lose, 0u);
  EXPECT_EQ(b.rejoining(), 0u);  // no longer waited for until it reports READY again
  EXPECT_EQ(b.expected(), 0b011u);
  EXPECT_TRUE(b.complete());
  b.finish_step();
  b.begin_step(21, 0b100u, at(milliseconds(302)));
  EXPECT_EQ(b.expected(), 0b011u);
}

TEST(LockstepBarrierTest, EndRunOnLossReportsTheMissingJointsAndChangesNothing) {
  LockstepBarrier b(params(3, true));
  b.rejoin(2);
  b.begin_step(5, 0b100u, kT0);
  b.answered(1);
  const BarrierActions a = b.check_clock(at(milliseconds(301)));
  EXPECT_TRUE(a.loss_timeout);
  EXPECT_TRUE(a.end_run);
  EXPECT_EQ(a.missing, 0b101u);
  EXPECT_EQ(a.lose, 0u);
  EXPECT_EQ(a.late_rejoiners, 0u);
  EXPECT_FALSE(a.soft_timeout);
  EXPECT_EQ(a.resend, 0u);
  EXPECT_EQ(b.expected(), 0b111u);
  EXPECT_EQ(b.rejoining(), 0b100u);
  EXPECT_FALSE(b.complete());
}

TEST(LockstepBarrierTest, ResendsEvery20MsOnlyToRejoiningJointsThatHaveNotAnswered) {
  LockstepBarrier quiet(params(3));
  quiet.begin_step(0, 0, kT0);
  EXPECT_TRUE(nothing_to_do(quiet.check_clock(at(milliseconds(25)))));  // nobody rejoining

  LockstepBarrier b(params(4));
  b.rejoin(1);
  b.rejoin(3);
  b.begin_step(9, 0b1010u, kT0);
  b.answered(0);
  EXPECT_EQ(b.check_clock(at(milliseconds(20))).resend, 0u);  // not past 20 ms yet
  EXPECT_EQ(b.check_clock(at(milliseconds(20)) + nanoseconds(1)).resend, 0b1010u);
  EXPECT_EQ(b.check_clock(at(milliseconds(30))).resend, 0u);  // 20 ms from the resend
  b.answered(3);
  EXPECT_EQ(b.check_clock(at(milliseconds(41))).resend, 0b0010u);  // joint 3 answered
  b.answered(1);
  // Every rejoining joint answered (the step still waits for joint 2): the resend is due, to
  // nobody, and the interval starts again.
  EXPECT_EQ(b.check_clock(at(milliseconds(62))).resend, 0u);
  EXPECT_EQ(b.next_check(at(milliseconds(62))), milliseconds(20));
  // A step that started later resends 20 ms after its own start.
  b.answered(2);
  b.finish_step();
  EXPECT_EQ(b.rejoining(), 0u);
  b.rejoin(2);
  b.begin_step(10, 0b0100u, at(milliseconds(70)));
  EXPECT_EQ(b.check_clock(at(milliseconds(85))).resend, 0u);
  EXPECT_EQ(b.check_clock(at(milliseconds(91))).resend, 0b0100u);
}

TEST(LockstepBarrierTest, NextCheckIsTheNearestDeadlineWithinMaxWaitAndKMinWait) {
  LockstepBarrier b(params(2));  // soft 100 ms, loss 300 ms
  b.begin_step(0, 0, kT0);
  EXPECT_EQ(b.next_check(kT0), milliseconds(50));                             // max_wait
  EXPECT_EQ(b.next_check(at(milliseconds(70))), milliseconds(30));            // the soft deadline
  EXPECT_EQ(b.next_check(at(milliseconds(100))), LockstepBarrier::kMinWait);  // due now
  EXPECT_EQ(b.next_check(at(milliseconds(100)) - microseconds(40)), LockstepBarrier::kMinWait);
  EXPECT_TRUE(b.check_clock(at(milliseconds(101))).soft_timeout);
  // Said: the loss deadline next.
  EXPECT_EQ(b.next_check(at(milliseconds(101))), milliseconds(50));
  EXPECT_EQ(b.next_check(at(milliseconds(280))), milliseconds(20));
  EXPECT_EQ(b.next_check(at(milliseconds(300))), LockstepBarrier::kMinWait);
  EXPECT_EQ(b.next_check(at(milliseconds(900))), LockstepBarrier::kMinWait);  // long past

  // A rejoining joint: the next resend.
  LockstepBarrier r(params(2));
  r.rejoin(1);
  r.begin_step(0, 0b10u, kT0);
  EXPECT_EQ(r.next_check(kT0), milliseconds(20));
  EXPECT_EQ(r.next_check(at(milliseconds(15))), milliseconds(5));
  EXPECT_EQ(r.check_clock(at(milliseconds(21))).resend, 0b10u);
  EXPECT_EQ(r.next_check(at(milliseconds(21))), milliseconds(20));
  EXPECT_EQ(r.next_check(at(milliseconds(45))), LockstepBarrier::kMinWait);  // resend overdue

  // A short loss timeout below the soft one.
  LockstepBarrierParams p = params(1);
  p.loss_timeout = milliseconds(30);
  LockstepBarrier s(p);
  s.begin_step(0, 0, kT0);
  EXPECT_EQ(s.next_check(at(milliseconds(10))), milliseconds(20));

  // Other max_wait and resend_interval values are honoured.
  p = params(1);
  p.max_wait = milliseconds(7);
  p.resend_interval = milliseconds(3);
  LockstepBarrier m(p);
  m.rejoin(0);
  m.begin_step(0, 1u, kT0);
  EXPECT_EQ(m.next_check(kT0), milliseconds(3));
  EXPECT_EQ(m.check_clock(at(milliseconds(4))).resend, 1u);
  m.answered(0);
  m.finish_step();
  m.begin_step(1, 0u, at(milliseconds(4)));
  EXPECT_EQ(m.next_check(at(milliseconds(4))), milliseconds(7));
}

TEST(LockstepBarrierTest, ThirtyOneJoints) {
  LockstepBarrier b(params(31));
  EXPECT_EQ(b.all_joints(), 0x7fffffffu);
  b.begin_step(0, 1u << 30, kT0);
  EXPECT_EQ(b.expected(), 0x3fffffffu);
  for (int j = 0; j < 30; ++j) b.answered(j);
  EXPECT_TRUE(b.complete());
  b.rejoin(30);
  b.finish_step();
  b.begin_step(1, 1u << 30, at(milliseconds(1)));
  EXPECT_EQ(b.expected(), 0x7fffffffu);
  for (int j = 0; j < 29; ++j) b.answered(j);
  const BarrierActions a = b.check_clock(at(milliseconds(302)));
  EXPECT_EQ(a.missing, (1u << 29) | (1u << 30));
  EXPECT_EQ(a.lose, 1u << 29);
  EXPECT_EQ(a.late_rejoiners, 1u << 30);
  EXPECT_TRUE(b.complete());
}

TEST(LockstepBarrierTest, ValidateRejectsJointsOutOf1To31AndNonPositiveDurations) {
  const auto rejects = [](LockstepBarrierParams p) {
    EXPECT_THROW(p.validate(), ConfigError);
    EXPECT_THROW(LockstepBarrier{p}, ConfigError);
  };
  for (int n : {0, -1, 32, 33}) {
    LockstepBarrierParams p;
    p.joints = n;
    rejects(p);
  }
  for (int n : {1, 16, 31}) {
    LockstepBarrierParams p;
    p.joints = n;
    EXPECT_NO_THROW(p.validate()) << n;
  }
  for (auto ms : {milliseconds(0), milliseconds(-5)}) {
    LockstepBarrierParams p;
    p.soft_timeout = ms;
    rejects(p);
    p = {};
    p.loss_timeout = ms;
    rejects(p);
    p = {};
    p.resend_interval = ms;
    rejects(p);
    p = {};
    p.max_wait = ms;
    rejects(p);
  }
  LockstepBarrierParams p;
  p.joints = 40;
  try {
    p.validate();
    ADD_FAILURE() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "lockstep: joints must be in 1..31, got 40");
  }
  p = {};
  p.loss_timeout = milliseconds(0);
  try {
    p.validate();
    ADD_FAILURE() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "lockstep: the loss timeout must be > 0 ms, got 0");
  }
}

TEST(LockstepBarrierTest, ASoftTimeoutAtOrAboveTheLossTimeoutIsAllowedAndNeverSaid) {
  // The node's flags and the scenario's lockstep_timeout_s are independent: --hard-timeout-ms 50
  // with the default soft 100 ms runs today; the loss then always comes first.
  for (auto soft : {milliseconds(50), milliseconds(100)}) {
    LockstepBarrierParams p = params(2);
    p.soft_timeout = soft;
    p.loss_timeout = milliseconds(50);
    ASSERT_NO_THROW(p.validate());
    LockstepBarrier b(p);
    b.begin_step(0, 0, kT0);
    b.answered(0);
    EXPECT_TRUE(nothing_to_do(b.check_clock(at(milliseconds(50)))));
    const BarrierActions a = b.check_clock(at(milliseconds(51)));
    EXPECT_TRUE(a.loss_timeout);
    EXPECT_FALSE(a.soft_timeout);
    EXPECT_EQ(a.lose, 0b10u);
  }
}

// ---------------------------------------------------------------------------------------------
// The same decisions as the plant node: PlantRun's lockstep code as it was before the extraction
// (plant_service/plant_node.cc: begin_step, progress, check_step_clock, next_clock_check,
// on_samples, watch_peers), with DDS, logging and the safe hold replaced by a trace and a model,
// against the adapter over LockstepBarrier that is to replace it, on seeded random runs.

struct Event {
  char what;  // A advance, L lose, W late rejoiner, R resend, S soft, E end run, J rejoin, D done
  std::uint64_t k;
  std::uint64_t value;  // joint, mask, or a duration [ns]
  std::int64_t t_ns;    // when, from kT0
  bool operator==(const Event& o) const {
    return std::tie(what, k, value, t_ns) == std::tie(o.what, o.k, o.value, o.t_ns);
  }
};
std::ostream& operator<<(std::ostream& os, const Event& e) {
  return os << e.what << " k=" << e.k << " v=" << e.value << " t=" << e.t_ns;
}

// What the safe hold shows the barrier: a joint is lost from lose() until it answers a step
// that is then applied (the hand-over begins; SafeHold::apply).
struct HoldModel {
  std::uint32_t lost = 0;
};

struct Knobs {
  int n = 3;
  milliseconds soft{100}, loss{300};
  bool end_run_on_loss = false;
  std::uint64_t steps = 400;
};

class NodeBase {
 public:
  explicit NodeBase(const Knobs& knobs) : x_(knobs) {}
  virtual ~NodeBase() = default;
  std::vector<Event> trace;
  bool finished() const { return finished_; }
  // A controller that came back reports READY; the node sees it at its next look at the peers.
  void ready(int j) { pending_ready_ |= 1u << j; }
  virtual void start(Clock::time_point now) = 0;
  virtual void on_samples(int j, Clock::time_point now) = 0;  // an accepted command of step k_
  virtual void check_step_clock(Clock::time_point now) = 0;
  virtual Clock::duration next_clock_check(Clock::time_point now) const = 0;

 protected:
  void log(char what, std::uint64_t value, Clock::time_point now) {
    trace.push_back({what, k_, value, (now - kT0).count()});
  }
  // watch_peers' READY handling; `rejoin` marks the joint (the node's rejoining_ |= 1u << j).
  template <typename F>
  void watch_peers(Clock::time_point now, F rejoin) {
    for (int j = 0; j < x_.n; ++j) {
      if (!(pending_ready_ & (1u << j))) continue;
      if (hold_.lost & (1u << j)) {
        rejoin(j);
        log('J', static_cast<std::uint64_t>(j), now);
      }
    }
    pending_ready_ = 0;
  }
  void advance(std::uint32_t have, Clock::time_point now) {
    hold_.lost &= ~have;
    log('A', 0, now);
  }
  void end_run(char what, std::uint64_t value, Clock::time_point now) {
    finished_ = true;
    log(what, value, now);
  }

  Knobs x_;
  HoldModel hold_;
  std::uint64_t k_ = 0;
  bool finished_ = false;
  std::uint32_t pending_ready_ = 0;
};

// PlantRun's lockstep logic before the extraction, line for line.
class NodeBefore final : public NodeBase {
 public:
  using NodeBase::NodeBase;
  void start(Clock::time_point now) override {
    k_ = 0;
    if (begin_step(now)) progress(now);
  }
  void on_samples(int j, Clock::time_point now) override {
    if (finished_) return;
    have_ |= 1u << j;  // take_commands_of
    progress(now);
  }
  void check_step_clock(Clock::time_point now) override {
    const auto waited = now - step_start_;
    if (waited > x_.loss) {
      const std::uint32_t missing = expected_ & ~have_;
      if (x_.end_run_on_loss) {
        end_run('E', missing, now);
        return;
      }
      for (int i = 0; i < x_.n; ++i) {
        if (!(missing & (1u << i))) continue;
        if (rejoining_ & (1u << i)) {
          log('W', static_cast<std::uint64_t>(i), now);
        } else {
          hold_.lost |= 1u << i;  // hold_.lose(i, k_)
          log('L', static_cast<std::uint64_t>(i), now);
        }
      }
      rejoining_ &= ~missing;
      expected_ &= have_;
      progress(now);
      return;
    }
    if (rejoining_ && now - republished_ > std::chrono::milliseconds(20)) {
      // republish_joint_states: a mask of 0 writes nothing
      if (rejoining_ & ~have_) log('R', rejoining_ & ~have_, now);
      republished_ = now;
    }
    if (!warned_ && waited > x_.soft) {
      warned_ = true;
      log('S', 0, now);
    }
  }
  Clock::duration next_clock_check(Clock::time_point now) const override {
    Clock::time_point next = now + std::chrono::milliseconds(50);
    next = std::min(next, step_start_ + x_.loss);
    if (!warned_) next = std::min(next, step_start_ + x_.soft);
    if (rejoining_) next = std::min(next, republished_ + std::chrono::milliseconds(20));
    return std::max(next - now, Clock::duration(std::chrono::microseconds(100)));
  }

 private:
  bool begin_step(Clock::time_point now) {
    step_start_ = now;
    if ((k_ % 64) == 0 || hold_.lost != 0) {
      watch_peers(now, [this](int j) { rejoining_ |= 1u << j; });
    }
    expected_ = (all_joints() & ~hold_.lost) | rejoining_;
    have_ = 0;
    republished_ = step_start_;
    warned_ = false;
    return true;
  }
  void progress(Clock::time_point now) {
    while (!finished_ && (have_ & expected_) == expected_) {
      rejoining_ &= ~have_;
      advance(have_, now);
      if (++k_ == x_.steps) {
        end_run('D', 0, now);
        return;
      }
      if (!begin_step(now)) return;
    }
  }
  std::uint32_t all_joints() const { return x_.n >= 32 ? ~0u : (1u << x_.n) - 1u; }

  Clock::time_point step_start_, republished_;
  std::uint32_t expected_ = 0, have_ = 0, rejoining_ = 0;
  bool warned_ = false;
};

// The adapter over LockstepBarrier (the sketch handed over for plant_node.cc).
class NodeAfter final : public NodeBase {
 public:
  explicit NodeAfter(const Knobs& knobs) : NodeBase(knobs), barrier_(barrier_params(knobs)) {}
  void start(Clock::time_point now) override {
    k_ = 0;
    if (begin_step(now)) progress(now);
  }
  void on_samples(int j, Clock::time_point now) override {
    if (finished_) return;
    std::uint32_t got = 0;
    got |= 1u << j;  // take_commands_of(channel, k_, got)
    barrier_.answered_joints(got);
    progress(now);
  }
  void check_step_clock(Clock::time_point now) override {
    const BarrierActions a = barrier_.check_clock(now);
    if (a.loss_timeout) {
      if (a.end_run) {
        end_run('E', a.missing, now);
        return;
      }
      for (int i = 0; i < x_.n; ++i) {
        if (!(a.missing & (1u << i))) continue;
        if (a.late_rejoiners & (1u << i)) {
          log('W', static_cast<std::uint64_t>(i), now);
        } else {
          hold_.lost |= 1u << i;  // hold_.lose(i, k_)
          log('L', static_cast<std::uint64_t>(i), now);
        }
      }
      progress(now);
      return;
    }
    if (a.resend != 0) log('R', a.resend, now);  // republish_joint_states(a.resend)
    if (a.soft_timeout) log('S', 0, now);
  }
  Clock::duration next_clock_check(Clock::time_point now) const override {
    return barrier_.next_check(now);
  }

 private:
  static LockstepBarrierParams barrier_params(const Knobs& x) {
    LockstepBarrierParams p;
    p.joints = x.n;
    p.soft_timeout = x.soft;
    p.loss_timeout = x.loss;
    p.end_run_on_loss = x.end_run_on_loss;
    return p;
  }
  bool begin_step(Clock::time_point now) {
    const Clock::time_point start = now;  // Clock::now(), first
    if ((k_ % 64) == 0 || hold_.lost != 0) {
      watch_peers(now, [this](int j) { barrier_.rejoin(j); });
    }
    barrier_.begin_step(k_, hold_.lost, start);
    return true;
  }
  void progress(Clock::time_point now) {
    while (!finished_ && barrier_.complete()) {
      barrier_.finish_step();
      advance(barrier_.have(), now);
      if (++k_ == x_.steps) {
        end_run('D', 0, now);
        return;
      }
      if (!begin_step(now)) return;
    }
  }

  LockstepBarrier barrier_;
};

// One seeded run: controllers that answer late, die and come back; the main thread waking when
// next_clock_check says (or earlier, on a spurious wake-up). Both nodes see the same inputs.
std::vector<Event> drive(NodeBase& node, const Knobs& x, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<>(lo, hi)(rng); };
  Clock::time_point now = kT0;
  std::uint32_t dead = 0;
  node.start(now);
  for (int event = 0; event < 6000 && !node.finished(); ++event) {
    const int r = uniform(0, 99);
    if (r < 55) {  // a command arrives (a dead controller sends none)
      now += microseconds(uniform(0, 3000));
      const int j = uniform(0, x.n - 1);
      if (!(dead & (1u << j))) node.on_samples(j, now);
    } else if (r < 58) {  // a controller dies, or comes back and reports READY
      const int j = uniform(0, x.n - 1);
      dead ^= 1u << j;
      if (!(dead & (1u << j))) node.ready(j);
    } else if (r < 60) {  // a READY seen again (a status heartbeat)
      node.ready(uniform(0, x.n - 1));
    } else {  // the main thread wakes: on time, or early
      const Clock::duration wait = node.next_clock_check(now);
      node.trace.push_back({'N', 0, static_cast<std::uint64_t>(wait.count()), 0});
      now += r < 90 ? wait : wait / uniform(2, 5);
      node.check_step_clock(now);
    }
  }
  return node.trace;
}

TEST(LockstepBarrierTest, DecidesAsThePlantNodeDidOnRandomRuns) {
  int counts[128] = {};
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    for (bool end_run : {false, true}) {
      Knobs x;
      x.n = 1 + static_cast<int>(seed % 5);
      x.end_run_on_loss = end_run && seed % 3 == 0;
      if (seed % 7 == 0) x.soft = milliseconds(400);  // soft above the loss timeout
      if (seed % 11 == 0) x.loss = milliseconds(40);
      NodeBefore before(x);
      NodeAfter after(x);
      const std::vector<Event> expected = drive(before, x, seed);
      const std::vector<Event> got = drive(after, x, seed);
      ASSERT_EQ(got.size(), expected.size()) << "seed " << seed;
      for (std::size_t i = 0; i < got.size(); ++i) {
        ASSERT_EQ(got[i], expected[i]) << "seed " << seed << ", event " << i;
      }
      for (const Event& e : got) ++counts[static_cast<unsigned char>(e.what)];
    }
  }
  // The runs did reach every decision.
  for (char what : {'A', 'L', 'W', 'R', 'S', 'E', 'J', 'D', 'N'}) {
    EXPECT_GT(counts[static_cast<unsigned char>(what)], 0) << what;
  }
}

}  // namespace
}  // namespace armloop::plant
