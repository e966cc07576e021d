#include "supervisor/worker_pool.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/errors.h"

namespace armloop::supervisor {

void run_on_workers(std::size_t count, int workers, const std::function<void(std::size_t)>& job,
                    const std::function<void(std::size_t, std::size_t)>& progress,
                    const std::function<std::string(std::size_t)>& name_of) {
  if (workers <= 0) workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  workers = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(workers), std::max<std::size_t>(count, 1)));
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> cancelled{false};
  std::mutex error_mutex;
  std::string error;
  const auto work = [&] {
    for (std::size_t i = next++; i < count && !cancelled; i = next++) {
      try {
        job(i);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (error.empty()) error = (name_of ? name_of(i) + ": " : std::string()) + e.what();
      }
      ++done;
    }
  };
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w) threads.emplace_back(work);
  std::exception_ptr interrupted;
  while (done < count && !interrupted) {
    try {
      if (progress) progress(done, count);
    } catch (...) {
      interrupted = std::current_exception();
      cancelled = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& t : threads) t.join();
  if (interrupted) std::rethrow_exception(interrupted);
  if (progress) progress(count, count);
  if (!error.empty()) throw InputError(error);
}

}  // namespace armloop::supervisor
