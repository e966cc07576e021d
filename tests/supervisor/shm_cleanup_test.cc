// The launcher's clean-up of Fast DDS shared-memory files, on a folder of the test's own standing
// in for /dev/shm: what it removes is its run's (files a child mapped or held open, data-sharing
// files named after a child, its domain's ports) and unused; another bench's files and anything a
// live process uses stay.
#include "supervisor/shm_cleanup.h"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace armloop::supervisor {
namespace {

namespace fs = std::filesystem;
using ::testing::UnorderedElementsAre;
using ::testing::UnorderedElementsAreArray;

TEST(ShmNamesTest, EveryFileOfAFamilyHasItsBase) {
  EXPECT_EQ(fastdds_shm_base("fastrtps_port7410"), "fastrtps_port7410");
  EXPECT_EQ(fastdds_shm_base("fastrtps_port7410_el"), "fastrtps_port7410");
  EXPECT_EQ(fastdds_shm_base("fastrtps_port7410_sl"), "fastrtps_port7410");
  EXPECT_EQ(fastdds_shm_base("sem.fastrtps_port7410_mutex"), "fastrtps_port7410");
  EXPECT_EQ(fastdds_shm_base("fastrtps_0123456789abcdef"), "fastrtps_0123456789abcdef");
  EXPECT_EQ(fastdds_shm_base("fastrtps_0123456789abcdef_el"), "fastrtps_0123456789abcdef");
  const std::string ds = "fast_datasharing_01.0f.78.fd.8e.05.7d.87.00.00.00.00_0.0.5.4";
  EXPECT_EQ(fastdds_shm_base(ds), ds);
  for (const char* other : {"libpod_lock", "fastrtps_", "fastrtps_xyz", "fastrtps_port",
                            "sem.other_mutex", "fastrtps_0123456789ABCDEF", "fastrtps_port7a"}) {
    EXPECT_EQ(fastdds_shm_base(other), std::nullopt) << other;
  }
  EXPECT_THAT(fastdds_shm_family("fastrtps_port7410"),
              UnorderedElementsAre("fastrtps_port7410", "fastrtps_port7410_el",
                                   "fastrtps_port7410_sl", "sem.fastrtps_port7410_mutex"));
  EXPECT_THAT(fastdds_shm_family(ds), UnorderedElementsAre(ds));
}

TEST(ShmNamesTest, PortsGiveTheirDomainAndDataSharingFilesTheirPid) {
  // 7400 + 250 d + offset, offset < 250: domain 0 from 7400, domain 201 from 57650.
  EXPECT_EQ(fastdds_port_domain("fastrtps_port7410"), 0);
  EXPECT_EQ(fastdds_port_domain("fastrtps_port57660"), 201);
  EXPECT_EQ(fastdds_port_domain("fastrtps_port57649"), 200);
  EXPECT_EQ(fastdds_port_domain("fastrtps_port7399"), std::nullopt);
  EXPECT_EQ(fastdds_port_domain("fastrtps_0123456789abcdef"), std::nullopt);
  // GUID prefix bytes 4-5: the PID's low 16 bits, little-endian (8e 05: 0x058e).
  EXPECT_EQ(datasharing_pid16("fast_datasharing_01.0f.78.fd.8e.05.7d.87.00.00.00.00_0.0.5.4"),
            0x058e);
  EXPECT_EQ(datasharing_pid16("fast_datasharing_01.0f"), std::nullopt);
  EXPECT_EQ(datasharing_pid16("fastrtps_port7410"), std::nullopt);
}

class ShmCleanupTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test process: ctest runs the cases of this fixture in parallel.
    dir_ = ::testing::TempDir() + "armloop-shm-cleanup-test-" + std::to_string(::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    for (const pid_t pid : children_) {
      kill(pid, SIGKILL);  // by PID: only what this test forked
      waitpid(pid, nullptr, 0);
    }
    fs::remove_all(dir_);
  }
  void make(const std::vector<std::string>& names) const {
    for (const auto& n : names) std::ofstream(dir_ + "/" + n) << "x";
  }
  std::vector<std::string> left() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    return names;
  }
  // A child that maps `mapped` and holds `opened` open, then waits to be killed.
  pid_t child_using(const std::string& mapped, const std::string& opened) {
    int ready[2];
    EXPECT_EQ(pipe(ready), 0);
    const pid_t pid = fork();
    if (pid == 0) {
      close(ready[0]);
      const int m = open((dir_ + "/" + mapped).c_str(), O_RDONLY);
      void* p = m >= 0 ? mmap(nullptr, 1, PROT_READ, MAP_SHARED, m, 0) : MAP_FAILED;
      if (m >= 0) close(m);  // the mapping stays, the descriptor goes
      const int o = open((dir_ + "/" + opened).c_str(), O_RDONLY);
      const char ok = (p != MAP_FAILED && o >= 0) ? 'y' : 'n';
      if (write(ready[1], &ok, 1) != 1) _exit(1);
      for (;;) pause();
    }
    close(ready[1]);
    char ok = 0;
    EXPECT_EQ(read(ready[0], &ok, 1), 1);
    close(ready[0]);
    EXPECT_EQ(ok, 'y');
    children_.push_back(pid);
    return pid;
  }
  void kill_child(pid_t pid) {
    kill(pid, SIGKILL);  // by PID: this test's child
    waitpid(pid, nullptr, 0);
    children_.erase(std::find(children_.begin(), children_.end(), pid));
  }

  std::string dir_;
  std::vector<pid_t> children_;
};

