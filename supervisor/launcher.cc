#include "supervisor/launcher.h"

#include <spdlog/spdlog.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

#include "common/dds_participant.h"
#include "common/stop_signal.h"
#include "supervisor/controller_setup.h"
#include "supervisor/scenario_loader.h"

extern char** environ;

namespace armloop::supervisor {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Child {
  std::string name;
  pid_t pid = -1;
  bool running = false;
  int exit_code = 0;
};

// A sibling binary: next to this one (installed), or in its build-tree folder.
std::string find_binary(const std::string& name, const std::string& build_folder) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path dir = self.parent_path();
  for (const fs::path& p : {dir / name, dir.parent_path() / build_folder / name}) {
    if (fs::exists(p)) return p.string();
  }
  return "";
}

Child spawn(const std::string& name, const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  Child c;
  c.name = name;
  if (posix_spawn(&c.pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    c.pid = -1;
    return c;
  }
  c.running = true;
  return c;
}

// Reaps the children that exited; returns how many still run.
int reap(std::vector<Child>& children) {
  int running = 0;
  for (Child& c : children) {
    if (!c.running) continue;
    int status = 0;
    const pid_t r = waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) {
      c.running = false;
      c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      if (c.exit_code != 0) spdlog::warn("{} (pid {}) exited with {}", c.name, c.pid, c.exit_code);
    } else {
      ++running;
    }
  }
  return running;
}

// Waits up to `grace` for every child to exit; returns true if all did.
bool wait_all(std::vector<Child>& children, std::chrono::milliseconds grace) {
  const auto end = Clock::now() + grace;
  while (reap(children) > 0) {
    if (Clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

void signal_all(std::vector<Child>& children, int sig) {
  for (Child& c : children) {
    if (c.running) kill(c.pid, sig);  // by PID: only what this launcher started
  }
}

}  // namespace

int launch_distributed(const LaunchOptions& o) {
  int joints = 0;
  try {
    const RunConfig cfg =
        parse_scenario(read_scenario_text(o.scenario_path), o.scenario_path, o.seed);
    read_checkpoints(cfg, o.scenario_path);  // a missing checkpoint: nothing started
    dds::profile_file(o.profile);            // an unknown profile: one message, nothing started
    joints = cfg.joint_count();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armloop run: %s\n", e.what());
    return 2;
  }
  const std::string supervisor_bin = find_binary("armloop-supervisor", "supervisor");
  const std::string plant_bin = find_binary("armloop-plant", "plant_service");
  const std::string controller_bin = find_binary("armloop-controller", "controller_service");
  if (supervisor_bin.empty() || plant_bin.empty() || controller_bin.empty()) {
    std::fprintf(stderr,
                 "armloop run: armloop-supervisor, armloop-plant and armloop-controller must be "
                 "installed next to armloop (or in its build tree)\n");
    return 1;
  }
  const std::vector<std::string> common = {
      "--domain", std::to_string(o.domain), "--profile", o.profile, "--log-level", o.log_level};
  std::vector<Child> children;
  if (o.profile == "discovery-server") {
    children.push_back(spawn("discovery-server", {"/usr/bin/fastdds", "discovery", "-i", "0", "-l",
                                                  "127.0.0.1", "-p", "11811"}));
  }
  std::vector<std::string> sup = {supervisor_bin, o.scenario_path, "--mode", o.mode};
  if (!o.out_dir.empty()) sup.insert(sup.end(), {"--out", o.out_dir});
  if (o.seed) sup.insert(sup.end(), {"--seed", std::to_string(*o.seed)});
  if (!o.figures) sup.push_back("--no-figures");
  sup.insert(sup.end(), common.begin(), common.end());
  children.push_back(spawn("armloop-supervisor", sup));
  std::vector<std::string> plant = {plant_bin};
  plant.insert(plant.end(), common.begin(), common.end());
  children.push_back(spawn("armloop-plant", plant));
  for (int j = 1; j <= joints; ++j) {
    std::vector<std::string> c = {controller_bin, "--joint", std::to_string(j)};
    c.insert(c.end(), common.begin(), common.end());
    children.push_back(spawn("armloop-controller " + std::to_string(j), c));
  }
  for (const Child& c : children) {
    if (c.pid < 0) {
      std::fprintf(stderr, "armloop run: cannot start %s\n", c.name.c_str());
      signal_all(children, SIGTERM);
      wait_all(children, std::chrono::seconds(5));
      return 1;
    }
  }
  Child* supervisor = o.profile == "discovery-server" ? &children[1] : &children[0];
  const std::size_t first_service = o.profile == "discovery-server" ? 1 : 0;

  bool interrupted = false;
  while (reap(children) > 0) {
    if (stop_requested()) {
      interrupted = true;
      std::fprintf(stderr, "armloop run: interrupted, stopping every process\n");
      signal_all(children, SIGINT);
      break;
    }
    if (!supervisor->running) {
      // The supervisor is done: the others end on their own right after; then stop stragglers.
      if (!wait_all(children, std::chrono::seconds(5))) signal_all(children, SIGINT);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!wait_all(children, std::chrono::seconds(5))) {
    for (const Child& c : children) {
      if (c.running) spdlog::warn("{} (pid {}) did not stop: killed", c.name, c.pid);
    }
    signal_all(children, SIGKILL);
    wait_all(children, std::chrono::seconds(5));
  }
  if (interrupted) return 130;
  if (supervisor->exit_code != 0) return supervisor->exit_code;
  for (std::size_t i = first_service; i < children.size(); ++i) {
    if (children[i].exit_code != 0 && children[i].name != "discovery-server") return 1;
  }
  return 0;
}

}  // namespace armloop::supervisor
