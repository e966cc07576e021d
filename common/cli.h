// Command-line conventions shared by every armloop binary (CLI11):
//   --help and --version print and exit 0; a bad flag prints the reason and exits 2 (usage error);
//   --log-level trace|debug|info|warn|error|off sets spdlog's level (default info, on stderr).
#pragma once

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace armloop::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;        // the run failed (a fault, a timeout, an I/O error)
inline constexpr int kExitUsage = 2;          // bad flags or bad input files: nothing was started
inline constexpr int kExitInterrupted = 130;  // stopped on request (SIGINT, SIGTERM): 128 + 2

// Adds --version and --log-level to `app`. `log_level` receives the chosen level name.
void add_common_flags(CLI::App& app, const std::string& version, std::string& log_level);

// Parses argv. Returns -1 when the program should go on, or the exit code to return now
// (0 after --help/--version, kExitUsage after a parse error, with the message on stderr).
int parse(CLI::App& app, int argc, char** argv);
// After a failed parse of an app with subcommands, none chosen: "unknown command 'X' (commands:
// run, compare, …)" when the first word left over is not a flag, else nothing.
std::optional<std::string> unknown_command(const CLI::App& app);

// Applies a --log-level value to spdlog's default logger (stderr). Throws ConfigError if unknown.
void apply_log_level(const std::string& level);

// The flags every DDS service shares: --domain (0..232) and --profile.
void add_dds_flags(CLI::App& app, int& domain, std::string& profile);

// --seed: a scenario seed, 0..2^64-1 in decimal digits only. CLI11 reads an unsigned option with
// strtoull, which takes "-1" as 2^64-1 and "1e3" as 1: both are refused here (exit 2).
void add_seed_flag(CLI::App& app, std::optional<std::uint64_t>& seed, const std::string& help);

// A service's timeout flag, positive, in whole seconds (`--ready-timeout-s`) or milliseconds
// (`--soft-timeout-ms`), written into `timeout`; its current value is the default shown.
void add_timeout_s(CLI::App& app, const std::string& flag, std::chrono::milliseconds& timeout,
                   const std::string& help);
void add_timeout_ms(CLI::App& app, const std::string& flag, std::chrono::milliseconds& timeout,
                    const std::string& help);

// A service's body after parsing: installs the SIGINT/SIGTERM stop handlers and runs `body`,
// turning a ConfigError into exit 2 and any other exception into exit 1, logged with `name`.
int run_service(const std::string& name, const std::function<int()>& body);

// Real-time scheduling, as real-time control frameworks offer it: SCHED_FIFO at `priority` for
// the whole process (set before any DDS participant exists, so that Fast DDS's threads inherit
// it) and mlockall (no page fault on the step path).
struct RealtimeOptions {
  bool enabled = false;
  int priority = 80;  // SCHED_FIFO 1..99
};
void add_realtime_flags(CLI::App& app, RealtimeOptions& rt);
// Applies `rt` if enabled. Throws std::runtime_error naming the call and the reason (EPERM: run
// as root, or grant CAP_SYS_NICE and an RLIMIT_RTPRIO / memlock limit).
void apply_realtime(const RealtimeOptions& rt);
// run_service with real-time scheduling applied first (before any DDS participant exists).
int run_service(const std::string& name, const RealtimeOptions& rt,
                const std::function<int()>& body);

// When this process started (taken during static initialization, before main): start-up times
// (ready, first step) count from here.
std::chrono::steady_clock::time_point process_start();

}  // namespace armloop::cli
