#include "supervisor/peer_table.h"

#include "common/dds_status.h"
#include "common/dds_topics.h"

namespace armloop::supervisor {

bool PeerTable::take(const msg::ParticipantStatus& s) {
  if (s.run_id() != run_id_ && s.state() != msg::PARTICIPANT_STARTING) return true;
  const std::string who = s.participant().to_string();
  if (running_ && who == "plant" && s.instance() != plant_instance_) return false;
  Peer& peer = peers_[who];
  peer.last = s;
  peer.vanished = false;
  return true;
}

void PeerTable::gone(const std::string& who, std::uint64_t instance) {
  if (running_ && who == "plant" && instance != plant_instance_) return;
  const auto it = peers_.find(who);
  if (it != peers_.end() && it->second.last.instance() == instance) it->second.vanished = true;
}

std::uint64_t PeerTable::start_run() {
  const Peer* plant = find(0);
  plant_instance_ = plant == nullptr ? 0 : plant->last.instance();
  running_ = true;
  return plant_instance_;
}

const PeerTable::Peer* PeerTable::find(int i) const {
  const auto it = peers_.find(name(i));
  return it == peers_.end() ? nullptr : &it->second;
}

const msg::ParticipantStatus* PeerTable::last(int i) const {
  const Peer* p = find(i);
  return p == nullptr ? nullptr : &p->last;
}

std::string PeerTable::problem(bool tolerate_controller_loss) const {
  for (int i = 0; i <= n_; ++i) {
    if (i > 0 && running_ && tolerate_controller_loss) continue;
    const Peer* p = find(i);
    if (p == nullptr) continue;
    const bool ended =
        p->last.state() == msg::PARTICIPANT_DONE || p->last.state() == msg::PARTICIPANT_STOPPED;
    if (p->vanished && !ended) {
      return name(i) + " vanished (no liveliness for " + std::to_string(dds::kStatusLease.count()) +
             " ms) in state " + dds::state_name(p->last.state());
    }
    if (p->last.state() == msg::PARTICIPANT_FAILED && p->last.run_id() == run_id_) {
      return name(i) + " failed: " + p->last.message().to_string();
    }
    // Stopped on request (someone's Ctrl-C or SIGTERM to that process): the run cannot go on,
    // and that is what it says, not a failure.
    if (p->last.state() == msg::PARTICIPANT_STOPPED && p->last.run_id() == run_id_) {
      return name(i) + " was stopped on request: " + p->last.message().to_string();
    }
  }
  return "";
}

bool PeerTable::ready(int i) const {
  const Peer* p = find(i);
  return p != nullptr && p->last.run_id() == run_id_ && p->last.state() == msg::PARTICIPANT_READY;
}

bool PeerTable::all_ready() const {
  for (int i = 0; i <= n_; ++i) {
    if (!ready(i)) return false;
  }
  return true;
}

std::string PeerTable::not_ready() const {
  std::string missing;
  for (int i = 0; i <= n_; ++i) {
    if (ready(i)) continue;
    const Peer* p = find(i);
    missing += (missing.empty() ? "" : ", ") + name(i) + " (" +
               (p == nullptr ? std::string("never seen") : dds::state_name(p->last.state())) + ")";
  }
  return missing;
}

bool PeerTable::plant_done() const {
  const Peer* p = find(0);
  return p != nullptr && p->last.state() == msg::PARTICIPANT_DONE;
}

bool PeerTable::controllers_finished() const {
  for (int i = 1; i <= n_; ++i) {
    const Peer* p = find(i);
    if (p == nullptr) return false;
    const auto st = p->last.state();
    if (st != msg::PARTICIPANT_DONE && st != msg::PARTICIPANT_FAILED &&
        st != msg::PARTICIPANT_STOPPED && !p->vanished) {
      return false;
    }
  }
  return true;
}

}  // namespace armloop::supervisor
