#include "plant_service/rejection_counts.h"

#include <array>

namespace armloop::plant {
namespace {

using Stats = msg::LoopStatistics;
struct Field {
  Rejection reason;
  void (Stats::*set)(std::uint32_t);
  std::uint32_t (Stats::*get)() const;
};

// The generated accessors are overloaded (value, const value, reference): pick the two we use.
constexpr auto setter(void (Stats::*f)(std::uint32_t)) { return f; }
constexpr auto getter(std::uint32_t (Stats::*f)() const) { return f; }

const std::array<Field, kRejectionKinds> kFields = {{
    {Rejection::kWrongRun, setter(&Stats::rejected_wrong_run), getter(&Stats::rejected_wrong_run)},
    {Rejection::kJoint, setter(&Stats::rejected_joint), getter(&Stats::rejected_joint)},
    {Rejection::kNonFinite, setter(&Stats::rejected_non_finite),
     getter(&Stats::rejected_non_finite)},
    {Rejection::kOverLimit, setter(&Stats::rejected_over_limit),
     getter(&Stats::rejected_over_limit)},
    {Rejection::kStale, setter(&Stats::rejected_stale), getter(&Stats::rejected_stale)},
    {Rejection::kFuture, setter(&Stats::rejected_future), getter(&Stats::rejected_future)},
    {Rejection::kForeignWriter, setter(&Stats::rejected_foreign_writer),
     getter(&Stats::rejected_foreign_writer)},
}};

}  // namespace

void set_rejections(const CommandGate& gate, msg::LoopStatistics& s) {
  for (const Field& f : kFields) (s.*f.set)(static_cast<std::uint32_t>(gate.count(f.reason)));
}

std::vector<std::pair<std::string, std::uint64_t>> rejections_of(const msg::LoopStatistics& s) {
  std::vector<std::pair<std::string, std::uint64_t>> out;
  for (const Field& f : kFields) out.emplace_back(rejection_name(f.reason), (s.*f.get)());
  return out;
}

}  // namespace armloop::plant
