// The simulated arm over time: ArmDynamics (immutable model) + PlantState (what changes).
//
// Reads:  joint torques τ(k) [N·m], held constant over [t_k, t_k+1) (zero-order hold).
// Writes: state (q, q̇)(k+1) after one classical RK4 step of length dt.
// Events: the payload mass may change at a step boundary; q and q̇ are kept (the object is grasped
//         without impact), only the dynamics change from then on.
#pragma once

#include <cstdint>

#include "common/joint_vector.h"
#include "plant_service/arm_dynamics.h"

namespace armloop::plant {

struct PlantState {
  JointVector q;            // joint angles [rad]
  JointVector qdot;         // joint rates [rad/s]
  double payload_kg = 0.0;  // extra point mass at the distal end of the last link [kg]
  std::uint64_t step = 0;   // k; time is k * dt
};

class Plant {
 public:
  // Throws ConfigError if `params` are invalid, the state has the wrong size or is not finite, or
  // the payload is negative.
  Plant(const ArmParams& params, const JointVector& q0, const JointVector& qdot0,
        double payload_kg = 0.0);

  // Advances one step with torque `tau` (size n, finite: the caller guarantees it).
  void step(const JointVector& tau);

  // Changes the payload from the current step on. Returns false (and changes nothing) unless
  // `kg` is finite and >= 0.
  bool set_payload(double kg);

  const PlantState& state() const { return state_; }
  const ArmDynamics& dynamics() const { return dynamics_; }
  double time() const { return static_cast<double>(state_.step) * dynamics_.dt(); }
  int joint_count() const { return dynamics_.joint_count(); }

 private:
  ArmDynamics dynamics_;
  PlantState state_;
};

// One classical 4th-order Runge-Kutta step of q̈ = f(q, q̇, τ) with τ held; exposed for tests.
void rk4_step(const ArmDynamics& dynamics, double dt, const JointVector& tau, double payload_kg,
              JointVector& q, JointVector& qdot);

}  // namespace armloop::plant