TEST_F(ShmCleanupTest, RemovesWhatAKilledChildLeftAndNothingElse) {
  const std::vector<std::string> ours = {"fastrtps_00000000000000aa",
                                         "fastrtps_00000000000000aa_el"};
  // Domain 3's ports: 8150-8399. Domain 4's begin at 8400.
  const std::vector<std::string> port = {"fastrtps_port8160", "sem.fastrtps_port8160_mutex"};
  const std::vector<std::string> others = {"fastrtps_00000000000000bb",
                                           "fastrtps_00000000000000bb_el", "fastrtps_port8410",
                                           "sem.fastrtps_port8410_mutex", "libpod_lock"};
  make(ours);
  make(port);
  make(others);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // beyond the file times' slack
  ShmCleanup shm(3, dir_);
  const pid_t child = child_using(ours[0], ours[1]);
  shm.watch(child);
  shm.observe(child);
  EXPECT_THAT(shm.seen(), UnorderedElementsAre("fastrtps_00000000000000aa"));
  kill_child(child);
  std::vector<std::string> removed = ours;
  removed.insert(removed.end(), port.begin(), port.end());
  EXPECT_THAT(shm.clean(), UnorderedElementsAreArray(removed));
  EXPECT_THAT(left(), UnorderedElementsAreArray(others));
}

TEST_F(ShmCleanupTest, ASegmentMadeDuringTheRunIsRemovedUnobservedUnlessALiveProcessMapsIt) {
  const std::vector<std::string> before = {"fastrtps_00000000000000bb",
                                           "fastrtps_00000000000000bb_el"};
  make(before);  // another bench's, older than this run: kept
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // beyond the file times' slack
  ShmCleanup shm(3, dir_);
  const pid_t child = child_using("fastrtps_00000000000000bb", "fastrtps_00000000000000bb_el");
  shm.watch(child);  // never observed: the launcher does not read /proc/PID/maps during a run
  const std::vector<std::string> ours = {"fastrtps_00000000000000cc",
                                         "fastrtps_00000000000000cc_el"};
  make(ours);
  const std::vector<std::string> live = {"fastrtps_00000000000000dd",
                                         "fastrtps_00000000000000dd_el"};
  make(live);
  const pid_t other = child_using(live[0], live[1]);  // another live process maps it
  kill_child(child);
  EXPECT_THAT(shm.clean(), UnorderedElementsAreArray(ours));
  std::vector<std::string> kept = before;
  kept.insert(kept.end(), live.begin(), live.end());
  EXPECT_THAT(left(), UnorderedElementsAreArray(kept));
  kill_child(other);
}

TEST_F(ShmCleanupTest, KeepsWhatALiveProcessUses) {
  make({"fastrtps_00000000000000aa", "fastrtps_00000000000000aa_el", "fastrtps_port8160",
        "fastrtps_port8160_el", "sem.fastrtps_port8160_mutex"});
  ShmCleanup shm(3, dir_);
  const pid_t dead = child_using("fastrtps_00000000000000aa", "fastrtps_00000000000000aa_el");
  shm.watch(dead);
  shm.observe(dead);
  kill_child(dead);
  // Another process (a participant of the same domain, alive) maps the segment and holds the
  // port's lock: neither family is touched, not even its unused files.
  child_using("fastrtps_00000000000000aa", "fastrtps_port8160_el");
  EXPECT_TRUE(shm.clean().empty());
  EXPECT_EQ(left().size(), 5u);
  EXPECT_THAT(shm.busy(), UnorderedElementsAre("fastrtps_00000000000000aa", "fastrtps_port8160"));
}

TEST_F(ShmCleanupTest, DataSharingFilesNamedAfterAChild) {
  ShmCleanup shm(3, dir_);
  make({"fastrtps_port8160"});
  const pid_t child = child_using("fastrtps_port8160", "fastrtps_port8160");  // any file
  const unsigned lo = static_cast<unsigned>(child) & 0xFF, hi = (child >> 8) & 0xFF;
  char mine[96], other[96];
  std::snprintf(mine, sizeof mine,
                "fast_datasharing_01.0f.78.fd.%02x.%02x.11.22.00.00.00.00_0.0.5.4", lo, hi);
  std::snprintf(other, sizeof other,
                "fast_datasharing_01.0f.78.fd.%02x.%02x.11.22.00.00.00.00_0.0.5.4", lo ^ 0x1, hi);
  shm.watch(child);
  make({mine, other});
  kill_child(child);
  EXPECT_THAT(shm.clean(), UnorderedElementsAre(mine, "fastrtps_port8160"));
  EXPECT_THAT(left(), UnorderedElementsAre(other));
}

TEST_F(ShmCleanupTest, BeforeAStartOnlyTheDomainsUnusedPorts) {
  make({"fastrtps_port8160", "sem.fastrtps_port8160_mutex", "fastrtps_port8161",
        "fastrtps_port8410", "fastrtps_00000000000000aa", "fastrtps_00000000000000aa_el"});
  child_using("fastrtps_port8161", "fastrtps_port8161");
  ShmCleanup shm(3, dir_);
  EXPECT_THAT(shm.clean_domain_ports(),
              UnorderedElementsAre("fastrtps_port8160", "sem.fastrtps_port8160_mutex"));
  EXPECT_THAT(left(),
              UnorderedElementsAre("fastrtps_port8161", "fastrtps_port8410",
                                   "fastrtps_00000000000000aa", "fastrtps_00000000000000aa_el"));
}

}  // namespace
}  // namespace armloop::supervisor
