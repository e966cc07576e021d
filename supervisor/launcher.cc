#include "supervisor/launcher.h"

#include <spdlog/spdlog.h>

#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>
#include <vector>

#include "common/cli.h"
#include "common/dds_participant.h"
#include "common/dds_status.h"
#include "common/dds_topics.h"
#include "common/stop_signal.h"
#include "controller_service/controller_setup.h"
#include "supervisor/run_config.h"
#include "supervisor/run_writer.h"
#include "supervisor/shm_cleanup.h"

extern char** environ;

namespace armloop::supervisor {

namespace {

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

struct Child {
  std::string name;
  pid_t pid = -1;
  bool running = false;
  int exit_code = 0;
  bool killed_by_script = false;  // a scripted kill_controller: its exit code is expected
  std::vector<std::string> args;  // to start it again
  Clock::time_point started;
  double wall_s = 0.0;       // start to exit
  double peak_rss_mb = 0.0;  // the kernel's peak resident set size at exit (ru_maxrss)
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
  c.args = args;
  c.started = Clock::now();
  return c;
}

// The scenario's launcher-applied faults (kill_controller, its restart, corrupt_commands), each
// when the plant reaches its step; what was done is written to faults.csv in the run directory.
class FaultScript {
 public:
  FaultScript(const RunConfig& cfg, const LaunchOptions& o) : cfg_(cfg), o_(o) {
    for (const FaultSpec& f : cfg.fault_script) {
      if (f.kind == FaultSpec::Kind::kKillController ||
          f.kind == FaultSpec::Kind::kCorruptCommands) {
        pending_.push_back(f);
      }
    }
    if (pending_.empty()) return;
    participant_ = std::make_unique<dds::Participant>(o.domain, o.profile, "armloop-launcher");
    fdds::DataReaderQos watch = dds::loop_reader_qos(false);
    watch.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    watch.history().depth = 1;
    state_reader_ = participant_->reader(
        participant_->topic<msg::PlantStatePubSubType>(dds::kPlantStateTopic), watch);
  }

  bool active() const { return !pending_.empty() || !restarts_.empty(); }

  // Applies what is due; returns the child index whose process must start again, if any.
  void poll(std::vector<Child>& children, const std::string& injector_bin,
            const std::vector<std::string>& common) {
    if (!active()) return;
    msg::PlantState st;
    while (dds::take_valid(state_reader_, st)) step_ = std::max<std::uint64_t>(step_, st.step());
    const auto now = Clock::now();
    while (!pending_.empty() && step_ >= pending_.front().step && step_ > 0) {
      const FaultSpec f = pending_.front();
      pending_.erase(pending_.begin());
      if (f.kind == FaultSpec::Kind::kKillController) {
        Child* c = controller_of(children, f.joint);
        if (c == nullptr) {
          spdlog::warn("fault script: controller {} is not running, nothing to kill", f.joint);
          continue;
        }
        kill(c->pid, SIGKILL);  // by PID: a process this launcher started
        c->killed_by_script = true;
        log(now, "kill_controller", f.joint, c->pid);
        spdlog::warn("fault script: killed controller {} (pid {}) at plant step {}", f.joint,
                     c->pid, step_);
        if (f.restart_after_s) {
          restarts_.push_back(
              {now + std::chrono::microseconds(std::llround(*f.restart_after_s * 1e6)), f.joint,
               c->args});
        }
      } else {
        std::vector<std::string> args = {injector_bin, "--joint", std::to_string(f.joint),
                                         "--count", std::to_string(f.count)};
        args.insert(args.end(), common.begin(), common.end());
        children.push_back(spawn("armloop-fault-injector", args));
        log(now, "corrupt_commands", f.joint, children.back().pid);
      }
    }
    for (auto it = restarts_.begin(); it != restarts_.end();) {
      if (now < it->at) {
        ++it;
        continue;
      }
      // The same command line as the process it replaces.
      children.push_back(spawn("armloop-controller " + std::to_string(it->joint), it->args));
      log(now, "restart_controller", it->joint, children.back().pid);
      spdlog::warn("fault script: started controller {} again (pid {}) at plant step {}", it->joint,
                   children.back().pid, step_);
      it = restarts_.erase(it);
    }
  }

  // Deletes the launcher's own participant (it maps its peers' segments and ports: they would
  // count as in use).
  void close() { participant_.reset(); }

