#include "controller_service/pid_gains.h"

#include <cmath>
#include <string>

#include "common/errors.h"

namespace armloop::controller {

PidGains triple_pole_gains(double nominal_inertia, double omega, double dt) {
  const auto check = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw ConfigError(std::string("PID pole placement: ") + name +
                        " must be finite and > 0, got " + std::to_string(v));
    }
  };
  check(nominal_inertia, "nominal inertia J");
  check(omega, "omega");
  check(dt, "dt");
  const double j = nominal_inertia;
  return PidGains(-3.0 * j * omega * omega, -j * omega * omega * omega * dt, -3.0 * j * omega / dt);
}

}  // namespace armloop::controller
