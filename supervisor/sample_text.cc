#include "supervisor/sample_text.h"

#include <cinttypes>
#include <cstdio>
#include <sstream>

#include "common/dds_status.h"
#include "common/writer_guid.h"

namespace armloop::supervisor {

namespace {

template <std::size_t N>
std::string array(const std::array<double, N>& a, int n) {
  std::ostringstream out;
  out << "[";
  for (int i = 0; i < n; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.6g", i ? " " : "", a[static_cast<std::size_t>(i)]);
    out << buf;
  }
  return out.str() + "]";
}

}  // namespace

std::string hex_id(std::uint64_t id) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, id);
  return buf;
}

std::string event_kind_name(msg::EventKind k) {
  switch (k) {
    case msg::EVENT_PAYLOAD_MASS:
      return "payload";
    case msg::EVENT_RUN_START:
      return "run_start";
    case msg::EVENT_RUN_STOP:
      return "run_stop";
    case msg::EVENT_FAULT:
      return "fault";
    case msg::EVENT_JOINT_OWNER:
      return "joint_owner";
    case msg::EVENT_NONE:
      break;
  }
  return "none";
}

std::string event_value(const msg::ScenarioEvent& e) {
  char b[64];
  switch (e.kind()) {
    case msg::EVENT_PAYLOAD_MASS:
      std::snprintf(b, sizeof b, "payload %.6g kg", e.value());
      return b;
    case msg::EVENT_RUN_START:  // ParticipantStatus.instance: an integer below 2^52
      std::snprintf(b, sizeof b, "plant instance %.0f", e.value());
      return b;
    case msg::EVENT_JOINT_OWNER:
      std::snprintf(b, sizeof b, "controller instance %.0f", e.value());
      return b;
    case msg::EVENT_FAULT:
      std::snprintf(b, sizeof b, "value %.6g", e.value());
      return b;
    case msg::EVENT_RUN_STOP:
    case msg::EVENT_NONE:
      break;
  }
  return "";
}

std::string sample_text(const msg::PlantState& s) {
  char head[160];
  std::snprintf(head, sizeof head, "run %s step %u t %.3f payload %.3g hold 0x%x ",
                hex_id(s.run_id()).c_str(), s.step(), s.time(), s.payload_mass(),
                s.safe_hold_mask());
  const int n = s.joint_count();
  return head + std::string("q ") + array(s.q(), n) + " qdot " + array(s.qdot(), n) + " q_true " +
         array(s.q_true(), n) + " torque_prev " + array(s.torque_prev(), n);
}
std::string sample_text(const msg::JointState& s) {
  char b[160];
  std::snprintf(b, sizeof b, "joint %u run %s step %u q %.9g qdot %.9g", s.joint(),
                hex_id(s.run_id()).c_str(), s.step(), s.q(), s.qdot());
  return b;
}
std::string sample_text(const msg::JointCommand& c) {
  const msg::StepDiagnostics& d = c.diagnostics();
  char b[400];
  std::snprintf(b, sizeof b,
                "joint %u run %s step %u torque %.9g controller %s | q_hat_next %.9g e_m %.3g "
                "e_u %.3g K (%.6g, %.6g, %.6g) adapt %d sens %.3g guards %" PRIu64,
                c.joint(), hex_id(c.run_id()).c_str(), c.step(), c.torque(),
                hex_id(c.controller_run_id()).c_str(), d.q_hat_next(), d.model_error(),
                d.command_error(), d.k1(), d.k2(), d.k3(), d.adaptation_active() ? 1 : 0,
                d.model_sensitivity(), d.guard_events());
  return b;
}
std::string sample_text(const msg::ParticipantStatus& s) {
  char b[480];
  std::snprintf(b, sizeof b, "%s run %s %s host %s pid %u startup %.3f s step %u %s",
                s.participant().c_str(), hex_id(s.run_id()).c_str(),
                dds::state_name(s.state()).c_str(), s.host().c_str(), s.pid(), s.startup_s(),
                s.step(), s.message().c_str());
  return b;
}
std::string sample_text(const msg::ScenarioEvent& e) {
  char b[200];
  std::snprintf(b, sizeof b, "event %" PRIu64 " run %s %s at step %u", e.event_id(),
                hex_id(e.run_id()).c_str(), event_kind_name(e.kind()).c_str(), e.effective_step());
  std::string out = b;
  if (const std::string v = event_value(e); !v.empty()) out += " " + v;
  if (e.joint() != 0) out += " joint " + std::to_string(e.joint());
  if (e.kind() == msg::EVENT_JOINT_OWNER) out += " writer " + guid_text(e.writer());
  return out;
}
std::string sample_text(const msg::LoopStatistics& s) {
  char b[400];
  std::snprintf(b, sizeof b,
                "%s run %s steps %u window %.3f s period %.1f +- %.1f us (max %.0f) latency p50 "
                "%.0f p99 %.0f max %.0f us missed %u soft %u",
                s.participant().c_str(), hex_id(s.run_id()).c_str(), s.steps(), s.window_s(),
                s.period_mean_us(), s.period_stddev_us(), s.period_max_us(), s.latency_p50_us(),
                s.latency_p99_us(), s.latency_max_us(), s.missed_deadlines(), s.soft_timeouts());
  return b;
}
std::string sample_text(const msg::RunScenario& s) {
  return "run " + hex_id(s.run_id()) + " mode " + s.mode() + " from " + s.source_path() + " (" +
         std::to_string(s.scenario_text().size()) + " bytes of scenario, " +
         std::to_string(s.weights_text().size()) + " checkpoints)";
}
std::string sample_text(const msg::JointCheckpoint& c) {
  return "joint " + std::to_string(c.joint()) + " run " + hex_id(c.run_id()) + " step " +
         std::to_string(c.step()) + " (" + std::to_string(c.checkpoint_text().size()) + " bytes)";
}

}  // namespace armloop::supervisor
