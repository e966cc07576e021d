#include "supervisor/shm_cleanup.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace armloop::supervisor {
namespace {

namespace fs = std::filesystem;

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
bool starts_with(const std::string& s, const std::string& head) {
  return s.compare(0, head.size(), head) == 0;
}
bool all_of(const std::string& s, std::size_t from, int (*pred)(int)) {
  if (from >= s.size()) return false;
  for (std::size_t i = from; i < s.size(); ++i) {
    if (pred(static_cast<unsigned char>(s[i])) == 0) return false;
  }
  return true;
}
int is_lower_hex(int c) { return std::isdigit(c) || (c >= 'a' && c <= 'f') ? 1 : 0; }

// The name of `path` if it lies directly in `dir` ("/dev/shm/x" in "/dev/shm"), else "".
std::string name_in(const std::string& path, const std::string& dir) {
  const std::string prefix = dir + "/";
  if (!starts_with(path, prefix)) return "";
  std::string name = path.substr(prefix.size());
  // A file removed while mapped shows as "/dev/shm/x (deleted)": it is gone already.
  if (name.find('/') != std::string::npos || ends_with(name, " (deleted)")) return "";
  return name;
}

// Adds the shared-memory names `pid` maps (/proc/PID/maps) or holds open (/proc/PID/fd).
void names_of(const std::string& proc_dir, const std::string& pid, const std::string& shm_dir,
              std::set<std::string>& out) {
  std::ifstream maps(proc_dir + "/" + pid + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto at = line.find(shm_dir + "/");
    if (at == std::string::npos) continue;
    const std::string name = name_in(line.substr(at), shm_dir);
    if (!name.empty()) out.insert(name);
  }
  std::error_code ec;
  for (fs::directory_iterator it(proc_dir + "/" + pid + "/fd", ec), end; !ec && it != end;
       it.increment(ec)) {
    std::error_code link_ec;
    const fs::path target = fs::read_symlink(it->path(), link_ec);
    if (link_ec) continue;
    const std::string name = name_in(target.string(), shm_dir);
    if (!name.empty()) out.insert(name);
  }
}

}  // namespace

std::optional<std::string> fastdds_shm_base(const std::string& file_name) {
  std::string base = file_name;
  if (starts_with(base, "sem.")) {
    if (!ends_with(base, "_mutex")) return std::nullopt;
    base = base.substr(4, base.size() - 4 - 6);
  } else if (ends_with(base, "_el") || ends_with(base, "_sl")) {
    base = base.substr(0, base.size() - 3);
  }
  if (starts_with(base, "fastrtps_port") &&
      all_of(base, 13, [](int c) { return std::isdigit(c); })) {
    return base;
  }
  if (starts_with(base, "fastrtps_") && base.size() == 9 + 16 && all_of(base, 9, is_lower_hex)) {
    return base;
  }
  if (starts_with(base, "fast_datasharing_") && file_name == base) return base;
  return std::nullopt;
}

std::vector<std::string> fastdds_shm_family(const std::string& base) {
  if (starts_with(base, "fast_datasharing_")) return {base};
  return {base, base + "_el", base + "_sl", "sem." + base + "_mutex"};
}

std::optional<int> fastdds_port_domain(const std::string& base) {
  if (!starts_with(base, "fastrtps_port") || base.size() > 13 + 5) return std::nullopt;
  const long port = std::strtol(base.c_str() + 13, nullptr, 10);
  if (port < 7400) return std::nullopt;
  return static_cast<int>((port - 7400) / 250);
}

std::optional<std::uint16_t> datasharing_pid16(const std::string& base) {
  const std::string head = "fast_datasharing_";
  if (!starts_with(base, head)) return std::nullopt;
  // "01.0f.HH.HH.P0.P1.RR.RR.…": two hex digits and a dot per byte.
  const std::size_t p0 = head.size() + 4 * 3;
  if (base.size() < p0 + 5 || base[p0 + 2] != '.') return std::nullopt;
  char* end = nullptr;
  const std::string lo = base.substr(p0, 2), hi = base.substr(p0 + 3, 2);
  const unsigned long b0 = std::strtoul(lo.c_str(), &end, 16);
  if (*end != '\0') return std::nullopt;
  const unsigned long b1 = std::strtoul(hi.c_str(), &end, 16);
  if (*end != '\0') return std::nullopt;
  return static_cast<std::uint16_t>(b0 | (b1 << 8));
}

