// Counts every operator new of the test binary it is linked into (allocation_counter.cc replaces
// the global allocation functions): what a test reads before and after the per-step path, to
// show that path allocates nothing.
#pragma once

#include <cstdint>

namespace armloop::testing {

// The allocations so far, by any thread of the binary.
std::uint64_t allocations();

}  // namespace armloop::testing
