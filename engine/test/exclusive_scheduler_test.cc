// The scheduler of exclusive resources (exclusive_scheduler.h): a waiting item goes to the worker
// that frees its last resource, never two items on one resource at once, every item run once.
// From plain threads, so that scripts/test also runs it under ThreadSanitizer.
#include "exclusive_scheduler.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace ladder {
namespace {

struct Item {
  int id = 0;
  std::vector<std::string> resources;
};

std::vector<int> Ids(const std::vector<Item>& items) {
  std::vector<int> ids;
  ids.reserve(items.size());
  for (const Item& i : items) ids.push_back(i.id);
  return ids;
}

TEST(ExclusiveScheduler, AWaitingItemGoesToTheWorkerThatFreesItsLastResource) {
  ExclusiveScheduler<Item> s;
  Item a{1, {"r"}}, c{3, {"s"}}, b{2, {"r", "s"}}, d{4, {"r"}}, e{5, {"t"}};
  EXPECT_TRUE(s.AcquireOrWait(a));
  EXPECT_TRUE(s.AcquireOrWait(c));
  EXPECT_FALSE(s.AcquireOrWait(b));  // r and s held
  EXPECT_FALSE(s.AcquireOrWait(d));  // r held
  EXPECT_TRUE(s.AcquireOrWait(e));   // t is free: runs beside them
  EXPECT_EQ(s.waiting(), 2u);
  // r freed: b still needs s, d can run (b came first but cannot).
  EXPECT_EQ(Ids(s.Release({"r"})), std::vector<int>{4});
  // s freed: b needs r too, which d now holds.
  EXPECT_TRUE(s.Release({"s"}).empty());
  EXPECT_EQ(Ids(s.Release({"r"})), std::vector<int>{2});
  EXPECT_EQ(s.waiting(), 0u);
  EXPECT_TRUE(s.Release({"r", "s"}).empty());
  EXPECT_TRUE(s.Release({"t"}).empty());
  // Everything free again.
  Item f{6, {"r", "s", "t"}};
  EXPECT_TRUE(s.AcquireOrWait(f));
}

TEST(ExclusiveScheduler, ManyWorkersNeverShareAResourceAndRunEveryItemOnce) {
  constexpr int kThreads = 4, kPerThread = 1500, kPool = 5;
  const std::array<std::string, kPool> names = {"a", "b", "c", "d", "e"};
  ExclusiveScheduler<Item> s;
  std::array<std::atomic<int>, kPool> in_use{};
  std::vector<std::atomic<int>> runs(kThreads * kPerThread);
  std::atomic<int> overlaps{0};
  auto run = [&](const Item& item) {
    for (const std::string& r : item.resources) {
      if (in_use[r[0] - 'a'].fetch_add(1) != 0) overlaps.fetch_add(1);
    }
    runs[item.id].fetch_add(1);
    std::this_thread::yield();
    for (const std::string& r : item.resources) in_use[r[0] - 'a'].fetch_sub(1);
  };
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      std::mt19937 rng(static_cast<unsigned>(t + 1));
      for (int k = 0; k < kPerThread; ++k) {
        Item item{t * kPerThread + k, {names[rng() % kPool]}};
        if (rng() % 2 == 0) {
          const std::string& second = names[rng() % kPool];
          if (second != item.resources[0]) item.resources.push_back(second);
        }
        if (!s.AcquireOrWait(item)) continue;
        std::vector<Item> mine{std::move(item)};
        while (!mine.empty()) {
          Item next = std::move(mine.back());
          mine.pop_back();
          run(next);
          for (Item& handed : s.Release(next.resources)) mine.push_back(std::move(handed));
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(overlaps.load(), 0);
  EXPECT_EQ(s.waiting(), 0u);
  for (size_t i = 0; i < runs.size(); ++i) ASSERT_EQ(runs[i].load(), 1) << "item " << i;
}

}  // namespace
}  // namespace ladder
