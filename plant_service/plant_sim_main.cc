// armloop-plant-sim: open-loop replay of a torque file through the plant core.
//   armloop-plant-sim [--q1 R --q2 R --q1dot R/S --q2dot R/S] [--m2 KG] [--payload T:KG]...
//                     < torques.csv > states.csv
// Reads rows "t,tau1..taun" (header allowed), integrates each row's torque over one step (RK4,
// zero-order hold) and writes "t,q1..qn,q1dot..qndot", initial state first.
// Exit codes: 0 done, 2 bad flags or a malformed row (the message names the line).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "common/cli.h"
#include "common/errors.h"
#include "plant_service/plant.h"
#include "plant_service/torque_csv.h"

namespace {

using armloop::JointVector;

struct PayloadChange {
  double t_s;
  double kg;
};

// "A:B" -> (A, B), both finite numbers.
std::pair<double, double> parse_pair(const std::string& text, const std::string& flag) {
  const auto colon = text.find(':');
  std::size_t used_a = 0, used_b = 0;
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    const double a = std::stod(text.substr(0, colon), &used_a);
    const double b = std::stod(text.substr(colon + 1), &used_b);
    if (used_a != colon || used_b != text.size() - colon - 1 || !std::isfinite(a) ||
        !std::isfinite(b)) {
      throw std::invalid_argument("trailing text");
    }
    return {a, b};
  } catch (const std::exception&) {
    throw armloop::ConfigError(flag + ": expected two numbers as A:B, got '" + text + "'");
  }
}

void write_row(double t, const armloop::plant::PlantState& s) {
  std::printf("%.17g", t);
  for (Eigen::Index i = 0; i < s.q.size(); ++i) std::printf(",%.17g", s.q[i]);
  for (Eigen::Index i = 0; i < s.qdot.size(); ++i) std::printf(",%.17g", s.qdot[i]);
  std::printf("\n");
}

// The command line, as given.
struct SimFlags {
  std::vector<std::string> links;
  std::optional<double> m2;
  std::map<int, double> q_init, qdot_init;
  std::vector<double> q_list, qdot_list;
  std::vector<std::string> payloads;
  double dt = 0.002, gravity = 9.81, payload0 = 0.0;
};

void add_flags(CLI::App& app, SimFlags& f) {
  app.add_option("--link", f.links,
                 "A link LENGTH_M:MASS_KG, base to tip (repeat; default: paper)");
  app.add_option("--m2", f.m2, "Point mass of link 2 [kg] (paper: 8)");
  app.add_option("--dt", f.dt, "Step [s]; each input row lasts one step")->capture_default_str();
  app.add_option("--gravity", f.gravity, "Gravity [m/s²]")->capture_default_str();
  app.add_option("--q", f.q_list, "Initial joint angles [rad], one per joint")->delimiter(',');
  app.add_option("--qdot", f.qdot_list, "Initial joint rates [rad/s], one per joint")
      ->delimiter(',');
  for (int i = 1; i <= 2; ++i) {
    const std::string j = std::to_string(i);
    app.add_option_function<double>(
        "--q" + j, [&f, i](double v) { f.q_init[i] = v; },
        "Initial angle of joint " + j + " [rad]");
    app.add_option_function<double>(
        "--q" + j + "dot", [&f, i](double v) { f.qdot_init[i] = v; },
        "Initial rate of joint " + j + " [rad/s]");
  }
  app.add_option("--payload0", f.payload0, "Payload at the tip at t = 0 [kg]")
      ->capture_default_str();
  app.add_option("--payload", f.payloads,
                 "From time T [s] on, the payload at the tip is KG [kg]: T:KG (repeat)");
}

// The arm the flags describe. Throws ConfigError.
armloop::plant::ArmParams arm_of(const SimFlags& f) {
  armloop::plant::ArmParams params;
  if (!f.links.empty()) {
    params.link_lengths.clear();
    params.link_masses.clear();
    for (const auto& link : f.links) {
      const auto [length, mass] = parse_pair(link, "--link");
      params.link_lengths.push_back(length);
      params.link_masses.push_back(mass);
    }
  }
  if (f.m2) {
    if (params.link_masses.size() < 2) throw armloop::ConfigError("--m2: the arm has one link");
    params.link_masses[1] = *f.m2;
  }
  params.dt = f.dt;
  params.gravity = f.gravity;
  params.validate();
  return params;
}