  // faults.csv: what the launcher did, at which plant step (as last seen: the plant may be a
  // step or two further).
  void write(const std::string& dir) const {
    if (rows_.empty()) return;
    std::FILE* out = std::fopen((dir + "/faults.csv").c_str(), "w");
    if (out == nullptr) {
      spdlog::warn("cannot write {}/faults.csv", dir);
      return;
    }
    std::fprintf(out, "wall_s,action,joint,pid,plant_step\n");
    for (const std::string& r : rows_) std::fprintf(out, "%s\n", r.c_str());
    std::fclose(out);
  }

 private:
  struct Restart {
    Clock::time_point at;
    int joint;
    std::vector<std::string> args;  // the killed process's command line
  };
  static Child* controller_of(std::vector<Child>& children, int joint) {
    const std::string name = "armloop-controller " + std::to_string(joint);
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      if (it->name == name && it->running) return &*it;
    }
    return nullptr;
  }
  void log(Clock::time_point now, const char* action, int joint, pid_t pid) {
    char row[160];
    std::snprintf(row, sizeof row, "%.6f,%s,%d,%d,%llu",
                  std::chrono::duration<double>(now - start_).count(), action, joint,
                  static_cast<int>(pid), static_cast<unsigned long long>(step_));
    rows_.emplace_back(row);
  }

