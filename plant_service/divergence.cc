#include "plant_service/divergence.h"

#include <cstdio>

namespace armloop::plant {

std::string Divergence::describe(const DivergenceBounds& b) const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "joint %d at step %llu: %s = %.6g %s (bound %g)", joint,
                static_cast<unsigned long long>(step), quantity(), value, rate ? "rad/s" : "rad",
                rate ? b.max_abs_qdot_rad_s : b.max_abs_q_rad);
  return buf;
}

}  // namespace armloop::plant
