#include "controller_service/neuro_ff_params.h"

#include <cmath>
#include <sstream>

#include "common/errors.h"

namespace armloop::controller {
namespace {

void require(bool ok, const char* field, const char* rule, double value) {
  if (ok) return;
  std::ostringstream m;
  m << field << " must be " << rule << " (got " << value << ")";
  throw ConfigError(m.str());
}

bool positive(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

int NeuroFfParams::features() const {
  return kOwnFeatures +
         kFeaturesPerReference * (inputs == FeedforwardInputs::kAllReferences ? joint_count : 1);
}

void NeuroFfParams::validate() const {
  if (!gains.allFinite()) throw ConfigError("gains must be finite");
  require(positive(nominal_inertia), "nominal_inertia", "finite and > 0", nominal_inertia);
  require(positive(dt), "dt", "finite and > 0", dt);
  require(joint_count >= 1 && joint_count <= kMaxJoints, "joint_count", "in 1..16", joint_count);
  require(joint >= 0 && joint < joint_count, "joint", "one of the arm's", joint);
  require(positive(mu_output) && mu_output < 2, "mu_output", "in (0, 2) (NLMS)", mu_output);
  require(std::isfinite(mu_hidden) && mu_hidden >= 0, "mu_hidden", "finite and >= 0", mu_hidden);
  require(positive(accel_scale), "accel_scale", "finite and > 0", accel_scale);
  require(positive(qdot_scale), "qdot_scale", "finite and > 0", qdot_scale);
  require(positive(gain_min) && gain_min <= 1, "gain_min", "in (0, 1]", gain_min);
  require(std::isfinite(gain_max) && gain_max >= 1, "gain_max", "finite and >= 1", gain_max);
  require(positive(init_weight_scale), "init_weight_scale", "finite and > 0", init_weight_scale);
}

}  // namespace armloop::controller
