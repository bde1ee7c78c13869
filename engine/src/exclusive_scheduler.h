// Keeping runs that name a common exclusive resource (ABI 1.3: a robot, a camera) from running at
// once, without a worker thread ever waiting for one. The sweep runner uses it for the points of
// a sweep whose plugins name resources (docs/plugin-authoring.md, "Exclusive resources").
//
// The protocol, for each item (a point) on any worker thread:
//   if (scheduler.AcquireOrWait(item)) {      // its resources were free: they are now held
//     queue = {item};
//     while (queue not empty) { x = pop(queue); run x; queue += scheduler.Release(x.resources); }
//   }                                          // else: it waits, and some worker runs it later
// An item that finds one of its resources held waits in the scheduler, holding no thread; the
// worker that frees the last resource it needs gets it back from Release, its resources already
// held, and runs it next (in arrival order among those that became runnable). Since every held
// resource is released by a worker that then looks at the waiting items, every item runs, once.
#ifndef LADDER_ENGINE_EXCLUSIVE_SCHEDULER_H_
#define LADDER_ENGINE_EXCLUSIVE_SCHEDULER_H_

#include <algorithm>
#include <list>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace ladder {

/// `Item` is movable and has `std::vector<std::string> resources`. Thread-safe; the lock guards
/// only the sets of held names and waiting items, for the time of a few set operations.
template <class Item>
class ExclusiveScheduler {
 public:
  /// True: the item's resources were free and the caller now holds them (it keeps the item).
  /// False: the item waits in the scheduler (moved from) until Release hands it to a worker.
  bool AcquireOrWait(Item& item) {
    const std::lock_guard lock(mutex_);
    if (AllFree(item.resources)) {
      held_.insert(item.resources.begin(), item.resources.end());
      return true;
    }
    waiting_.push_back(std::move(item));
    return false;
  }

  /// Frees `resources` (held by the caller) and returns the waiting items that can now run, in
  /// arrival order, their resources held on the caller's behalf.
  std::vector<Item> Release(const std::vector<std::string>& resources) {
    const std::lock_guard lock(mutex_);
    for (const std::string& r : resources) held_.erase(r);
    std::vector<Item> runnable;
    for (auto it = waiting_.begin(); it != waiting_.end();) {
      if (AllFree(it->resources)) {
        held_.insert(it->resources.begin(), it->resources.end());
        runnable.push_back(std::move(*it));
        it = waiting_.erase(it);
      } else {
        ++it;
      }
    }
    return runnable;
  }

  /// Items waiting now (for tests and progress).
  size_t waiting() const {
    const std::lock_guard lock(mutex_);
    return waiting_.size();
  }

 private:
  bool AllFree(const std::vector<std::string>& resources) const {
    return std::none_of(resources.begin(), resources.end(),
                        [&](const std::string& r) { return held_.count(r) > 0; });
  }

  mutable std::mutex mutex_;
  std::set<std::string> held_;
  std::list<Item> waiting_;
};

}  // namespace ladder

#endif  // LADDER_ENGINE_EXCLUSIVE_SCHEDULER_H_