// The initial angles and rates of an n-joint arm (zero where not given). Throws ConfigError.
void initial_state(const SimFlags& f, int n, JointVector& q0, JointVector& qdot0) {
  q0 = JointVector::Zero(n);
  qdot0 = JointVector::Zero(n);
  const auto fill = [n](const std::vector<double>& list, const std::string& flag,
                        JointVector& out) {
    if (list.empty()) return;
    if (static_cast<int>(list.size()) != n) {
      throw armloop::ConfigError(flag + ": expected " + std::to_string(n) + " values, got " +
                                 std::to_string(list.size()));
    }
    for (int i = 0; i < n; ++i) out[i] = list[static_cast<std::size_t>(i)];
  };
  fill(f.q_list, "--q", q0);
  fill(f.qdot_list, "--qdot", qdot0);
  for (const auto& [joint, v] : f.q_init) {
    if (joint > n) throw armloop::ConfigError("--q" + std::to_string(joint) + ": no such joint");
    q0[joint - 1] = v;
  }
  for (const auto& [joint, v] : f.qdot_init) {
    if (joint > n) throw armloop::ConfigError("--q" + std::to_string(joint) + "dot: no such joint");
    qdot0[joint - 1] = v;
  }
}

std::vector<PayloadChange> payload_changes(const SimFlags& f) {
  std::vector<PayloadChange> changes;
  for (const auto& p : f.payloads) {
    const auto [t, kg] = parse_pair(p, "--payload");
    if (kg < 0.0) throw armloop::ConfigError("--payload: mass must be >= 0 kg, got '" + p + "'");
    changes.push_back({t, kg});
  }
  return changes;
}

// Steps the plant through every torque row of `reader`, writing the state after each. Returns the
// rows replayed. Throws InputError when a row's time is not the next step's.
long replay(armloop::plant::Plant& plant, armloop::plant::TorqueCsvReader& reader, double dt,
            const std::vector<PayloadChange>& changes) {
  const int n = static_cast<int>(plant.state().q.size());
  std::printf("t");
  for (int i = 1; i <= n; ++i) std::printf(",q%d", i);
  for (int i = 1; i <= n; ++i) std::printf(",q%ddot", i);
  std::printf("\n");
  std::optional<double> t0;
  long rows = 0;
  while (const auto row = reader.next()) {
    if (!t0) {
      t0 = row->t;
      write_row(*t0, plant.state());
    }
    const double expected_t = *t0 + static_cast<double>(rows) * dt;
    if (std::abs(row->t - expected_t) > 1e-6 * std::max(1.0, std::abs(expected_t))) {
      throw armloop::InputError("stdin:" + std::to_string(reader.line()) + ": time " +
                                std::to_string(row->t) + " s is not step " + std::to_string(rows) +
                                " of dt = " + std::to_string(dt) + " s (expected " +
                                std::to_string(expected_t) + " s); set --dt to the file's step");
    }
    for (const auto& change : changes) {
      // A change at time T takes effect at the step boundary nearest to T.
      if (std::llround((change.t_s - *t0) / dt) == rows) plant.set_payload(change.kg);
    }
    plant.step(row->tau);
    ++rows;
    write_row(*t0 + static_cast<double>(rows) * dt, plant.state());
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Open-loop replay of joint torques through the armloop plant (RK4, zero-order hold).\n"
      "Reads rows 't,tau1,...,taun' from stdin (a header line is allowed), one row per step,\n"
      "and writes 't,q1..qn,q1dot..qndot' to stdout, the initial state first.\n"
      "The default arm is the paper's two-link arm (l = 0.5, 0.5 m; m = 10, 8 kg).",
      "armloop-plant-sim"};
  std::string log_level = "warn";
  armloop::cli::add_common_flags(app, ARMLOOP_VERSION, log_level);
  SimFlags flags;
  add_flags(app, flags);
  if (const int rc = armloop::cli::parse(app, argc, argv); rc >= 0) return rc;

  try {
    armloop::cli::apply_log_level(log_level);
    const armloop::plant::ArmParams params = arm_of(flags);
    const int n = params.joint_count();
    JointVector q0, qdot0;
    initial_state(flags, n, q0, qdot0);
    const std::vector<PayloadChange> changes = payload_changes(flags);
    armloop::plant::Plant plant(params, q0, qdot0, flags.payload0);
    armloop::plant::TorqueCsvReader reader(std::cin, "stdin", n);
    const long rows = replay(plant, reader, flags.dt, changes);
    spdlog::info("replayed {} steps of {} joints", rows, n);
    return armloop::cli::kExitOk;
  } catch (const armloop::ConfigError& e) {
    std::fflush(stdout);
    std::cerr << "armloop-plant-sim: " << e.what() << "\n";
    return armloop::cli::kExitUsage;
  } catch (const armloop::InputError& e) {
    std::fflush(stdout);
    std::cerr << "armloop-plant-sim: " << e.what() << "\n";
    return armloop::cli::kExitUsage;
  }
}
