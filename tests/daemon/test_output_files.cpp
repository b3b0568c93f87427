// test_output_files.cpp — descriptor.compute's `output` file against a hostile client: names
// that reach the server's own files, symlinks planted at the temporary or final name or in a
// folder, over-long names. The store survives, nothing outside the data directory changes, and
// no temporary file is left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../common/file_text.h"
#include "server_process.h"

namespace graspd::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> part_files(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().extension() == ".part") found.push_back(entry.path().string());
  return found;
}

class OutputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = make_temp_dir("outputs");
    outside = make_temp_dir("outside");
    server = std::make_unique<ServerProcess>(dir, std::vector<std::string>{"--workers", "1"});
    auto c = server->connect();
    const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
    cloud = c.call("cloud.capture", {{"object", can}, {"width", 80}, {"height", 60}})["object"];
  }

  // The error code of descriptor.compute with this output name (0 when it succeeded).
  int write(const std::string& output) {
    auto c = server->connect();
    c.send_line(json{{"jsonrpc", "2.0"},
                     {"id", 1},
                     {"method", "descriptor.compute"},
                     {"params", {{"object", cloud}, {"points", {0, 1}}, {"output", output}}}}
                    .dump());
    const json response = json::parse(c.read_line());
    return response.contains("error") ? response["error"]["code"].get<int>() : 0;
  }

  std::string dir, outside, cloud;
  std::unique_ptr<ServerProcess> server;
};

TEST_F(OutputFiles, TheServersOwnFilesAreNeverWritten) {
  const std::string endpoints = test::file_text(fs::path(dir) / "server.json");
  // The NUL makes a name whose extension looks right but that opens graspd.db.
  EXPECT_EQ(write(std::string("graspd.db\0.json", 15)), -32005);
  EXPECT_EQ(write("server.json"), -32005);
  EXPECT_EQ(write("graspd.db"), -32005);
  EXPECT_EQ(write("graspd.db-wal.json"), -32005);
  EXPECT_EQ(write("graspd.lock.npy"), -32005);
  EXPECT_EQ(write("cache/x.npy"), -32005);
  EXPECT_EQ(test::file_text(fs::path(dir) / "server.json"), endpoints);

  // The store still works, and still opens after a restart.
  {
    auto c = server->connect();
    c.call("object.submit", {{"type", "primitive"}, {"shape", "sphere"}, {"radius_m", 0.05}});
  }
  EXPECT_EQ(server->terminate(), 0);
  server = std::make_unique<ServerProcess>(dir, std::vector<std::string>{"--workers", "1"});
  auto c = server->connect();
  EXPECT_EQ(c.call("object.list")["objects"].size(), 3u);
  EXPECT_EQ(part_files(dir), std::vector<std::string>{});
}

TEST_F(OutputFiles, PlantedSymlinksAreReplacedOrRefusedNeverFollowed) {
  const fs::path victim = fs::path(outside) / "victim.txt";
  std::ofstream(victim) << "precious";
  // At the temporary name the old code used: it followed it and wrote the victim.
  fs::create_symlink(victim, fs::path(dir) / "out.npy.part");
  fs::create_symlink(victim, fs::path(dir) / ".out.npy.part");
  EXPECT_EQ(write("out.npy"), 0);
  EXPECT_FALSE(fs::is_symlink(fs::path(dir) / "out.npy"));
  EXPECT_TRUE(fs::is_regular_file(fs::path(dir) / "out.npy"));
  EXPECT_GT(fs::file_size(fs::path(dir) / "out.npy"), 128u);

  // At the final name: refused, and the link is left as it was.
  fs::create_symlink(victim, fs::path(dir) / "link.npy");
  EXPECT_EQ(write("link.npy"), -32005);
  EXPECT_TRUE(fs::is_symlink(fs::path(dir) / "link.npy"));

  // In a folder, even one that resolves inside the data directory.
  fs::create_directory(fs::path(dir) / "results");
  fs::create_directory_symlink(outside, fs::path(dir) / "away");
  fs::create_directory_symlink(fs::path(dir) / "results", fs::path(dir) / "alias");
  EXPECT_EQ(write("away/x.npy"), -32005);
  EXPECT_EQ(write("alias/x.npy"), -32005);
  EXPECT_EQ(write("results/x.npy"), 0);
  EXPECT_TRUE(fs::is_regular_file(fs::path(dir) / "results" / "x.npy"));

  EXPECT_EQ(test::file_text(victim), "precious");
  EXPECT_FALSE(fs::exists(fs::path(outside) / "x.npy"));
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".part" && !entry.is_symlink())
      left.push_back(entry.path().string());
  EXPECT_EQ(left, std::vector<std::string>{});
}

TEST_F(OutputFiles, ARefusedNameIsNamedInTheErrorsData) {
  auto c = server->connect();
  try {
    c.call("descriptor.compute", {{"object", cloud}, {"points", {0}}, {"output", "graspd.db"}});
    ADD_FAILURE() << "the store's own file was accepted as an output";
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::path_forbidden) << e.what();
    EXPECT_EQ(e.data(), json({{"path", "graspd.db"}})) << e.data().dump();
  }
}

TEST_F(OutputFiles, MalformedNamesAreRefusedWithoutAnInternalError) {
  EXPECT_EQ(write(std::string(300, 'a') + ".npy"), -32005);
  EXPECT_EQ(write("results//x.npy"), -32005);
  EXPECT_EQ(write("./x.npy"), -32005);
  EXPECT_EQ(write("x.npy/"), -32005);
  EXPECT_EQ(write(std::string(2000, 'b')), -32005);
  fs::create_directory(fs::path(dir) / "folder.npy");
  EXPECT_EQ(write("folder.npy"), -32005);
  EXPECT_EQ(part_files(dir), std::vector<std::string>{});
  EXPECT_TRUE(server->running());
}

}  // namespace
}  // namespace graspd::testing
