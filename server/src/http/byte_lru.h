// A byte-bounded LRU map of shared, immutable strings (gzip copies of files,
// rendered thumbnails). Thread-safe; a value larger than the budget is not kept.
#pragma once
#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace merian::server {

class ByteLru {
 public:
  explicit ByteLru(size_t budget) : budget_(budget) {}

  std::shared_ptr<const std::string> get(const std::string& key) {
    std::lock_guard lock(mutex_);
    auto it = map_.find(key);
    if (it == map_.end()) return nullptr;
    order_.splice(order_.begin(), order_, it->second.pos);
    return it->second.value;
  }

  void put(const std::string& key, std::shared_ptr<const std::string> value) {
    std::lock_guard lock(mutex_);
    if (map_.count(key) || value->size() > budget_) return;
    order_.push_front(key);
    bytes_ += value->size();
    map_[key] = Entry{std::move(value), order_.begin()};
    while (bytes_ > budget_ && !order_.empty()) {
      auto victim = map_.find(order_.back());
      bytes_ -= victim->second.value->size();
      map_.erase(victim);
      order_.pop_back();
    }
  }

  size_t bytes() const {
    std::lock_guard lock(mutex_);
    return bytes_;
  }

 private:
  struct Entry {
    std::shared_ptr<const std::string> value;
    std::list<std::string>::iterator pos;
  };
  mutable std::mutex mutex_;
  std::unordered_map<std::string, Entry> map_;
  std::list<std::string> order_;  // front = most recent
  size_t bytes_ = 0;
  size_t budget_;
};

}  // namespace merian::server
