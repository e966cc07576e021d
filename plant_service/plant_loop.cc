#include "plant_service/plant_loop.h"

#include <cmath>

#include "plant_service/rejection_counts.h"

namespace armloop::plant {

LockstepBarrierParams lockstep_clock(int joints, std::chrono::milliseconds soft_timeout,
                                     std::chrono::milliseconds hard_timeout,
                                     const PlantConfig& own) {
  LockstepBarrierParams p;
  p.joints = joints;
  p.soft_timeout = soft_timeout;
  p.loss_timeout = own.lockstep_timeout_s
                       ? std::chrono::milliseconds(std::llround(*own.lockstep_timeout_s * 1000.0))
                       : hard_timeout;
  p.end_run_on_loss = own.safe_hold.end_run_on_loss;
  return p;
}

PlantLoop::PlantLoop(const contract::RunBasics& run, const PlantConfig& own, std::uint64_t run_id,
                     bool freerun, const LockstepBarrierParams& clock)
    : dt_(run.dt()),
      run_id_(run_id),
      freerun_(freerun),
      n_(run.joint_count()),
      plant_(run.arm, own.q0, own.qdot0, own.initial_payload_kg),
      sensor_({own.measurement.q_noise_rad, own.measurement.qdot_noise_rad_s,
               own.measurement.q_quantum_rad, run.seed}),
      hold_(own.safe_hold, n_, freerun),
      barrier_(clock),
      stats_(run.steps, n_, freerun ? run.dt() * 1e6 : 0.0),
      gate_(n_, run_id, run.torque_limits(), freerun),
      q_meas_(JointVector::Zero(n_)),
      qdot_meas_(JointVector::Zero(n_)),
      tau_(JointVector::Zero(n_)),
      divergence_bounds_(own.divergence) {
  pending_.reserve(own.events.size() + 16);
}

void PlantLoop::schedule_payload(std::uint64_t event_id, std::uint64_t step, double kg) {
  pending_.push_back({event_id, step, kg});
}

void PlantLoop::measure() {
  const PlantState& s = plant_.state();
  sensor_.measure(s.q, s.qdot, q_meas_, qdot_meas_);
}

void PlantLoop::fill_joint_state(int i, std::uint64_t k, msg::JointState& out) const {
  out.joint(static_cast<std::uint16_t>(i + 1));
  out.run_id(run_id_);
  out.step(static_cast<std::uint32_t>(k));
  out.q(q_meas_[i]);
  out.qdot(qdot_meas_[i]);
  out.torque_applied(k == 0 ? 0.0 : tau_[i]);
  out.owner(owners_[static_cast<std::size_t>(i)]);
}

bool PlantLoop::assign_owner(int i, const WriterGuid& writer) {
  if (i < 0 || i >= n_) return false;
  owners_[static_cast<std::size_t>(i)] = writer;
  gate_.assign(i + 1, writer_id(writer));
  return hold_.mode(i) == JointMode::kLost;
}

void PlantLoop::fill_state(std::uint64_t k, msg::PlantState& out) const {
  const PlantState& s = plant_.state();
  out.run_id(run_id_);
  out.step(static_cast<std::uint32_t>(k));
  out.time(static_cast<double>(k) * dt_);
  out.joint_count(static_cast<std::uint16_t>(n_));
  for (int i = 0; i < n_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    out.q()[u] = q_meas_[i];
    out.qdot()[u] = qdot_meas_[i];
    out.q_true()[u] = s.q[i];
    out.qdot_true()[u] = s.qdot[i];
    out.torque_prev()[u] = k == 0 ? 0.0 : tau_[i];
    out.last_command_step()[u] = static_cast<std::uint32_t>(hold_.last_command_step(i));
  }
  out.safe_hold_mask(k == 0 ? 0u : hold_.hold_mask());
  out.lost_mask(k == 0 ? 0u : hold_.lost_mask());
  out.payload_mass(s.payload_kg);
}

Rejection PlantLoop::offer(const msg::JointCommand& c, std::uint64_t writer, std::uint64_t k,
                           int channel, double latency_us) {
  const std::uint64_t step = c.step();
  const Rejection verdict =
      gate_.check(c.run_id(), c.joint(), step, c.torque(), writer, k, channel);
  if (verdict != Rejection::kNone) return verdict;
  const int j = c.joint() - 1;
  hold_.command(j, step, c.torque());
  if (step == k) {
    barrier_.answered(j);
    stats_.add_latency(latency_us);
  }
  if (freerun_) stats_.add_command_age(k - step);
  return verdict;
}

std::uint32_t PlantLoop::advance(std::uint64_t k) {
  const std::uint32_t changed = hold_.apply(k, plant_.state().qdot, tau_);
  plant_.step(tau_);
  return changed;
}

std::optional<Divergence> PlantLoop::divergence(std::uint64_t k) const {
  return find_divergence(divergence_bounds_, n_, plant_.state().q.data(),
                         plant_.state().qdot.data(), k);
}

msg::LoopStatistics PlantLoop::statistics(bool whole_run) {
  msg::LoopStatistics s = stats_.sample(whole_run);
  set_rejections(gate_, s);
  s.participant(whole_run ? "plant-run" : "plant");
  s.run_id(run_id_);
  return s;
}

}  // namespace armloop::plant
