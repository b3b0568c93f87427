// test_hostile_files.cpp — what a client's files and long lines may cost the server: a URDF
// whose collision mesh is a 1 GB sparse file is read in a bounded child process, not in the
// server; a visual mesh outside the data directory is refused with the same words whether or
// not it exists; a refused descriptor output leaves no half of itself behind; error messages
// carry a client's NUL bytes and huge numbers as given; and 60 MB request lines are parsed off
// the network thread, so that every other client keeps being answered.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "../common/file_text.h"
#include "server_process.h"

namespace graspd::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The tee's URDF with its collision and visual mesh file names replaced.
std::string tee_urdf(const std::string& collision, const std::string& visual) {
  std::ifstream in(std::string(GRASPD_SOURCE_DIR) + "/data/objects/urdf_tee/tee.urdf");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto swap = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  swap("tee_collision.obj", collision);
  swap("tee_visual.obj", visual);
  return text;
}

// The error (code and message) of a call; code 0 when it succeeded.
std::pair<int, std::string> error_of(client::RpcClient& c, const std::string& method,
                                     const json& params) {
  try {
    c.call(method, params);
  } catch (const proto::RpcError& e) {
    return {static_cast<int>(e.code()), e.message()};
  }
  return {0, ""};
}

TEST(HostileFiles, AHugeUrdfMeshIsReadInABoundedChildNotInTheServer) {
  const std::string dir = make_temp_dir("huge_urdf");
  const fs::path tee = fs::path(dir) / "tee";
  fs::create_directories(tee);
  fs::copy(std::string(GRASPD_SOURCE_DIR) + "/data/objects/urdf_tee/tee_visual.obj", tee);
  std::ofstream(tee / "tee.urdf") << tee_urdf("huge.obj", "tee_visual.obj");
  // 1 GB that takes no disk: one line of a billion NUL bytes.
  std::ofstream(tee / "huge.obj").close();
  fs::resize_file(tee / "huge.obj", std::uintmax_t{1} << 30);

  ServerProcess server(dir, {"--workers", "1"});
  auto c = server.connect(300.0);
  const auto [code, message] =
      error_of(c, "object.submit", {{"type", "model"}, {"source", "tee/tee.urdf"}});
  EXPECT_EQ(code, -32602) << message;
  EXPECT_NE(message.find("huge.obj"), std::string::npos) << message;
  const long peak_kb = proc_status_kb(server.pid(), "VmHWM");
  std::printf("server peak RSS after the 1 GB mesh: %ld MB\n", peak_kb >> 10);
  EXPECT_LT(peak_kb, 400L << 10) << "the mesh was read in the server process";
  EXPECT_EQ(c.call("server.health")["status"], "ok");
  // The real tee still loads, its parts through the same child.
  std::ofstream(tee / "tee.urdf", std::ios::trunc)
      << tee_urdf("tee_collision.obj", "tee_visual.obj");
  fs::copy(std::string(GRASPD_SOURCE_DIR) + "/data/objects/urdf_tee/tee_collision.obj", tee);
  EXPECT_EQ(c.call("object.submit", {{"type", "model"}, {"source", "tee/tee.urdf"}})["hulls"], 2);
}

TEST(HostileFiles, AMeshOutsideTheDataDirectoryIsRefusedAlikeWhetherItExistsOrNot) {
  const std::string dir = make_temp_dir("outside_mesh");
  const std::string outside = make_temp_dir("outside_mesh_target");
  fs::copy(std::string(GRASPD_SOURCE_DIR) + "/data/objects/urdf_tee/tee_visual.obj", outside);
  const fs::path tee = fs::path(dir) / "tee";
  fs::create_directories(tee);
  fs::copy(std::string(GRASPD_SOURCE_DIR) + "/data/objects/urdf_tee/tee_collision.obj", tee);
  fs::create_symlink(fs::path(outside) / "tee_visual.obj", tee / "linked_visual.obj");
  const std::vector<std::pair<std::string, std::string>> urdfs = {
      {"exists.urdf", outside + "/tee_visual.obj"},
      {"missing.urdf", outside + "/no_such_file.obj"},
      {"climbs.urdf", "../../" + fs::path(outside).filename().string() + "/tee_visual.obj"},
      {"linked.urdf", "linked_visual.obj"}};
  for (const auto& [name, visual] : urdfs)
    std::ofstream(tee / name) << tee_urdf("tee_collision.obj", visual);

  ServerProcess server(dir, {"--workers", "1"});
  auto c = server.connect(60.0);
  const json before = c.call("object.list");
  for (const auto& [name, visual] : urdfs) {
    const auto [code, message] =
        error_of(c, "object.submit", {{"type", "model"}, {"source", "tee/" + name}});
    EXPECT_EQ(code, -32005) << name << ": " << message;
    EXPECT_NE(message.find("names a mesh outside the data directory"), std::string::npos)
        << name << ": " << message;
    EXPECT_EQ(message.find("no such"), std::string::npos) << name << ": " << message;
  }
  EXPECT_EQ(c.call("object.list"), before);
}

