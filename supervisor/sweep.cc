#include "supervisor/sweep.h"

#include <google/protobuf/text_format.h>

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/errors.h"
#include "controller_service/controller_setup.h"
#include "idl/sweep.pb.h"
#include "supervisor/inprocess_runner.h"
#include "supervisor/run_config.h"
#include "supervisor/run_report.h"
#include "supervisor/worker_pool.h"

namespace armloop::supervisor {

namespace fs = std::filesystem;

namespace {

constexpr double kAsInScenario = std::numeric_limits<double>::quiet_NaN();

// The scenario of one grid point: the first payload event gets the point's mass and time.
RunConfig point_config(const SweepPoint& p) {
  return parse_scenario(contract::read_scenario_text(p.scenario_path), p.scenario_path,
                        std::nullopt, [&](scenario::Scenario& s) {
                          for (auto& e : *s.mutable_events()) {
                            if (!e.has_payload()) continue;
                            if (!std::isnan(p.payload_kg))
                              e.mutable_payload()->set_mass_kg(p.payload_kg);
                            if (!std::isnan(p.pick_time_s)) e.set_t_s(p.pick_time_s);
                            break;
                          }
                        });
}

}  // namespace

std::vector<SweepPoint> load_sweep(const std::string& spec_path, std::string& name) {
  std::ifstream in(spec_path);
  if (!in) throw ConfigError(spec_path + ": cannot open the sweep file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  sweep::Sweep spec;
  if (!google::protobuf::TextFormat::ParseFromString(buffer.str(), &spec)) {
    throw ConfigError(spec_path + ": not a Sweep in text format (idl/sweep.proto)");
  }
  if (spec.scenario_size() == 0) throw ConfigError(spec_path + ": scenario: at least one");
  name = spec.name().empty() ? fs::path(spec_path).stem().string() : spec.name();
  const fs::path base = fs::path(spec_path).parent_path();
  std::vector<double> masses(spec.payload_kg().begin(), spec.payload_kg().end());
  std::vector<double> times(spec.pick_time_s().begin(), spec.pick_time_s().end());
  if (masses.empty()) masses.push_back(kAsInScenario);
  if (times.empty()) times.push_back(kAsInScenario);
  std::vector<SweepPoint> points;
  for (const auto& sc : spec.scenario()) {
    const std::string path = fs::path(sc).is_absolute() ? sc : (base / sc).string();
    for (double m : masses) {
      for (double t : times) {
        SweepPoint p;
        p.scenario_path = path;
        p.payload_kg = m;
        p.pick_time_s = t;
        const RunConfig cfg = point_config(p);  // validates every point before anything runs
        p.scenario = cfg.name;
        p.controller = cfg.controller_label();
        points.push_back(std::move(p));
      }
    }
  }
  return points;
}

void run_sweep(std::vector<SweepPoint>& points, int workers,
               const std::function<void(std::size_t, std::size_t)>& progress) {
  run_on_workers(
      points.size(), workers,
      [&](std::size_t i) {
        const RunConfig cfg = point_config(points[i]);
        ControllerSet controllers = controller::build_controllers(cfg, cfg.controllers);
        RunRecord record;
        InProcessOptions options;
        options.true_sensitivity = false;
        run_inprocess(cfg, controllers, record, options);
        points[i].metrics = compute_metrics(cfg, record);
      },
      progress, [&](std::size_t i) { return points[i].scenario_path; });
}

void write_sweep_csv(const std::string& path, const std::vector<SweepPoint>& points) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write");
  std::size_t joints = 0;
  for (const auto& p : points) joints = std::max(joints, p.metrics.joints.size());
  out << "scenario,controller,payload_kg,pick_time_s";
  for (std::size_t j = 1; j <= joints; ++j) {
    out << ",rms" << j << ",max_after_transient" << j << ",torque_tv" << j;
  }
  out << ",settle_after_pick_s\n";
  char buf[64];
  const auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  for (const auto& p : points) {
    out << p.scenario << "," << p.controller << "," << num(p.payload_kg) << ","
        << num(p.pick_time_s);
    for (std::size_t j = 0; j < joints; ++j) {
      if (j < p.metrics.joints.size()) {
        const auto& m = p.metrics.joints[j];
        out << "," << num(m.rms_error) << "," << num(m.max_abs_error_after_transient) << ","
            << num(m.torque_total_variation);
      } else {
        out << ",,,";
      }
    }
    const auto& ev = p.metrics.events;
    out << ","
        << (ev.empty() || !ev.front().settle_time_s ? std::string("nan")
                                                    : num(*ev.front().settle_time_s))
        << "\n";
  }
  if (!out) throw InputError(path + ": cannot write");
}

int sweep_command(const std::string& spec_path, std::string out_dir, int workers) {
  std::vector<SweepPoint> points;
  std::string name;
  try {
    points = load_sweep(spec_path, name);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "armloop sweep: %s\n", e.what());
    return 2;
  }
  if (out_dir.empty()) out_dir = "runs/sweep-" + name;
  const bool tty = isatty(fileno(stderr)) != 0;
  const auto start = std::chrono::steady_clock::now();
  std::size_t last_shown = ~std::size_t{0};
  try {
    run_sweep(points, workers, [&](std::size_t done, std::size_t total) {
      if (done == last_shown) return;
      last_shown = done;
      const int width = 30;
      const int filled = static_cast<int>(width * done / total);
      if (tty || done == total) {
        std::fprintf(stderr, "%s[%s%s] %zu/%zu runs%s", tty ? "\r" : "",
                     std::string(static_cast<std::size_t>(filled), '#').c_str(),
                     std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done,
                     total, done == total ? "\n" : "");
      }
    });
    fs::create_directories(out_dir);
    write_sweep_csv(out_dir + "/sweep.csv", points);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armloop sweep: %s\n", e.what());
    return 1;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%zu runs in %.2f s: %s/sweep.csv\n", points.size(), wall, out_dir.c_str());
  std::fflush(stdout);
  const std::string script = script_path("plot_sweep.py");
  if (!script.empty()) {
    const std::string cmd = python() + " '" + script + "' '" + out_dir + "'";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "armloop sweep: no sweep.png\n");
  }
  return 0;
}

}  // namespace armloop::supervisor
