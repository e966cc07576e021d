// When a run has diverged (docs/faults.md, "Verdicts"): a true joint angle or rate that is not
// finite, or beyond the scenario's bounds (DivergenceBounds). The plant stops the run at the first
// such state; the in-process runner and the supervisor's recorder apply the same check to the same
// state, so every mode names the same joint, step and value. Pure; no allocation.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace armloop::plant {

struct DivergenceBounds {
  double max_abs_q_rad = 100.0;       // |q_i| [rad]: 16 turns, far beyond any tracked reference
  double max_abs_qdot_rad_s = 200.0;  // |q̇_i| [rad/s]: beyond any drive (about 1 900 rpm)
};

struct Divergence {
  std::uint64_t step = 0;  // the state's step k
  int joint = 0;           // 1-based
  bool rate = false;       // q̇ (else q)
  double value = 0.0;      // the offending value (NaN, ±inf, or beyond the bound)

  const char* quantity() const { return rate ? "qdot" : "q"; }
  // "joint 2 at step 1234: qdot = -3.1e+02 rad/s (bound 200)"
  std::string describe(const DivergenceBounds& b) const;
};

// The first joint (base to tip; q before q̇) of the n-joint state at step k that is out of bounds,
// or nullopt. `q` and `qdot` hold at least n values.
inline std::optional<Divergence> find_divergence(const DivergenceBounds& b, int n, const double* q,
                                                 const double* qdot, std::uint64_t step) {
  for (int i = 0; i < n; ++i) {
    // !(|x| <= bound) is true for NaN as well.
    if (!(std::abs(q[i]) <= b.max_abs_q_rad)) return Divergence{step, i + 1, false, q[i]};
    if (!(std::abs(qdot[i]) <= b.max_abs_qdot_rad_s)) return Divergence{step, i + 1, true, qdot[i]};
  }
  return std::nullopt;
}

}  // namespace armloop::plant
