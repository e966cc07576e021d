// The interface every joint controller implements (neuro_pid, fixed_pid, computed_torque).
//
// A controller of joint i is a discrete-time system stepped once per plant step k:
//   reads   JointInput  — joint i's measured q_i(k), q̇_i(k) and its reference at k and k+1;
//   writes  JointOutput — the torque u_i(k) [N·m], held by the plant over [t_k, t_k+1), and
//                          diagnostics (q̂_i(k+1), e_m, e*_u, K1..K3, adaptation flag);
//   state   everything it learned (weights, gains, delay lines, integral), owned by the object.
// Decentralized controllers read only their own joint. A centralized baseline (computed torque)
// additionally reads `arm`, the whole arm's measured state; decentralized ones ignore it.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "common/joint_vector.h"

namespace armloop::controller {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// The whole arm's measured state and reference at step k (centralized baselines only).
struct ArmSignals {
  JointVector q, qdot;               // measured [rad], [rad/s]
  JointVector q_d, qdot_d, qddot_d;  // reference and its derivatives at t_k
};

struct JointInput {
  std::uint64_t step = 0;           // k
  double q = 0.0;                   // measured q_i(k) [rad]
  double qdot = 0.0;                // measured q̇_i(k) [rad/s]
  double q_d = 0.0;                 // q_d,i(k) [rad]
  double q_d_next = 0.0;            // q_d,i(k+1) [rad] (the reference is known one step ahead)
  const ArmSignals* arm = nullptr;  // centralized baselines only; may be null otherwise
};

struct JointOutput {
  double u = 0.0;                       // u_i(k) [N·m]
  double q_hat_next = kNoValue;         // q̂_i(k+1), eq. 4 (NaN: the controller has no model)
  double model_error = kNoValue;        // e_m,i(k) = q_i(k) - q̂_i(k), eq. 5
  double command_error = kNoValue;      // e*_u,i(k+1), eqs. 7 and 12
  double model_sensitivity = kNoValue;  // ∂q̂_i(k+1)/∂u_i(k), eqs. 9-11
  double k1 = kNoValue, k2 = kNoValue, k3 = kNoValue;  // gains used for u_i(k), eq. 3
  bool adaptation_active = false;  // the gains were updated at this step (eq. 16)
};

class JointController {
 public:
  virtual ~JointController() = default;
  // One step. Never throws, never allocates; a non-finite input yields a finite, bounded output
  // (each controller documents its guard).
  virtual JointOutput step(const JointInput& in) = 0;
  // "neuro_pid/paper", "fixed_pid", "computed_torque": for records and tables.
  virtual std::string name() const = 0;
  // Number of steps on which a NaN/Inf guard fired (0 for a healthy run).
  virtual std::uint64_t guard_events() const { return 0; }

  // Checkpoint and resume (docs/faults.md): the whole state — learned weights, gains, delay
  // lines, PID memory — as state_size() doubles. save_state never allocates (a snapshot may be
  // taken between steps); restore_state takes the same layout back, and returns false (changing
  // nothing) if the size does not match or a value is not finite. A stateless controller has 0.
  virtual std::size_t state_size() const { return 0; }
  // Bumpless transfer after a resume (docs/faults.md, "Restart and resume"): the checkpoint is of
  // an earlier step, the plant is further on. Starts the controller's memory — PID error sum and
  // previous error, delay lines, the model's pending prediction — afresh at `in` (the plant's
  // state now), keeps what it learned (weights, gains), and sets the error sum so that its next
  // step at `in` gives `u_now` (the torque the plant applies now). Not on the per-step path.
  // A controller without memory does nothing.
  virtual void align(const JointInput& in, double u_now) {
    (void)in;
    (void)u_now;
  }
  virtual void save_state(double* out) const { (void)out; }
  virtual bool restore_state(const double* in, std::size_t size) {
    (void)in;
    return size == 0;
  }
};

}  // namespace armloop::controller
