// Independent jobs on every core: what `armloop sweep` and the Python API's sweeps run their
// in-process runs on. No job shares state with another; the caller's thread only reports.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace armloop::supervisor {

// Calls job(i) for every i in [0, count) on `workers` threads (0: every core), each i once.
// `progress(done, count)`, when given, is called from the calling thread about every 100 ms and
// once at the end; it may throw (an interrupt): then the jobs not yet started are skipped, the
// running ones finish, and its exception is rethrown. A job's exception does not stop the others;
// the first one's text (prefixed by `name_of(i)` when given) is rethrown as InputError once all
// are done.
void run_on_workers(std::size_t count, int workers, const std::function<void(std::size_t)>& job,
                    const std::function<void(std::size_t, std::size_t)>& progress = nullptr,
                    const std::function<std::string(std::size_t)>& name_of = nullptr);

}  // namespace armloop::supervisor