  const RunConfig& cfg_;
  const LaunchOptions& o_;
  std::vector<FaultSpec> pending_;
  std::vector<Restart> restarts_;
  std::vector<std::string> rows_;
  std::unique_ptr<dds::Participant> participant_;
  fdds::DataReader* state_reader_ = nullptr;
  std::uint64_t step_ = 0;
  Clock::time_point start_ = Clock::now();
};

// Reaps the children that exited; returns how many still run.
int reap(std::vector<Child>& children) {
  int running = 0;
  for (Child& c : children) {
    if (!c.running) continue;
    int status = 0;
    rusage usage{};
    const pid_t r = wait4(c.pid, &status, WNOHANG, &usage);
    if (r == c.pid) {
      c.running = false;
      c.wall_s = std::chrono::duration<double>(Clock::now() - c.started).count();
      c.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
      c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      // After Ctrl-C (the launcher forwards it): 130, stopped on request, or the supervisor's 1,
      // its verdict interrupted: neither is a failure of its own to warn about.
      if (stop_requested() && (c.exit_code == cli::kExitInterrupted || c.exit_code == 1)) {
        spdlog::info("{} (pid {}) stopped (exit {})", c.name, c.pid, c.exit_code);
      } else if (c.exit_code != 0) {
        spdlog::warn("{} (pid {}) exited with {}", c.name, c.pid, c.exit_code);
      }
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

// processes.csv in the run directory (if the supervisor made one): every process the launcher
// started, with its exit code, wall time and peak resident memory (docs/interfaces.md).
void write_processes(const std::string& dir, const std::vector<Child>& children) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::FILE* out = std::fopen((dir + "/processes.csv").c_str(), "w");
  if (out == nullptr) {
    spdlog::warn("cannot write {}/processes.csv", dir);
    return;
  }
  std::fprintf(out, "name,pid,exit_code,wall_s,peak_rss_mb\n");
  for (const Child& c : children) {
    if (c.pid < 0) continue;
    std::fprintf(out, "%s,%d,%d,%.3f,%.1f\n", c.name.c_str(), static_cast<int>(c.pid),
                 c.running ? -1 : c.exit_code, c.wall_s, c.peak_rss_mb);
  }
  std::fclose(out);
}

void signal_all(std::vector<Child>& children, int sig) {
  for (Child& c : children) {
    if (c.running) kill(c.pid, sig);  // by PID: only what this launcher started
  }
}

}  // namespace

int launch_distributed(const LaunchOptions& o) {
  int joints = 0;
  RunConfig cfg;
  try {
    cfg = parse_scenario(contract::read_scenario_text(o.scenario_path), o.scenario_path, o.seed);
    controller::read_checkpoints(cfg, cfg.controllers);  // a bad checkpoint: nothing started
    // The profile loaded as each service will load it (an unknown name, a FIFO, bad XML, no
    // 'armloop' participant profile): one message, nothing started.
    dds::load_profile(o.profile);
    joints = cfg.joint_count();
    // The default run directory too (armloop run checked --out): one holding an interrupted run
    // is refused before anything starts.
    if (o.out_dir.empty()) check_run_dir("runs/" + cfg.name);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armloop run: %s\n", e.what());
    return 2;
  }
  const std::string supervisor_bin = find_binary("armloop-supervisor", "supervisor");
  const std::string plant_bin = find_binary("armloop-plant", "plant_service");
  const std::string controller_bin = find_binary("armloop-controller", "controller_service");
  const std::string injector_bin = find_binary("armloop-fault-injector", "supervisor");
  if (supervisor_bin.empty() || plant_bin.empty() || controller_bin.empty() ||
      injector_bin.empty()) {
    std::fprintf(stderr,
                 "armloop run: armloop-supervisor, armloop-plant, armloop-controller and "
                 "armloop-fault-injector must be installed next to armloop (or in its build "
                 "tree)\n");
    return 1;
  }
  const std::vector<std::string> common = {
      "--domain", std::to_string(o.domain), "--profile", o.profile, "--log-level", o.log_level};
  // The domain's ports a previous run left (its launcher killed too) that no live process uses.
  ShmCleanup shm(o.domain);
  if (const auto removed = shm.clean_domain_ports(); !removed.empty()) {
    spdlog::info("removed {} shared-memory files of domain {} that no process uses", removed.size(),
                 o.domain);
  }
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
  // The loop's processes (plant, controllers) get the real-time flags.
  std::vector<std::string> loop = common;
  if (o.realtime.enabled) {
    loop.insert(loop.end(), {"--realtime", "--rt-priority", std::to_string(o.realtime.priority)});
  }
  std::vector<std::string> plant = {plant_bin};
  plant.insert(plant.end(), loop.begin(), loop.end());
  children.push_back(spawn("armloop-plant", plant));
  for (int j = 1; j <= joints; ++j) {
    std::vector<std::string> c = {controller_bin, "--joint", std::to_string(j)};
    c.insert(c.end(), loop.begin(), loop.end());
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
  // By index: the fault script may add children (restarted controllers, injectors).
  const std::size_t supervisor = o.profile == "discovery-server" ? 1 : 0;
  const std::size_t first_service = o.profile == "discovery-server" ? 1 : 0;

  FaultScript script(cfg, o);
  bool interrupted = false;
  std::size_t watched = 0;
  // Every process started (restarts too): a process killed by SIGKILL cannot remove its own
  // shared-memory files, so the launcher does once all have exited (shm_cleanup.h). No look into
  // /proc/PID/maps while the run goes on: reading it holds the process's memory-map lock, and
  // one read every 100 ms stalled both controllers for 6-10 ms (a loss of both joints in free-run,
  // 3 runs in 3 of faults_kill_freerun).
  const auto observe = [&] {
    for (; watched < children.size(); ++watched) shm.watch(children[watched].pid);
  };
  while (reap(children) > 0) {
    observe();
    script.poll(children, injector_bin, common);
    if (stop_requested()) {
      interrupted = true;
      std::fprintf(stderr, "armloop run: interrupted, stopping every process\n");
      signal_all(children, SIGINT);
      break;
    }
    if (!children[supervisor].running) {
      // The supervisor is done: the others end on their own right after (if it died, once they
      // notice: its discovery lease, 3 s, plus a write blocked on its dead reader, ≤ 2 s); then
      // stop stragglers.
      if (!wait_all(children, std::chrono::seconds(8))) signal_all(children, SIGINT);
      break;
    }
    // A pending fault is applied within a millisecond of its step (0.5 period at 500 Hz).
    std::this_thread::sleep_for(std::chrono::milliseconds(script.active() ? 1 : 20));
  }
  if (!wait_all(children, std::chrono::seconds(5))) {
    for (const Child& c : children) {
      if (c.running) spdlog::warn("{} (pid {}) did not stop: killed", c.name, c.pid);
    }
    signal_all(children, SIGKILL);
    wait_all(children, std::chrono::seconds(5));
  }
  script.close();
  if (const auto removed = shm.clean(); !removed.empty()) {
    spdlog::info("removed {} shared-memory files the run's processes left", removed.size());
    for (const std::string& f : removed) spdlog::debug("removed /dev/shm/{}", f);
  }
  for (const std::string& b : shm.busy()) spdlog::debug("kept /dev/shm/{}*: in use", b);
  for (const std::string& b : shm.seen()) spdlog::debug("seen /dev/shm/{}*", b);
  const std::string run_dir = o.out_dir.empty() ? "runs/" + cfg.name : o.out_dir;
  script.write(run_dir);
  write_processes(run_dir, children);
  if (interrupted) return 130;
  if (children[supervisor].exit_code != 0) return children[supervisor].exit_code;
  for (std::size_t i = first_service; i < children.size(); ++i) {
    if (children[i].exit_code != 0 && children[i].name != "discovery-server" &&
        !children[i].killed_by_script) {
      return 1;
    }
  }
  return 0;
}

}  // namespace armloop::supervisor
