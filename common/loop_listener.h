// A loop's step run inside Fast DDS's DataReader listener: the thread that received the sample
// takes it and answers (a controller its command, the plant the next step), so no second thread
// is woken per sample. That is the pattern of the middleware floor (tests/bench/dds_floor.cc)
// and the fastest one measured here (docs/performance.md: a waiting thread costs a wake-up per
// hop).
//
// Lifetime: declare the LoopListener before the dds::Participant whose readers call it. The
// participant's destructor deletes the readers, after which no callback runs; the loop object
// (shorter-lived) attaches itself for its run and detaches before it goes, so a callback in
// flight at that moment finds no target instead of a destroyed loop.
//
// Threads: one mutex serializes every callback (several readers, and with two transports two
// receive threads, may call) and the loop's own thread, which takes lock() for whatever it does
// with the loop's state once attached (timeouts, status, the end of the run). ThreadSanitizer
// sees that mutex (it is armloop's, not Fast DDS's): config/tsan.supp.
#pragma once
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include <condition_variable>
#include <mutex>

namespace armloop::dds {

class LoopListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  // What the listener calls with the mutex held: take the reader's samples and act on them.
  class Target {
   public:
    virtual void on_samples(eprosima::fastdds::dds::DataReader* reader) = 0;

   protected:
    ~Target() = default;
  };

  LoopListener() = default;
  LoopListener(const LoopListener&) = delete;
  LoopListener& operator=(const LoopListener&) = delete;

  // From now on callbacks go to `target` (nullptr: nowhere).
  void attach(Target* target) {
    std::lock_guard<std::mutex> guard(mutex_);
    target_ = target;
  }
  // Serializes the loop's own thread with the callbacks.
  std::unique_lock<std::mutex> lock() { return std::unique_lock<std::mutex>(mutex_); }
  // The loop's thread waits (its lock() held) until notified or `timeout`; a target notifies
  // (from a callback, with the lock held) when the loop's thread has something to do.
  template <class Duration>
  void wait_for(std::unique_lock<std::mutex>& lock, Duration timeout) {
    cv_.wait_for(lock, timeout);
  }
  void notify() { cv_.notify_all(); }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    std::lock_guard<std::mutex> guard(mutex_);
    if (target_ != nullptr) target_->on_samples(reader);
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  Target* target_ = nullptr;
};

// Attaches `target` to `listener` and `readers` for its scope (data-available only), and
// detaches it on every way out of the scope.
class ListeningScope {
 public:
  template <class Readers>
  ListeningScope(LoopListener& listener, LoopListener::Target& target, const Readers& readers)
      : listener_(listener) {
    listener_.attach(&target);
    for (eprosima::fastdds::dds::DataReader* r : readers) {
      r->set_listener(&listener_, eprosima::fastdds::dds::StatusMask::data_available());
    }
  }
  ~ListeningScope() { listener_.attach(nullptr); }
  ListeningScope(const ListeningScope&) = delete;
  ListeningScope& operator=(const ListeningScope&) = delete;

 private:
  LoopListener& listener_;
};

}  // namespace armloop::dds
