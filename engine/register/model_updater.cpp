#include "register/model_updater.hpp"

#include <exception>

namespace vfix::reg {

ModelUpdater::ModelUpdater() : thread_([this] { run(); }) {}

ModelUpdater::~ModelUpdater() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cancel_.store(true);
  cv_.notify_all();
  thread_.join();
}

bool ModelUpdater::request(Job job, std::string* error) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (running_ || job_) {
    if (error != nullptr) *error = "an update is already running; this one is dropped";
    return false;
  }
  job_ = std::move(job);
  cv_.notify_all();
  return true;
}

bool ModelUpdater::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_ || static_cast<bool>(job_);
}

void ModelUpdater::wait_idle() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return !running_ && !job_; });
}

std::vector<ModelUpdateReport> ModelUpdater::reports() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reports_;
}

void ModelUpdater::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || static_cast<bool>(job_); });
    if (stop_) return;
    Job job = std::move(job_);
    job_ = nullptr;
    running_ = true;
    lock.unlock();
    ModelUpdateReport r;
    try {
      r = job(cancel_);
    } catch (const std::exception& e) {
      r.ok = false;
      r.error = e.what();
    }
    lock.lock();
    running_ = false;
    reports_.push_back(std::move(r));
    cv_.notify_all();
  }
}

}  // namespace vfix::reg
