// test_resume.cpp — persistence: kill -9 in the middle of a sweep, restart, and the job
// finishes with records identical to an uninterrupted run's, also after five kills in a row
// (the store passing integrity_check after each); objects and finished jobs survive restarts;
// SIGTERM stops cleanly; 64 concurrent clients see no errors and no request starves.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <thread>

#include "server_process.h"

namespace graspd::testing {
namespace {

using nlohmann::json;

json sweep_params(const std::string& object) {
  return {
      {"objects",
       {{{"object", object}, {"poses", {{0, 0, 0}, {1.5707963, 0, 0}}}, {"points_per_pose", 10}}}},
      {"seed", 3}};
}

// The sweep of sweep_params as job-1 on a one-worker server in `dir`, killed with SIGKILL once
// at least `records` attempts are stored (or after about 40 s): the attempts done at the kill.
std::size_t sweep_killed_after(const std::string& dir, std::size_t records) {
  ServerProcess server(dir, {"--workers", "1"});
  auto c = server.connect();
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  EXPECT_EQ(c.call("sweep.start", sweep_params(can))["job"], "job-1");
  std::size_t done = 0;
  for (int i = 0; i < 20000 && done < records; ++i) {
    done = c.call("job.status", {{"job", "job-1"}})["done"];
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  server.kill_hard();
  return done;
}

TEST(Resume, KillNineMidSweepThenRestartGivesIdenticalRecords) {
  // The reference: uninterrupted, two workers.
  const json reference = uninterrupted_sweep(make_temp_dir("reference"), sweep_params);
  ASSERT_EQ(reference.size(), 80u);

  // The same sweep on one worker, killed part-way.
  const std::string dir = make_temp_dir("crash");
  const std::size_t done_at_kill = sweep_killed_after(dir, 8);
  ASSERT_GE(done_at_kill, 8u);
  ASSERT_LT(done_at_kill, 80u) << "the sweep finished before the kill: the test proves nothing";

  ServerProcess restarted(dir, {"--workers", "2"});
  auto c = restarted.connect();
  // The object came back under its id, the job resumed where it stopped.
  EXPECT_EQ(c.call("object.get", {{"object", "obj-1"}})["name"], "coke_can");
  const json status = wait_for_job(c, "job-1");
  EXPECT_EQ(status["state"], "succeeded");
  EXPECT_EQ(status["done"], 80);
  EXPECT_EQ(job_records(c, "job-1"), reference);
  std::smatch m;
  const std::string log = restarted.log();
  ASSERT_TRUE(std::regex_search(
      log, m, std::regex("resuming job-1 \\(running, ([0-9]+) tasks already recorded")))
      << log;
  EXPECT_GE(std::stoul(m[1]), done_at_kill);  // finished attempts were kept, not redone
}

// A server restarted as another build (here: its stored records say 50 solver iterations,
// this build plans 20, as records of the defaults before 2026-12-24 would) does not finish
// the job with records of two physics: the job fails, naming the difference, and keeps them.
TEST(Resume, StoredRecordsOfAnotherBuildFailTheJobAndAreKept) {
  const std::string dir = make_temp_dir("other_build");
  ASSERT_GE(sweep_killed_after(dir, 4), 4u);
  const int changed = execute_sql(dir + "/graspd.db",
                                  "UPDATE attempts SET record = json_set(record, "
                                  "'$.physics.solver_iterations', 50) WHERE job_id = 'job-1'");
  ASSERT_GE(changed, 4);
  ASSERT_LT(changed, 80) << "the sweep finished before the kill: the test proves nothing";

  ServerProcess restarted(dir, {"--workers", "2"});
  auto c = restarted.connect();
  const json status = wait_for_job(c, "job-1");
  EXPECT_EQ(status["state"], "failed");
  const std::string error = status["error"];
  EXPECT_NE(error.find("cannot resume after restart: stored record 0 is not this graspd's plan: "
                       "physics solver_iterations is 50 (the plan's 20)"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("\"physics\": {\"solver_iterations\":50} in the request plans as they "
                       "were run"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("submit it again, without its client_key or with a new one"),
            std::string::npos)
      << error;
  // Nothing was run with this build's physics, and nothing stored was dropped.
  EXPECT_EQ(status["done"], changed);
  const json records = job_records(c, "job-1");
  ASSERT_EQ(records.size(), static_cast<std::size_t>(changed));
  for (const json& record : records) EXPECT_EQ(record["physics"]["solver_iterations"], 50);
  EXPECT_NE(restarted.log().find("job-1 failed after"), std::string::npos) << restarted.log();
}

TEST(Resume, FiveKillsInARowLoseNoFinishedAttempt) {
  const json reference = uninterrupted_sweep(make_temp_dir("reference_five"), sweep_params);
  const std::string dir = make_temp_dir("five_kills");
  std::size_t recorded = 0;
  for (int kill = 1; kill <= 5; ++kill) {
    ServerProcess server(dir, {"--workers", "1"});
    auto c = server.connect();
    if (kill == 1) {
      const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
      ASSERT_EQ(c.call("sweep.start", sweep_params(can))["job"], "job-1");
    }
    // Every attempt finished before a kill is still there after the restart, then a few more.
    std::size_t done = c.call("job.status", {{"job", "job-1"}})["done"];
    ASSERT_GE(done, recorded) << "finished attempts lost by kill " << kill - 1;
    for (int i = 0; i < 20000 && done < recorded + 4; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      done = c.call("job.status", {{"job", "job-1"}})["done"];
    }
    recorded = done;
    server.kill_hard();
    EXPECT_EQ(integrity_check(dir + "/graspd.db"), "ok") << "after kill " << kill;
  }
  ASSERT_LT(recorded, 80u) << "the sweep finished before the fifth kill: the test proves less";
  ServerProcess restarted(dir, {"--workers", "2"});
  auto c = restarted.connect();
  EXPECT_EQ(wait_for_job(c, "job-1")["state"], "succeeded");
  EXPECT_EQ(job_records(c, "job-1"), reference);
  EXPECT_EQ(integrity_check(dir + "/graspd.db"), "ok");
}

TEST(Resume, SigtermStopsCleanlyAndEverythingSurvives) {
  const std::string dir = make_temp_dir("sigterm");
  json before;
  {
    ServerProcess server(dir);
    auto c = server.connect();
    const std::string box =
        c.call("object.submit",
               {{"type", "primitive"}, {"shape", "box"}, {"size_m", {0.05, 0.05, 0.1}}})["id"];
    const std::string job =
        c.call("sweep.start", {{"objects", {{{"object", box}, {"points_per_pose", 2}}}}})["job"];
    wait_for_job(c, job);
    before = job_records(c, job);
    EXPECT_EQ(server.terminate(), 0);
    EXPECT_NE(server.log().find("stopped cleanly"), std::string::npos);
  }
  ServerProcess again(dir);
  auto c = again.connect();
  EXPECT_EQ(c.call("object.list")["objects"].size(), 1u);
  EXPECT_EQ(c.call("job.status", {{"job", "job-1"}})["state"], "succeeded");
  EXPECT_EQ(job_records(c, "job-1"), before);
  // New ids continue after the old ones.
  EXPECT_EQ(c.call("object.submit",
                   {{"type", "primitive"}, {"shape", "sphere"}, {"radius_m", 0.03}})["id"],
            "obj-2");
}

TEST(Resume, ACancelDuringPlanningStopsItAndIsKeptAcrossARestart) {
  const std::string dir = make_temp_dir("cancel-planning");
  {
    ServerProcess server(dir, {"--workers", "1"});
    auto c = server.connect();
    const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
    // 64 poses: many seconds of planning on one worker.
    const std::string job =
        c.call("sweep.start", {{"objects",
                                {{{"object", can},
                                  {"poses", std::vector<json>(64, {0.3, 0.2, 0.1})},
                                  {"points_per_pose", 3}}}}})["job"];
    for (int i = 0; i < 500 && c.call("job.status", {{"job", job}})["state"] != "running"; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const json cancelled = c.call("job.cancel", {{"job", job}});
    EXPECT_EQ(cancelled["state"], "cancelled");  // at once, not after planning
    EXPECT_TRUE(cancelled["total"].is_null()) << "planning had finished: the test proves nothing";
    // The worker is free again soon: planning stopped at its next pose.
    const std::string small =
        c.call("sweep.start", {{"objects", {{{"object", can}, {"points_per_pose", 1}}}}})["job"];
    EXPECT_EQ(wait_for_job(c, small)["state"], "succeeded");
    server.kill_hard();  // no clean shutdown: the cancel must already be on disk
  }
  ServerProcess restarted(dir, {"--workers", "1"});
  auto c = restarted.connect();
  const json status = c.call("job.status", {{"job", "job-1"}});
  EXPECT_EQ(status["state"], "cancelled");
  EXPECT_EQ(status["done"], 0);
  EXPECT_EQ(restarted.log().find("resuming job-1"), std::string::npos) << restarted.log();
}

TEST(Resume, AfterSigtermOpenConnectionsHearStoppingWhileRunningWorkFinishes) {
  ServerProcess server(make_temp_dir("draining"), {"--workers", "1"});
  auto worker_client = server.connect(120.0);
  auto watcher = server.connect(30.0);
  // A dense 1 mm grid and a wide radius: a descriptor request that runs for a while.
  std::vector<double> grid;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) grid.insert(grid.end(), {i * 0.001, j * 0.001, 0.0});
  const std::string plane =
      worker_client.call("object.submit", {{"type", "cloud"}, {"points", grid}})["id"];
  worker_client.send_line(json{{"jsonrpc", "2.0"},
                               {"id", 9},
                               {"method", "descriptor.compute"},
                               {"params",
                                {{"object", plane},
                                 {"all_points", true},
                                 {"method", "spin"},
                                 {"radius_m", 0.012},
                                 {"output", "plane.npy"}}}}
                              .dump());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(server.pid(), SIGTERM);
  bool heard_stopping = false;
  for (int i = 0; i < 500 && !heard_stopping; ++i) {
    try {
      heard_stopping = watcher.call("server.health")["status"] == "stopping";
    } catch (const client::ConnectionError&) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(heard_stopping) << "the open connection was dropped at once";
  const json reply = json::parse(worker_client.read_line());
  EXPECT_EQ(reply["id"], 9);
  EXPECT_TRUE(reply.contains("result")) << reply.dump();  // the running request finished
  // A second SIGTERM here could land after the signal handlers are gone: wait for the first.
  EXPECT_EQ(server.wait_exit(), 0) << server.log();
}

TEST(Config, FileAndEnvironmentSetTheLimits) {
  const std::string dir = make_temp_dir("config");
  {
    std::ofstream file(dir + ".ini");
    file << "# graspd settings\n[serve]\nmax_objects = 1\nmax-queued-jobs = 3\n";
  }
  // Flags beat the environment, which beats the file.
  setenv("GRASPD_WORKERS", "1", 1);
  ServerProcess server(dir, {"--config", dir + ".ini", "--max-queued-jobs", "5"});
  unsetenv("GRASPD_WORKERS");
  auto c = server.connect();
  const json info = c.call("server.info");
  EXPECT_EQ(info["workers"], 1);
  EXPECT_EQ(info["limits"]["max_objects"], 1);
  EXPECT_EQ(info["limits"]["max_queued_jobs"], 5);
  c.call("object.submit", {{"type", "primitive"}, {"shape", "sphere"}, {"radius_m", 0.03}});
  try {
    c.call("object.submit", {{"type", "primitive"}, {"shape", "sphere"}, {"radius_m", 0.03}});
    ADD_FAILURE() << "the object limit was not enforced";
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::limit_exceeded);
  }
}

TEST(Load, SixtyFourClientsWithAMixedLoadWithoutErrors) {
  ServerProcess server(make_temp_dir("load"));
  auto c = server.connect();
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const std::string cloud =
      c.call("cloud.capture", {{"object", can}, {"width", 160}, {"height", 120}})["object"];
  c.call("sweep.start",
         {{"objects", {{{"object", can}, {"points_per_pose", 30}}}}});  // keeps the workers busy
  // Cheap reads, descriptor requests on the workers, and sweep.start (8 client keys: at most
  // 8 new jobs, the rest answered with the existing ones) from 64 connections at once.
  const auto [rc, out] =
      run_command(std::string(GRASPD_LOAD_BINARY) + " --connect " + server.endpoint() +
                  " --cloud " + cloud + " --object " + can +
                  " -c 64 -d 4 --mix server.info=4,server.health=2,job.status=2,object.list=1,"
                  "descriptor.compute=2,sweep.start=1 --json");
  ASSERT_EQ(rc, 0) << out;
  const json summary = json::parse(out);
  EXPECT_EQ(summary["errors"], 0);
  EXPECT_GT(summary["requests"].get<int>(), 1000);
  EXPECT_EQ(summary["connections"], 64);
  EXPECT_LE(c.call("job.list")["jobs"].size(), 9u);
  const long peak_kb = proc_status_kb(server.pid(), "VmHWM");
  std::printf("load: %d requests, server peak RSS %.0f MB\n", summary["requests"].get<int>(),
              static_cast<double>(peak_kb) / 1024.0);
  EXPECT_LT(peak_kb, 1024 * 1024) << "KiB";
  // No request starves: the documented bound (README, "The reliability suite") is 5 s for a
  // read and 30 s for work that queues for a worker, under this load on 2 cores.
  for (const auto& [method, stats] : summary["methods"].items()) {
    const bool queued = method == "descriptor.compute" || method == "sweep.start";
    std::printf("load: %s max %.0f ms\n", method.c_str(), stats["max_ms"].get<double>());
    EXPECT_LT(stats["max_ms"].get<double>(), queued ? 30000.0 : 5000.0) << method;
  }
  EXPECT_EQ(c.call("server.health")["status"], "ok");
}

}  // namespace
}  // namespace graspd::testing