TEST(HostileFiles, ARefusedOutputLeavesNothingAndMessagesKeepWhatTheClientSent) {
  const std::string dir = make_temp_dir("refused_output");
  ServerProcess server(dir, {"--workers", "1"});
  auto c = server.connect(60.0);
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const std::string cloud =
      c.call("cloud.capture", {{"object", can}, {"width", 80}, {"height", 60}})["object"];
  // The sidecar's name is taken by a folder: neither file appears (s.npy was written first).
  fs::create_directories(fs::path(dir) / "s.npy.json");
  const auto [code, message] =
      error_of(c, "descriptor.compute", {{"object", cloud}, {"points", {0}}, {"output", "s.npy"}});
  EXPECT_EQ(code, -32005) << message;
  EXPECT_FALSE(fs::exists(fs::path(dir) / "s.npy"));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".part"), std::string::npos) << entry.path();

  // A NUL inside a name, and 2^64 - 1 as an index, come back as they were sent.
  const std::string with_nul("job-\0x", 6);
  const auto [nul_code, nul_message] = error_of(c, "job.status", {{"job", with_nul}});
  EXPECT_EQ(nul_code, -32002);
  EXPECT_NE(nul_message.find(with_nul + "'"), std::string::npos) << nul_message;
  const auto [big_code, big_message] =
      error_of(c, "descriptor.compute",
               {{"object", cloud}, {"points", {std::numeric_limits<std::uint64_t>::max()}}});
  EXPECT_EQ(big_code, -32602);
  EXPECT_NE(big_message.find("18446744073709551615"), std::string::npos) << big_message;
}

TEST(HostileFiles, LinksAtTheServersOwnNamesAreRefusedAndInItsCacheNeverFollowed) {
  const std::string outside = make_temp_dir("plant_target");
  const fs::path victim = fs::path(outside) / "victim";
  std::ofstream(victim) << "precious";
  // A link at any name the server keeps in its data directory: it refuses to start, naming it.
  for (const char* name : {"graspd.db", "graspd.db-wal", "graspd.db-shm", "graspd.lock",
                           "server.json", "graspd.sock", "cache", "reports"}) {
    const std::string dir = make_temp_dir(std::string("plant_") + name);
    fs::create_symlink(
        std::string(name) == std::string("cache") || std::string(name) == std::string("reports")
            ? fs::path(outside)
            : victim,
        fs::path(dir) / name);
    try {
      ServerProcess server(dir, {"--workers", "1"});
      ADD_FAILURE() << "started with a link at " << name;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(name) + " is a symlink"), std::string::npos)
          << e.what();
    }
    EXPECT_EQ(std::distance(fs::directory_iterator(outside), fs::directory_iterator()), 1) << name;
  }
  // A cached decomposition swapped for a link: neither read nor written through.
  const std::string dir = make_temp_dir("plant_cache");
  {
    ServerProcess server(dir, {"--workers", "1"});
    auto c = server.connect(60.0);
    c.call("object.submit", {{"type", "model"}, {"source", "drill"}});
  }
  std::vector<fs::path> cached;
  for (const auto& entry : fs::directory_iterator(fs::path(dir) / "cache"))
    cached.push_back(entry.path());
  ASSERT_FALSE(cached.empty());
  for (const fs::path& file : cached) {
    fs::remove(file);
    fs::create_symlink(victim, file);
  }
  ServerProcess server(dir, {"--workers", "1"});
  auto c = server.connect(60.0);
  EXPECT_GT(c.call("object.submit", {{"type", "model"}, {"source", "drill"}})["hulls"], 1);
  EXPECT_EQ(test::file_text(victim), "precious");
  for (const fs::path& file : cached) EXPECT_TRUE(fs::is_symlink(file)) << file;
  for (const auto& entry : fs::directory_iterator(fs::path(dir) / "cache"))
    EXPECT_EQ(entry.path().filename().string().find(".part"), std::string::npos) << entry.path();
}

TEST(HostileFiles, LongLinesAreParsedOffTheNetworkThread) {
  ServerProcess server(make_temp_dir("long_lines"), {"--workers", "2"});
  // 60 MB of numbers in one request (under the 64 MiB line limit), refused once parsed: the
  // whole cost is the parse.
  std::string line = R"({"jsonrpc":"2.0","id":1,"method":"server.info","params":{"x":[)";
  line.reserve(60u << 20);
  while (line.size() < (60u << 20) - 64) line += "12345678,";
  line += "0]}}";

  std::atomic<bool> sending{true};
  std::vector<double> latencies_ms;
  std::thread reader([&] {
    auto health = server.connect(60.0);
    while (sending) {
      const auto start = std::chrono::steady_clock::now();
      EXPECT_EQ(health.call("server.health")["status"], "ok");
      latencies_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  for (int round = 0; round < 3; ++round) {
    auto sender = server.connect(120.0);
    sender.send_line(line);
    const json answer = json::parse(sender.read_line());
    EXPECT_EQ(answer["error"]["code"], -32602) << answer.dump().substr(0, 300);
  }
  sending = false;
  reader.join();
  ASSERT_GT(latencies_ms.size(), 10u);
  std::sort(latencies_ms.begin(), latencies_ms.end());
  const double p50 = latencies_ms[latencies_ms.size() / 2];
  const double p99 = latencies_ms[latencies_ms.size() * 99 / 100];
  const double worst = latencies_ms.back();
  std::printf(
      "server.health during three 60 MB lines: %zu calls, p50 %.2f ms, p99 %.2f ms, "
      "max %.1f ms; server peak RSS %ld MB\n",
      latencies_ms.size(), p50, p99, worst, proc_status_kb(server.pid(), "VmHWM") >> 10);
  // Parsed on the network thread, each line stalled everyone for seconds.
  EXPECT_LT(worst, 2000.0 * test_time_scale());
}

}  // namespace
}  // namespace graspd::testing
