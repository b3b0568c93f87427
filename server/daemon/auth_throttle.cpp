// auth_throttle.cpp — see auth_throttle.h.
#include "server/daemon/auth_throttle.h"

#include <algorithm>

namespace graspd::server {

void AuthThrottle::forget_old(Clock::time_point now) {
  const auto old = [&](Clock::time_point t) { return now - t >= kWindow; };
  while (!all_.empty() && old(all_.front())) all_.pop_front();
  for (auto it = by_peer_.begin(); it != by_peer_.end();) {
    while (!it->second.empty() && old(it->second.front())) it->second.pop_front();
    it = it->second.empty() ? by_peer_.erase(it) : std::next(it);
  }
}

double AuthThrottle::wait_s(const std::string& peer, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  forget_old(now);
  Clock::time_point until = now;
  if (all_.size() >= kGlobal) until = std::max(until, all_[all_.size() - kGlobal] + kWindow);
  const auto it = by_peer_.find(peer);
  if (it != by_peer_.end() && it->second.size() >= kPerPeer)
    until = std::max(until, it->second[it->second.size() - kPerPeer] + kWindow);
  return std::chrono::duration<double>(until - now).count();
}

void AuthThrottle::record_failure(const std::string& peer, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  all_.push_back(now);
  by_peer_[peer].push_back(now);
  forget_old(now);
}

}  // namespace graspd::server
