// The Fast DDS shared-memory files a run's processes leave in /dev/shm when one is killed
// (SIGKILL runs no destructor), found and removed by the launcher once every process it started
// has exited. Only files of its own: the participants' segments made since it was created (before
// the first child started), the data-sharing segments named after a child's GUID (whose prefix
// carries the low 16 bits of the PID), the ports of its own domain, and any seen mapped by a child
// (observe()); and of those only what no live process maps or holds open, so another bench's live
// files are never touched. (The launcher does not observe() its children while they run: reading
// /proc/PID/maps holds the process's memory-map lock and stalled the loop.)
//
// Fast DDS 2.9's names on Linux (src/cpp/rtps/transport/shared_mem/SharedMemGlobal.hpp,
// SharedMemManager.hpp, src/cpp/rtps/DataSharing/DataSharingNotification.hpp):
//   fastrtps_<16 hex>, fastrtps_<16 hex>_el         a participant's segment, its owner's lock
//   fastrtps_port<N>, _el, _sl, sem.…_mutex          a port (N: the locator's, by domain), its
//                                                    listeners' locks, its named mutex
//   fast_datasharing_<GUID prefix>_<entity id>       a data-sharing writer's pool or reader's
//                                                    notification
// `fastdds shm clean` (Debian's fastdds-tools) removes the segments and ports whose lock no live
// process holds, of every bench on the host, and not the data-sharing files; this keeps to one
// run's and removes those too.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace armloop::supervisor {

// A Fast DDS shared-memory file name with its relatives: the base segment or port name
// ("fastrtps_port7410" for "sem.fastrtps_port7410_mutex"), or nullopt for any other file.
std::optional<std::string> fastdds_shm_base(const std::string& file_name);
// Every file of a base's family: the base, its _el and _sl locks, its sem.…_mutex.
std::vector<std::string> fastdds_shm_family(const std::string& base);
// The domain of a port base under Fast DDS's default port mapping (7400 + 250 · domain + offset,
// offset < 250), or nullopt.
std::optional<int> fastdds_port_domain(const std::string& base);
// The low 16 bits of the PID in a data-sharing file's GUID prefix
// ("fast_datasharing_01.0f.78.fd.8e.05.…": bytes 4-5, little-endian, 0x058e), or nullopt.
std::optional<std::uint16_t> datasharing_pid16(const std::string& base);

class ShmCleanup {
 public:
  using Clock = std::chrono::system_clock;  // file times are wall-clock times

  // Made before the run's first process starts: the participants' segments made since are the
  // run's. `shm_dir` and `proc_dir`: /dev/shm and /proc, other folders in tests.
  explicit ShmCleanup(int domain, std::string shm_dir = "/dev/shm", std::string proc_dir = "/proc");

  // A process this launcher started (its data-sharing files are named after it from now on).
  void watch(pid_t pid);
  // Reads which shared-memory files `pid` maps or holds open now (/proc/PID/maps and fd). Not
  // for a process on a deadline: the read holds its memory-map lock.
  void observe(pid_t pid);
  // Removes the files of this run's processes and the ports of its domain that no live process
  // (other than this one) maps or holds open; call when every watched process has exited and this
  // process's own participants are deleted. Returns the names removed.
  std::vector<std::string> clean();
  // What clean() removes before anything starts: the ports of the domain no live process uses
  // (a previous run's, whose launcher was killed too).
  std::vector<std::string> clean_domain_ports();

  const std::set<std::string>& seen() const { return seen_; }  // the bases observed
  // The bases the last clean kept because a live process used them.
  const std::vector<std::string>& busy() const { return busy_; }

 private:
  std::set<std::string> in_use() const;  // file names mapped or open by any live process
  std::vector<std::string> remove_unused(const std::set<std::string>& bases);

  int domain_;
  std::string shm_dir_;
  std::string proc_dir_;
  std::set<std::string> seen_;
  std::vector<std::string> busy_;
  struct Watched {
    pid_t pid;
    Clock::time_point started;  // a second early (the data-sharing check compares whole seconds)
  };
  std::vector<Watched> watched_;
  Clock::time_point created_;  // when this object was made: before the run's first process
};

}  // namespace armloop::supervisor
