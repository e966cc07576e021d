#include "supervisor/joint_owners.h"

#include <fmt/format.h>

namespace armloop::supervisor {

namespace {

std::string describe(const JointOwners::Claim& c) {
  return fmt::format("controller instance {} (pid {} on {}, writer {})", c.instance, c.pid,
                     c.host.empty() ? "?" : c.host, guid_text(c.writer));
}

}  // namespace

JointOwners::JointOwners(int joints) : n_(joints), joints_(static_cast<std::size_t>(joints)) {}

void JointOwners::claim(int joint, const Claim& c) {
  if (joint < 0 || joint >= n_ || is_null(c.writer)) return;
  Joint& j = joints_[static_cast<std::size_t>(joint)];
  if (j.owner && j.owner->instance == c.instance) return;
  if (j.pending && j.pending->instance == c.instance) return;
  if (!started_) {
    j.owner = c;  // before the start, the latest claim is the one that starts
    return;
  }
  j.pending = c;
}

void JointOwners::gone(int joint, std::uint64_t instance) {
  if (joint < 0 || joint >= n_) return;
  Joint& j = joints_[static_cast<std::size_t>(joint)];
  if (j.owner && j.owner->instance == instance) j.owner_gone = true;
  if (j.pending && j.pending->instance == instance) j.pending.reset();
}

bool JointOwners::all_claimed() const {
  for (const Joint& j : joints_) {
    if (!j.owner) return false;
  }
  return true;
}

std::vector<JointOwners::Assignment> JointOwners::start() {
  started_ = true;
  std::vector<Assignment> out;
  for (int i = 0; i < n_; ++i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    if (j.owner) out.push_back({i, *j.owner});
  }
  return out;
}

std::vector<JointOwners::Assignment> JointOwners::accept_pending() {
  std::vector<Assignment> out;
  for (int i = 0; i < n_; ++i) {
    Joint& j = joints_[static_cast<std::size_t>(i)];
    if (!j.pending || !acceptable(i)) continue;  // the owner is alive and in charge
    if (j.owner) j.former.push_back(*j.owner);
    j.owner = j.pending;
    j.owner_gone = false;
    j.pending.reset();
    out.push_back({i, *j.owner});
  }
  return out;
}

bool JointOwners::acceptable(int joint) const {
  const Joint& j = joints_[static_cast<std::size_t>(joint)];
  return !j.owner || j.owner_gone || (lost_mask_ & (1u << joint)) != 0;
}

const JointOwners::Claim* JointOwners::owner(int joint) const {
  if (joint < 0 || joint >= n_) return nullptr;
  const Joint& j = joints_[static_cast<std::size_t>(joint)];
  return j.owner ? &*j.owner : nullptr;
}

bool JointOwners::knows(int joint, std::uint64_t instance) const {
  if (joint < 0 || joint >= n_) return false;
  const Joint& j = joints_[static_cast<std::size_t>(joint)];
  return (j.owner && j.owner->instance == instance) ||
         (j.pending && j.pending->instance == instance);
}

std::optional<std::uint64_t> JointOwners::owner_id(int joint) const {
  const Claim* c = owner(joint);
  if (c == nullptr) return std::nullopt;
  return writer_id(c->writer);
}

bool JointOwners::note_command(int joint, const WriterGuid& writer) {
  if (joint < 0 || joint >= n_) return false;
  const Joint& j = joints_[static_cast<std::size_t>(joint)];
  if (j.owner && j.owner->writer == writer) return true;
  for (Foreign& f : foreign_) {
    if (f.joint == joint && f.writer == writer) {
      ++f.count;
      return false;
    }
  }
  bool former = false;
  for (const Claim& c : j.former) former = former || c.writer == writer;
  foreign_.push_back({joint, writer, 1, former});
  return false;
}

std::vector<std::string> JointOwners::problems() const {
  std::vector<std::string> out;
  for (const Foreign& f : foreign_) {
    const Joint& j = joints_[static_cast<std::size_t>(f.joint)];
    out.push_back(
        fmt::format("joint {}: {} command{} from writer {}, which does not own it{} (owner: {})",
                    f.joint + 1, f.count, f.count == 1 ? "" : "s", guid_text(f.writer),
                    f.former_owner ? " any more (a former owner)" : "",
                    j.owner ? describe(*j.owner) : std::string("none")));
  }
  for (int i = 0; i < n_; ++i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    // One that accept_pending() would take now came too late for the run, not against an owner.
    if (j.pending && !acceptable(i)) {
      out.push_back(fmt::format("joint {}: {} claimed it while its owner was alive: not accepted",
                                i + 1, describe(*j.pending)));
    }
  }
  return out;
}

std::uint64_t JointOwners::foreign_commands() const {
  std::uint64_t n = 0;
  for (const Foreign& f : foreign_) n += f.count;
  return n;
}

}  // namespace armloop::supervisor
