// Baseline: the PID law of eq. (3) with constant gains (by default the adaptive PID's initial
// gains: a triple pole at ω on the nominal inertia). Decentralized, like the neuro-PID.
#pragma once

#include <optional>

#include "controller_service/joint_controller.h"
#include "controller_service/pid_gains.h"
#include "controller_service/pid_law.h"
#include "controller_service/state_archive.h"

namespace armloop::controller {

class FixedPid final : public StatefulController<FixedPid> {
 public:
  // Throws ConfigError if a gain is not finite.
  // `torque_limit`: the PID stops integrating while its torque is beyond it (PidLaw::saturate).
  explicit FixedPid(const PidGains& gains, std::optional<double> torque_limit = std::nullopt);
  JointOutput step(const JointInput& in) override;
  std::string name() const override { return "fixed_pid"; }
  std::uint64_t guard_events() const override { return guard_events_; }
  void align(const JointInput& in, double u_now) override;

 private:
  friend class StatefulController<FixedPid>;
  template <class Self, class A>
  static void visit_state(Self& s, A& a) {
    PidLaw::visit_state(s.pid_, a);
    a(s.last_u_);
    a(s.guard_events_);
  }

  PidGains gains_;
  std::optional<double> torque_limit_;
  PidLaw pid_;
  double last_u_ = 0.0;
  std::uint64_t guard_events_ = 0;
};

}  // namespace armloop::controller
