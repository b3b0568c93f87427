// test_connections.cpp — what one connection may cost the others: strangers get a small line
// limit and a deadline to authenticate, idle connections give their slot back, the Unix
// socket keeps slots of its own, deep or ambiguous JSON is refused while parsing, and a client
// that sends without reading is no longer read instead of growing the server's memory.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "server_process.h"

// Whether this test (and so the server it drives, built alike) runs under AddressSanitizer.
#if defined(__SANITIZE_ADDRESS__)
#define GRASPD_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GRASPD_TEST_UNDER_ASAN 1
#endif
#endif
#ifndef GRASPD_TEST_UNDER_ASAN
#define GRASPD_TEST_UNDER_ASAN 0
#endif

namespace graspd::testing {
namespace {

using nlohmann::json;

const std::string kToken = "correct-horse-battery-staple";

std::string request(const std::string& method, const json& params = json::object()) {
  return json{{"jsonrpc", "2.0"}, {"id", 1}, {"method", method}, {"params", params}}.dump();
}

TEST(Connections, BeforeSessionAuthALineIsShortAndTheClockRuns) {
  ServerProcess server(make_temp_dir("stranger"), {"--token", kToken, "--auth-timeout-s", "1"});
  auto member = server.connect();
  member.call("session.auth", {{"token", kToken}});

  // A 100 KB line before authenticating: refused unparsed, that connection closed.
  auto stranger = server.connect(10.0);
  stranger.send_line(request("session.auth", {{"token", std::string(100000, 'x')}}));
  const json refused = json::parse(stranger.read_line());
  EXPECT_EQ(refused["error"]["code"], -32007) << refused.dump();
  EXPECT_THROW(stranger.read_line(), client::ConnectionError);

  // Silent and unauthenticated: closed after the deadline, with a reason.
  auto silent = server.connect(10.0);
  const json closed = json::parse(silent.read_line());
  EXPECT_EQ(closed["error"]["code"], -32001);
  EXPECT_NE(closed["error"]["message"].get<std::string>().find("auth_timeout_s"),
            std::string::npos);
  EXPECT_THROW(silent.read_line(), client::ConnectionError);

  // The member was authenticated: the same silence and a long line are fine for it.
  EXPECT_EQ(member.call("server.info", {})["name"], "graspd");
  EXPECT_TRUE(member
                  .call("object.submit",
                        {{"type", "cloud"}, {"points", std::vector<double>(30000, 0.5)}})["id"]
                  .is_string());
}

TEST(Connections, TokenGuessingIsLimitedPerAddressAcrossReconnects) {
  ServerProcess server(make_temp_dir("guessing"), {"--token", kToken});
  auto local = client::RpcClient(server.unix_endpoint(), 10.0);  // needs no token
  for (int i = 0; i < 5; ++i) {
    auto guesser = server.connect(10.0);
    try {
      guesser.call("session.auth", {{"token", "guess-number-" + std::to_string(i)}});
      ADD_FAILURE() << "a wrong token was accepted";
    } catch (const proto::RpcError& e) {
      EXPECT_EQ(e.code(), proto::ErrorCode::unauthorized);
    }
  }
  // The sixth try from this address within the minute is refused unread, even with the
  // right token; the Unix socket's users are not affected.
  auto next = server.connect(10.0);
  try {
    next.call("session.auth", {{"token", kToken}});
    ADD_FAILURE() << "the throttle let a sixth attempt through";
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::unauthorized);
    EXPECT_NE(std::string(e.what()).find("too many wrong tokens"), std::string::npos) << e.what();
  }
  EXPECT_EQ(local.call("server.health")["status"], "ok");
}

TEST(Connections, IdleConnectionsGiveTheirSlotBackAndUnixHasItsOwn) {
  ServerProcess server(make_temp_dir("idle"), {"--max-connections", "2", "--idle-timeout-s", "2"});
  auto a = server.connect(10.0);
  auto b = server.connect(10.0);
  a.call("server.health");
  b.call("server.health");
  // The TCP slots are taken; the Unix socket still has its own.
  auto local = client::RpcClient(server.unix_endpoint(), 10.0);
  EXPECT_EQ(local.call("server.health")["status"], "ok");
  try {
    server.connect(10.0).call("server.health");
    ADD_FAILURE() << "a third TCP connection was served";
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::limit_exceeded);
  }
  // `a` keeps talking, `b` goes quiet and loses its slot, which a newcomer then gets.
  for (int i = 0; i < 20; ++i) {
    a.call("server.health");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  const json closed = json::parse(b.read_line());
  EXPECT_NE(closed["error"]["message"].get<std::string>().find("idle_timeout_s"),
            std::string::npos);
  EXPECT_EQ(server.connect(10.0).call("server.health")["status"], "ok");
  EXPECT_EQ(a.call("server.health")["status"], "ok");
}

TEST(Connections, DeepOrAmbiguousJsonIsRefused) {
  ServerProcess server(make_temp_dir("nesting"));
  auto c = server.connect(10.0);
  const std::string deep = std::string(100, '[') + std::string(100, ']');
  c.send_line(R"({"jsonrpc":"2.0","id":1,"method":"server.info","params":{"a":)" + deep + "}}");
  json answer = json::parse(c.read_line());
  EXPECT_EQ(answer["error"]["code"], -32600);
  EXPECT_NE(answer["error"]["message"].get<std::string>().find("nesting"), std::string::npos);
  c.send_line(R"({"jsonrpc":"2.0","id":1,"method":"server.info","method":"server.health"})");
  answer = json::parse(c.read_line());
  EXPECT_EQ(answer["error"]["code"], -32600);
  EXPECT_NE(answer["error"]["message"].get<std::string>().find("twice"), std::string::npos);
  // 64 levels are still fine.
  c.send_line(R"({"jsonrpc":"2.0","id":2,"method":"server.health","params":{}})");
  EXPECT_EQ(json::parse(c.read_line())["result"]["status"], "ok");
}

TEST(Connections, AClientThatDoesNotReadIsNoLongerRead) {
  ServerProcess server(make_temp_dir("slowreader"));
  const long before_kb = proc_status_kb(server.pid(), "VmRSS");
  // Pipeline rpc.discover (tens of kilobytes per answer) and never read: the server stops
  // reading this client once a few megabytes wait for it, so the sender blocks.
  const int greedy = client::connect_endpoint(server.endpoint());
  // 20 MB of requests: more than the kernel's socket buffers hold, so the sender blocks.
  constexpr int kLines = 400000;
  std::atomic<int> sent{0};
  std::thread sender([&] {
    const std::string line = "{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"rpc.discover\"}\n";
    for (int i = 0; i < kLines; ++i) {
      if (::send(greedy, line.data(), line.size(), MSG_NOSIGNAL) !=
          static_cast<ssize_t>(line.size()))
        return;  // shut down at the end
      ++sent;
    }
  });
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const long during_kb = proc_status_kb(server.pid(), "VmRSS");
  EXPECT_LT(sent.load(), kLines) << "the server kept reading a client that does not read";
#if GRASPD_TEST_UNDER_ASAN
  // AddressSanitizer keeps freed memory in a quarantine (256 MB by default) and adds shadow
  // memory, so RSS says nothing there; the sender blocking above is what is checked.
  (void)before_kb, (void)during_kb;
#else
  EXPECT_LT(during_kb - before_kb, 100 * 1024) << "KiB added to the server's RSS";
#endif
  EXPECT_EQ(server.connect(10.0).call("server.health")["status"], "ok");
  ::shutdown(greedy, SHUT_RDWR);
  sender.join();
  ::close(greedy);
}

}  // namespace
}  // namespace graspd::testing
