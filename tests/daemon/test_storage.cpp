// test_storage.cpp — the store when the disk says no, and across restarts: a sweep on a full
// file system pauses instead of killing the server, keeps every finished record, and goes on
// by itself when space returns, with records identical to an uninterrupted run's and a store
// that passes integrity_check; an output file that meets the full disk is a storage_error that
// names the path and the errno; a read-only store is a clear error at start-up and loses
// nothing; object ids never come back after the newest object is deleted.
#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "server_process.h"

namespace graspd::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json sweep_params(const std::string& object) {
  return {{"objects", {{{"object", object}, {"points_per_pose", 20}}}}, {"seed", 5}};
}

// A small tmpfs mounted for the test's lifetime (needs root: CI runs as root).
class SmallFilesystem {
 public:
  explicit SmallFilesystem(const std::string& dir) : dir_(dir) {
    fs::create_directories(dir_);
    mounted_ = run_command("mount -t tmpfs -o size=16m tmpfs '" + dir_ + "' 2>&1").first == 0;
  }
  ~SmallFilesystem() {
    if (mounted_) run_command("umount -l '" + dir_ + "' 2>&1");
  }
  SmallFilesystem(const SmallFilesystem&) = delete;
  SmallFilesystem& operator=(const SmallFilesystem&) = delete;
  [[nodiscard]] bool mounted() const { return mounted_; }

  // Writes a filler file until the file system is full; returns the bytes written.
  std::size_t fill() const {
    std::ofstream out(dir_ + "/filler", std::ios::binary);
    const std::string chunk(64 * 1024, 'x');
    std::size_t written = 0;
    while (out.write(chunk.data(), static_cast<std::streamsize>(chunk.size())) && out.flush())
      written += chunk.size();
    return written;
  }
  void free_space() const { fs::remove(dir_ + "/filler"); }
  // Remounts the file system read-only or writable again; true when mount agreed.
  [[nodiscard]] bool set_read_only(bool read_only) const {
    return run_command(std::string("mount -o remount,") + (read_only ? "ro" : "rw") + " '" + dir_ +
                       "' 2>&1")
               .first == 0;
  }

 private:
  std::string dir_;
  bool mounted_ = false;
};

TEST(Storage, AFullDiskPausesTheSweepAndSpaceReturningFinishesIt) {
  const std::string root = make_temp_dir("fulldisk");
  SmallFilesystem small(root + "/mnt");
  if (!small.mounted())
    GTEST_SKIP() << "mounting a tmpfs needs root; the full-disk case is skipped";

  const json reference = uninterrupted_sweep(root + "/reference", sweep_params);
  ASSERT_EQ(reference.size(), 80u);

  const std::string dir = root + "/mnt/data";
  ServerProcess server(dir, {"--workers", "1"});
  auto c = server.connect();
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const std::string job = c.call("sweep.start", sweep_params(can))["job"];
  ASSERT_GT(small.fill(), 0u);

  // The server notices, pauses the job and says why; it keeps answering.
  json health;
  for (int i = 0; i < 600; ++i) {
    health = c.call("server.health");
    if (health["storage"] != "ok") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_NE(health["storage"], "ok") << "the sweep never met the full disk";
  EXPECT_EQ(health["status"], "ok");
  // `graspctl health` (the container's HEALTHCHECK) reports it as unhealthy, with the reason.
  const std::string ctl_health = std::string(GRASPCTL_BINARY) + " --data-dir " + dir + " health";
  auto [rc, out] = run_command(ctl_health);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("storage: "), std::string::npos) << out;
  const json paused = c.call("job.status", {{"job", job}});
  EXPECT_EQ(paused["state"], "running");
  EXPECT_TRUE(paused.contains("paused")) << paused.dump();
  EXPECT_LT(paused["done"].get<int>(), 80);
  // A write request gets the storage error, or succeeds if a page was free; never −32603.
  try {
    c.call("object.submit", {{"type", "primitive"}, {"shape", "sphere"}, {"radius_m", 0.03}});
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::storage_error) << e.what();
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));  // paused: nothing crashes meanwhile
  ASSERT_TRUE(server.running()) << server.log();
  EXPECT_EQ(c.call("server.health")["status"], "ok");

  // Space returns: the job goes on by itself and every record equals the reference's.
  small.free_space();
  const json status = wait_for_job(c, job);
  EXPECT_EQ(status["state"], "succeeded") << status.dump();
  EXPECT_FALSE(status.contains("paused"));
  EXPECT_EQ(c.call("server.health")["storage"], "ok");
  EXPECT_EQ(run_command(ctl_health).first, 0);
  EXPECT_EQ(job_records(c, job), reference);
  EXPECT_NE(server.log().find("refuses writes"), std::string::npos);
  EXPECT_NE(server.log().find("takes writes again"), std::string::npos);
  EXPECT_EQ(server.terminate(), 0);
  EXPECT_EQ(integrity_check(dir + "/graspd.db"), "ok");
}

