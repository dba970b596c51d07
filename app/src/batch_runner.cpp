#include "imubench/app/batch_runner.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <atomic>
#include <exception>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "imubench/app/run.hpp"
#include "imubench/app/run_folder.hpp"

namespace imubench::app {
namespace {

/// Stage results shared between runs, each computed by the first run that needs it and dropped
/// after the last (the number of uses is known in advance).
template <class T>
class SharedStage {
 public:
  void expect(const std::string& key) { ++entries_[key].remaining; }

  std::shared_ptr<const T> get(const std::string& key, const std::function<T()>& make) {
    std::unique_lock lock(mutex_);
    Entry& e = entries_.at(key);
    if (!e.started) {
      e.started = true;
      std::promise<std::shared_ptr<const T>> promise;
      e.value = promise.get_future().share();
      lock.unlock();
      try {
        promise.set_value(std::make_shared<const T>(make()));
      } catch (...) {
        promise.set_exception(std::current_exception());
      }
      lock.lock();
    }
    const auto value = e.value;
    lock.unlock();
    return value.get();
  }

  /// Only one run needs it: compute it without keeping it.
  bool single(const std::string& key) const {
    std::lock_guard lock(mutex_);
    return entries_.at(key).remaining == 1;
  }

  void release(const std::string& key) {
    std::lock_guard lock(mutex_);
    auto it = entries_.find(key);
    if (--it->second.remaining == 0) entries_.erase(it);
  }

 private:
  struct Entry {
    std::size_t remaining = 0;
    bool started = false;
    std::shared_future<std::shared_ptr<const T>> value;
  };
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

BatchOutcome finish(const Scenario& scenario, const Measurement& m, const std::filesystem::path& keep_dir, bool plots) {
  BatchOutcome out;
  // a kept run's folder first: its estimators stream their est_*.csv into it
  std::optional<RunFolder> folder;
  if (!keep_dir.empty()) folder.emplace(keep_dir, true);
  const Estimates estimates =
      estimateAndScore(scenario, m, 1, folder ? EstimateOutput{folder->dir(), plots} : EstimateOutput{});
  out.metrics = runMetrics(scenario, m, estimates);
  if (!estimates.ellipsoid.fit.ok) out.not_run.emplace_back("ellipsoid_fit", "refused: " + estimates.ellipsoid.fit.refusal);
  for (const auto& d : estimates.disabled) out.not_run.emplace_back(d.spec.name, d.reason);
  if (folder) {
    writeRunFiles(folder->dir(), scenario, m, estimates, plots, 1);
    folder->commit();
  }
  return out;
}

}  // namespace

// Every run allocates the same large buffers (streams of a few MB). glibc serves buffers above
// its mmap threshold with mmap and unmaps them at free (or trims a freed heap top), so each run
// page-faults its buffers in again: about a quarter of a batch's CPU time. Raising the threshold to
// glibc's maximum and the trim threshold lets later runs reuse the freed memory. A worker thread's
// own arena grows in heaps of at most 64 MB and unmaps a heap once it is empty, which the trim
// threshold does not stop: one arena for all threads (a run allocates a few large buffers, so
// they rarely wait for its lock) saves the other workers' faults, a tenth of a draw's CPU on 2 jobs.
void keepFreedBuffersForReuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  mallopt(M_ARENA_MAX, 1);
#endif
}

Handling simulateBatchHandling(const Scenario& scenario, const sim::Environment& field) {
  Scenario s = scenario;
  s.environment.field_magnitude_uT = field.field_magnitude_uT;
  s.environment.inclination = field.inclination;
  s.environment.declination = field.declination;
  return simulateHandling(s);
}

BatchOutcome runBatchItem(const Scenario& scenario, const sim::Environment& field, const std::filesystem::path& keep_dir,
                          bool plots) {
  const Handling handling = simulateBatchHandling(scenario, field);
  return finish(scenario, measureSensor(scenario, truthOnHandling(handling, scenario)), keep_dir, plots);
}

void runBatch(std::span<const BatchItem> items, const sim::Environment& field, unsigned jobs,
              const std::function<void(const BatchItem&, BatchOutcome)>& done) {
  keepFreedBuffersForReuse();
  // the stage keys of every item, and an order that runs the items of a handling together
  std::vector<std::string> handling_key(items.size()), device_key(items.size());
  SharedStage<Handling> handlings;
  SharedStage<Measurement> measurements;
  std::map<std::string, std::size_t> first_seen;
  for (std::size_t i = 0; i < items.size(); ++i) {
    handling_key[i] = handlingText(*items[i].scenario);
    device_key[i] = deviceText(*items[i].scenario);
    handlings.expect(handling_key[i]);
    measurements.expect(device_key[i]);
    first_seen.emplace(handling_key[i], first_seen.size());
  }
  std::vector<std::size_t> order(items.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return first_seen[handling_key[a]] < first_seen[handling_key[b]]; });

  std::mutex done_mutex;
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> next{0};
  std::exception_ptr done_error;
  const auto worker = [&] {
    for (std::size_t n = next++; n < order.size() && !stop; n = next++) {
      const std::size_t i = order[n];
      const BatchItem& item = items[i];
      const Scenario& s = *item.scenario;
      BatchOutcome outcome;
      try {
        const auto handling = handlings.get(handling_key[i], [&] { return simulateBatchHandling(s, field); });
        const auto measure = [&] { return measureSensor(s, truthOnHandling(*handling, s)); };
        if (measurements.single(device_key[i])) {
          outcome = finish(s, measure(), item.keep_dir, item.keep_plots);
        } else {
          outcome = finish(s, *measurements.get(device_key[i], measure), item.keep_dir, item.keep_plots);
        }
      } catch (const std::exception& e) {
        outcome.metrics.clear();
        outcome.error = e.what();
      }
      handlings.release(handling_key[i]);
      measurements.release(device_key[i]);
      std::lock_guard lock(done_mutex);
      if (stop) continue;
      try {
        done(item, std::move(outcome));
      } catch (...) {
        done_error = std::current_exception();
        stop = true;
      }
    }
  };
  const unsigned n_threads = static_cast<unsigned>(std::min<std::size_t>(std::max(jobs, 1u), items.size()));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < n_threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (done_error) std::rethrow_exception(done_error);
}

}  // namespace imubench::app
