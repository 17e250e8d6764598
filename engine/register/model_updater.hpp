// The modeler thread of the paper's Fig. 2, as far as updates go: takes one
// update job at a time (a rule's update(...)), runs it off the haptic and
// behaviour-selection threads, and keeps the reports. A request while a job
// runs is refused, not queued: two registrations of the same exploration
// would swap the model twice for nothing.
//
// Threads: request() [any, usually behaviour selection]; reports(),
// busy() [any]; wait_idle(), destructor [main] (the destructor cancels and
// joins: a generation's models outlive its updater's jobs).
#pragma once

#include "register/model_update.hpp"

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace vfix::reg {

class ModelUpdater {
 public:
  using Job = std::function<ModelUpdateReport(const std::atomic<bool>& cancel)>;

  ModelUpdater();
  ~ModelUpdater();
  ModelUpdater(const ModelUpdater&) = delete;
  ModelUpdater& operator=(const ModelUpdater&) = delete;

  // False, with the reason, while a job runs.
  bool request(Job job, std::string* error);
  bool busy() const;
  void wait_idle();
  std::vector<ModelUpdateReport> reports() const;

 private:
  void run();

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  Job job_;
  bool running_ = false, stop_ = false;
  std::atomic<bool> cancel_{false};
  std::vector<ModelUpdateReport> reports_;
  std::thread thread_;
};

}  // namespace vfix::reg
