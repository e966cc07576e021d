#include "plant_service/arm_params.h"

#include <cmath>
#include <sstream>
#include <string>

#include "common/errors.h"
#include "common/joint_vector.h"

namespace armloop::plant {
namespace {

[[noreturn]] void reject(const std::string& field, const std::string& rule, double value) {
  std::ostringstream msg;
  msg << "arm parameter " << field << ": must be " << rule << ", got " << value;
  throw ConfigError(msg.str());
}

}  // namespace

void ArmParams::validate() const {
  const auto n = link_lengths.size();
  if (n < 1 || n > static_cast<std::size_t>(kMaxJoints)) {
    reject("link_lengths (count)", "1.." + std::to_string(kMaxJoints), static_cast<double>(n));
  }
  if (link_masses.size() != n) {
    reject("link_masses (count)", "equal to the number of links (" + std::to_string(n) + ")",
           static_cast<double>(link_masses.size()));
  }
  if (!viscous_friction.empty() && viscous_friction.size() != n) {
    reject("viscous_friction (count)", "0 or the number of links (" + std::to_string(n) + ")",
           static_cast<double>(viscous_friction.size()));
  }
  if (!drive_inertia.empty() && drive_inertia.size() != n) {
    reject("drive_inertia (count)", "0 or the number of links (" + std::to_string(n) + ")",
           static_cast<double>(drive_inertia.size()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string idx = "[" + std::to_string(i + 1) + "]";
    if (!drive_inertia.empty() && (!std::isfinite(drive_inertia[i]) || drive_inertia[i] < 0.0)) {
      reject("drive_inertia" + idx, "finite and >= 0 kg·m²", drive_inertia[i]);
    }
    if (!std::isfinite(link_lengths[i]) || link_lengths[i] <= 0.0) {
      reject("link_lengths" + idx, "finite and > 0 m", link_lengths[i]);
    }
    if (!std::isfinite(link_masses[i]) || link_masses[i] <= 0.0) {
      reject("link_masses" + idx, "finite and > 0 kg", link_masses[i]);
    }
    if (!viscous_friction.empty() &&
        (!std::isfinite(viscous_friction[i]) || viscous_friction[i] < 0.0)) {
      reject("viscous_friction" + idx, "finite and >= 0 N·m·s/rad", viscous_friction[i]);
    }
  }
  if (!std::isfinite(gravity) || gravity < 0.0) reject("gravity", "finite and >= 0 m/s²", gravity);
  if (!std::isfinite(dt) || dt <= 0.0) reject("dt", "finite and > 0 s", dt);
  if (payload_link < 0 || payload_link > static_cast<int>(n)) {
    reject("payload_link", "0 (the last link) or 1.." + std::to_string(n),
           static_cast<double>(payload_link));
  }
}

}  // namespace armloop::plant
