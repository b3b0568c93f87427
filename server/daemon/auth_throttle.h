// auth_throttle.h — how fast anyone may guess the access token: at most 5 wrong tokens per
// peer address and 50 from all peers together in any 60 s, across reconnects (the per-
// connection limit alone allowed ~14,600 guesses/s by reconnecting). While a peer (or
// everyone) is over the limit, session.auth is refused without looking at the token.
//
// Thread safety: every method may be called from any thread.
#pragma once

#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <string>

namespace graspd::server {

class AuthThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kPerPeer = 5;
  static constexpr std::size_t kGlobal = 50;
  static constexpr std::chrono::seconds kWindow{60};

  // Seconds until `peer` may try again (0: now).
  double wait_s(const std::string& peer, Clock::time_point now = Clock::now());
  void record_failure(const std::string& peer, Clock::time_point now = Clock::now());

 private:
  void forget_old(Clock::time_point now);  // mutex_ held

  std::mutex mutex_;
  std::map<std::string, std::deque<Clock::time_point>> by_peer_;
  std::deque<Clock::time_point> all_;
};

}  // namespace graspd::server
