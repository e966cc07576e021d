// What the supervisor knows of a run's other processes — the plant and controller-1..n — from
// their ParticipantStatus samples and the news that a process is gone (common/dds_status.h,
// StatusWatch): who is ready, who failed or vanished (and so ends the run), whether the plant is
// done. Pure: the node takes the samples and hands them here (docs/faults.md: what counts as gone).
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "idl/armloop.h"

namespace armloop::supervisor {

class PeerTable {
 public:
  PeerTable(int joints, std::uint64_t run_id) : n_(joints), run_id_(run_id) {}

  // Participant i's name: 0 "plant", i "controller-i".
  static std::string name(int i) { return i == 0 ? "plant" : "controller-" + std::to_string(i); }

  // A status sample. Other runs' are ignored (but STARTING: a process before its scenario).
  // Once the run is on, "plant" is the process it started with: another one (started again)
  // refuses to join by itself and must not stand for it: take() returns false for it only.
  bool take(const msg::ParticipantStatus& s);
  // A process is gone (its status writer left): `name` and its ParticipantStatus.instance.
  void gone(const std::string& name, std::uint64_t instance);
  // The run starts with the plant process seen now; returns its instance (0: none seen).
  std::uint64_t start_run();

  // A peer that failed or vanished, named with its message; "" if none. While the run is on and
  // `tolerate_controller_loss` (faults.on_loss: hold), a controller's loss is a fault the plant
  // contains and the record shows, not the end of the run.
  std::string problem(bool tolerate_controller_loss) const;
  bool all_ready() const;
  // "plant (never seen), controller-2 (STARTING)": the ones not ready.
  std::string not_ready() const;
  bool plant_done() const;
  // Every controller done, failed or gone (their last checkpoints are in by then).
  bool controllers_finished() const;
  // Participant i's last status, or nullptr if never seen.
  const msg::ParticipantStatus* last(int i) const;

 private:
  struct Peer {
    msg::ParticipantStatus last;
    bool vanished = false;  // its status writer left (the process is gone)
  };
  const Peer* find(int i) const;
  bool ready(int i) const;

  int n_;
  std::uint64_t run_id_;
  bool running_ = false;
  std::uint64_t plant_instance_ = 0;
  std::map<std::string, Peer> peers_;
};

}  // namespace armloop::supervisor
