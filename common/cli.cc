#include "common/cli.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/stop_signal.h"

namespace armloop::cli {

void add_common_flags(CLI::App& app, const std::string& version, std::string& log_level) {
  app.set_version_flag("--version", version);
  app.add_option("--log-level", log_level, "Log level: trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
}

int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << unknown_command(app).value_or(e.what())
              << "\nRun with --help for usage.\n";
    return kExitUsage;
  }
  return -1;
}

std::optional<std::string> unknown_command(const CLI::App& app) {
  // CLI11 says "A subcommand is required" for `armloop bogus`: the word is left over, unnamed.
  const auto defined = app.get_subcommands([](const CLI::App*) { return true; });
  if (defined.empty() || !app.get_subcommands().empty()) return std::nullopt;
  const std::vector<std::string> left = app.remaining();
  if (left.empty() || left.front().rfind("-", 0) == 0) return std::nullopt;
  std::string names;
  for (const CLI::App* sub : defined) names += (names.empty() ? "" : ", ") + sub->get_name();
  return "unknown command '" + left.front() + "' (commands: " + names + ")";
}

void apply_log_level(const std::string& level) {
  // Logs go to stderr so that tools writing data to stdout stay pipeable.
  static const bool once = [] {
    spdlog::set_default_logger(spdlog::stderr_color_mt("armloop"));
    spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
    return true;
  }();
  (void)once;
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw ConfigError("--log-level: unknown level '" + level + "'");
  }
  spdlog::set_level(parsed);
}

void add_dds_flags(CLI::App& app, int& domain, std::string& profile) {
  app.add_option("--domain", domain, "DDS domain id (0..232)")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--profile", profile,
                 "Transport profile: default, udp, discovery-server, or an XML file")
      ->capture_default_str();
}

void add_seed_flag(CLI::App& app, std::optional<std::uint64_t>& seed, const std::string& help) {
  app.add_option("--seed", seed, help)
      ->check(CLI::Validator(
          [](const std::string& text) -> std::string {
            const std::string max = "18446744073709551615";  // 2^64 - 1
            const bool digits =
                !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
            const std::string bare =
                digits ? text.substr(std::min(text.find_first_not_of('0'), text.size() - 1)) : text;
            if (!digits || bare.size() > max.size() || (bare.size() == max.size() && bare > max)) {
              return "must be an integer in 0.." + max + ", got '" + text + "'";
            }
            return "";
          },
          "UINT64"));
}

void add_realtime_flags(CLI::App& app, RealtimeOptions& rt) {
  app.add_flag("--realtime", rt.enabled,
               "SCHED_FIFO and mlockall for this process (needs root, or CAP_SYS_NICE and "
               "memlock limits; fails if refused)");
  app.add_option("--rt-priority", rt.priority, "SCHED_FIFO priority with --realtime")
      ->check(CLI::Range(1, 99))
      ->capture_default_str();
}

void apply_realtime(const RealtimeOptions& rt) {
  if (!rt.enabled) return;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    throw std::runtime_error(std::string("--realtime: mlockall: ") + std::strerror(errno));
  }
  sched_param sp{};
  sp.sched_priority = rt.priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
    throw std::runtime_error("--realtime: SCHED_FIFO priority " + std::to_string(rt.priority) +
                             ": " + std::strerror(errno));
  }
  spdlog::info("real-time: SCHED_FIFO priority {}, memory locked", rt.priority);
}

int run_service(const std::string& name, const std::function<int()>& body) {
  install_stop_handlers();
  try {
    return body();
  } catch (const ConfigError& e) {
    spdlog::error("{}: {}", name, e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", name, e.what());
    return kExitFailure;
  }
}

int run_service(const std::string& name, const RealtimeOptions& rt,
                const std::function<int()>& body) {
  return run_service(name, [&] {
    apply_realtime(rt);
    return body();
  });
}

void add_timeout_s(CLI::App& app, const std::string& flag, std::chrono::milliseconds& timeout,
                   const std::string& help) {
  app.add_option_function<int>(
         flag, [&timeout](int s) { timeout = std::chrono::seconds(s); }, help)
      ->check(CLI::PositiveNumber)
      ->default_str(std::to_string(timeout.count() / 1000));
}

void add_timeout_ms(CLI::App& app, const std::string& flag, std::chrono::milliseconds& timeout,
                    const std::string& help) {
  app.add_option_function<int>(
         flag, [&timeout](int ms) { timeout = std::chrono::milliseconds(ms); }, help)
      ->check(CLI::PositiveNumber)
      ->default_str(std::to_string(timeout.count()));
}

namespace {
const std::chrono::steady_clock::time_point g_process_start = std::chrono::steady_clock::now();
}  // namespace

std::chrono::steady_clock::time_point process_start() { return g_process_start; }

}  // namespace armloop::cli