ShmCleanup::ShmCleanup(int domain, std::string shm_dir, std::string proc_dir)
    : domain_(domain),
      shm_dir_(std::move(shm_dir)),
      proc_dir_(std::move(proc_dir)),
      created_(Clock::now()) {}

void ShmCleanup::watch(pid_t pid) {
  // A second early: file times have the file system's granularity.
  watched_.push_back({pid, Clock::now() - std::chrono::seconds(1)});
}

void ShmCleanup::observe(pid_t pid) {
  std::set<std::string> names;
  names_of(proc_dir_, std::to_string(pid), shm_dir_, names);
  for (const std::string& n : names) {
    if (const auto base = fastdds_shm_base(n)) seen_.insert(*base);
  }
}

std::set<std::string> ShmCleanup::in_use() const {
  std::set<std::string> names;
  // Not this process: its own participant is closed before clean(), but Fast DDS keeps the peers'
  // segments it read mapped until exit (seen: the plant's, 1 run in 3); that is no live user.
  const std::string self = std::to_string(::getpid());
  std::error_code ec;
  for (fs::directory_iterator it(proc_dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string pid = it->path().filename().string();
    if (pid == self || !all_of(pid, 0, [](int c) { return std::isdigit(c); })) continue;
    // Another user's processes are unreadable: they cannot use this user's files unless these
    // were made world-writable, which Fast DDS's are not by default.
    names_of(proc_dir_, pid, shm_dir_, names);
  }
  return names;
}

std::vector<std::string> ShmCleanup::remove_unused(const std::set<std::string>& bases) {
  const std::set<std::string> used = in_use();
  std::vector<std::string> removed;
  busy_.clear();
  for (const std::string& base : bases) {
    const auto family = fastdds_shm_family(base);
    bool busy = false;
    for (const std::string& f : family) busy = busy || used.count(f) > 0;
    if (busy) {
      busy_.push_back(base);
      continue;
    }
    for (const std::string& f : family) {
      if (::unlink((shm_dir_ + "/" + f).c_str()) == 0) removed.push_back(f);
    }
  }
  return removed;
}

std::vector<std::string> ShmCleanup::clean() {
  std::set<std::string> bases = seen_;
  std::error_code ec;
  for (fs::directory_iterator it(shm_dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const auto base = fastdds_shm_base(it->path().filename().string());
    if (!base) continue;
    if (fastdds_port_domain(*base) == domain_) {
      bases.insert(*base);
      continue;
    }
    struct stat st {};
    if (::stat(it->path().c_str(), &st) != 0) continue;
    const auto changed = Clock::from_time_t(st.st_ctime);
    const auto pid16 = datasharing_pid16(*base);
    if (!pid16) {
      // A participant's segment (fastrtps_<16 hex>: a random name; not another domain's port)
      // made since this object was (before the launcher starts its first process; file times
      // come from the kernel's coarse clock, a tick behind: 20 ms of slack): this run's, unless a
      // live process of another maps it (remove_unused keeps those). (Not since the first
      // watch(): the launcher's fault-script participant, made between the starts and the first
      // watch, gave the children time to make theirs: 2 files left, ci-like.)
      const auto made =
          Clock::from_time_t(st.st_ctim.tv_sec) +
          std::chrono::duration_cast<Clock::duration>(std::chrono::nanoseconds(st.st_ctim.tv_nsec));
      if (starts_with(*base, "fastrtps_") && !starts_with(*base, "fastrtps_port") &&
          made >= created_ - std::chrono::milliseconds(20)) {
        bases.insert(*base);
      }
      continue;
    }
    for (const Watched& w : watched_) {
      // Named after one of this run's processes, and made since it started.
      if (static_cast<std::uint16_t>(w.pid & 0xFFFF) == *pid16 && changed >= w.started) {
        bases.insert(*base);
      }
    }
  }
  return remove_unused(bases);
}

std::vector<std::string> ShmCleanup::clean_domain_ports() {
  std::set<std::string> bases;
  std::error_code ec;
  for (fs::directory_iterator it(shm_dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const auto base = fastdds_shm_base(it->path().filename().string());
    if (base && fastdds_port_domain(*base) == domain_) bases.insert(*base);
  }
  return remove_unused(bases);
}

}  // namespace armloop::supervisor
