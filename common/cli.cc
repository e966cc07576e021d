#include "common/cli.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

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
    std::cerr << app.get_name() << ": " << e.what() << "\nRun with --help for usage.\n";
    return kExitUsage;
  }
  return -1;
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

}  // namespace armloop::cli