TEST(Storage, AnOutputFileOnAFullDiskIsAStorageErrorThatNamesThePathAndErrno) {
  const std::string root = make_temp_dir("fulloutput");
  SmallFilesystem small(root + "/mnt");
  if (!small.mounted())
    GTEST_SKIP() << "mounting a tmpfs needs root; the full-disk case is skipped";
  const std::string dir = root + "/mnt/data";
  ServerProcess server(dir, {"--workers", "1"});
  auto c = server.connect();
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const std::string cloud =
      c.call("cloud.capture", {{"object", can}, {"width", 80}, {"height", 60}})["object"];
  const json request = {{"object", cloud}, {"all_points", true}, {"output", "d.npy"}};
  ASSERT_GT(small.fill(), 0u);
  try {
    c.call("descriptor.compute", request);
    ADD_FAILURE() << "a descriptor file was written to a full disk";
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::storage_error) << e.what();
    EXPECT_EQ(e.data(), json({{"path", "d.npy"}, {"errno", ENOSPC}})) << e.data().dump();
  }
  EXPECT_FALSE(fs::exists(dir + "/d.npy"));
  small.free_space();
  EXPECT_EQ(c.call("descriptor.compute", request)["output"], "d.npy");
  EXPECT_TRUE(fs::is_regular_file(dir + "/d.npy"));
}

TEST(Storage, ARemountedReadOnlyStoreIsAClearErrorAndLosesNothing) {
  // A file system with the store open for writing cannot be remounted read-only (EBUSY), so
  // the case an operator meets is a restart on a read-only directory.
  const std::string root = make_temp_dir("readonly");
  SmallFilesystem small(root + "/mnt");
  if (!small.mounted())
    GTEST_SKIP() << "mounting a tmpfs needs root; the read-only case is skipped";
  const std::string dir = root + "/mnt/data";
  json records;
  {
    ServerProcess server(dir, {"--workers", "1"});
    auto c = server.connect();
    const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
    const std::string job = c.call("sweep.start", sweep_params(can))["job"];
    EXPECT_EQ(wait_for_job(c, job)["state"], "succeeded");
    records = job_records(c, job);
    EXPECT_EQ(server.terminate(), 0);
  }
  ASSERT_TRUE(small.set_read_only(true));
  // Neither the existing store nor a new directory can be served: the server says which and
  // exits on its own.
  for (const std::string& data : {dir, root + "/mnt/new"}) {
    const auto [code, out] = run_command("timeout 20 " + std::string(GRASPD_BINARY) +
                                         " serve --data-dir '" + data + "' --port 0 2>&1");
    EXPECT_NE(code, 0) << out;
    EXPECT_NE(code, 124) << "the server ran until timeout stopped it: " << out;
    EXPECT_NE(out.find(data), std::string::npos) << out;
  }
  ASSERT_TRUE(small.set_read_only(false));
  EXPECT_EQ(integrity_check(dir + "/graspd.db"), "ok");
  ServerProcess restarted(dir);
  auto c = restarted.connect();
  EXPECT_EQ(job_records(c, "job-1"), records);
}

TEST(Storage, ObjectIdsNeverRepeatAfterARestart) {
  const std::string dir = make_temp_dir("ids");
  const json sphere = {{"type", "primitive"}, {"shape", "sphere"}, {"radius_m", 0.03}};
  {
    ServerProcess server(dir);
    auto c = server.connect();
    EXPECT_EQ(c.call("object.submit", sphere)["id"], "obj-1");
    EXPECT_EQ(c.call("object.submit", sphere)["id"], "obj-2");
    c.call("object.delete", {{"object", "obj-2"}});
  }
  ServerProcess restarted(dir);
  auto c = restarted.connect();
  EXPECT_EQ(c.call("object.submit", sphere)["id"], "obj-3");  // not obj-2 again
}

}  // namespace
}  // namespace graspd::testing
