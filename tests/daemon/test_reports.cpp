// test_reports.cpp — what an experiment job writes under DATA_DIR/reports/ is held to the
// store's standard: each job's report folder is its own (a second job with the same defaults
// gets another, a taken name is refused naming the holder), models are read back only as the
// job wrote them (a replaced file is an error), links planted in reports/ are never followed,
// a cancel or a shutdown stops the learning and writes nothing, and a full disk while the
// report is written pauses the job until space returns.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "../common/file_text.h"
#include "server_process.h"

namespace graspd::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The smallest experiment: the roll row alone, a short bootstrap (seconds of learning).
json quick(json extra = json::object()) {
  json params = {{"rows", {"roll"}}, {"bootstrap", 50}};
  params.update(extra);
  return params;
}

// The error code (as an int) of a call, 0 when it succeeded.
int code_of(client::RpcClient& c, const std::string& method, const json& params,
            std::string* message = nullptr) {
  try {
    c.call(method, params);
  } catch (const proto::RpcError& e) {
    if (message) *message = e.what();
    return static_cast<int>(e.code());
  }
  return 0;
}

// Every path under `dir` (recursively, links not followed) whose name ends in ".part".
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->path().filename().string().find(".part") != std::string::npos)
      found.push_back(it->path().string());
  return found;
}

// How many entries `dir` holds, recursively (0 when it does not exist).
std::size_t entries_in(const fs::path& dir) {
  std::size_t n = 0;
  if (!fs::exists(dir)) return 0;
  for ([[maybe_unused]] const auto& entry : fs::recursive_directory_iterator(dir)) ++n;
  return n;
}

// CPU seconds (user + system) the process has used.
double cpu_seconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), {});
  std::istringstream fields(text.substr(text.rfind(')') + 2));
  std::string skip;
  for (int i = 0; i < 11; ++i) fields >> skip;  // state … cmajflt: fields 3–13
  double user = 0, system = 0;
  fields >> user >> system;
  return (user + system) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// Polls job.status until `done` reaches `count` (or the job ended).
json wait_for_done(client::RpcClient& c, const std::string& job, long count) {
  json s;
  for (int i = 0; i < 12000; ++i) {
    s = c.call("job.status", {{"job", job}});
    if (s["done"].get<long>() >= count || s["state"] != "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return s;
}

TEST(Reports, TwoJobsWithTheSameDefaultsEachKeepTheirOwnReportAndModels) {
  const std::string dir = make_temp_dir("reports_two");
  ServerProcess server(dir, {"--workers", "2"});
  auto c = server.connect(300.0);
  const std::string first = c.call("experiment.start", quick())["job"];
  ASSERT_EQ(wait_for_job(c, first)["state"], "succeeded");
  const json one = c.call("experiment.results", {{"job", first}});
  const fs::path folder = fs::path(dir) / one["report_dir"].get<std::string>();
  EXPECT_EQ(one["report_dir"], "reports/" + first + "-paper-seed1");
  const std::string results_before = test::file_text(folder / "results.json");
  const std::string model_before = test::file_text(folder / "models" / "4_roll.model");
  EXPECT_EQ(json::parse(test::file_text(folder / "job.json"))["job"], first);

  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const std::string cloud =
      c.call("cloud.capture", {{"object", can}, {"width", 80}, {"height", 60}})["object"];
  const json plan = {{"model", first + "/4_roll"}, {"object", cloud}, {"points", {0, 1}}};
  const json scores_before = c.call("grasp.plan", plan)["scores"];

  // The same defaults with noise: the data differ, the report folder is the second job's.
  const std::string second = c.call("experiment.start", quick({{"noise", true}}))["job"];
  ASSERT_EQ(wait_for_job(c, second)["state"], "succeeded");
  const json two = c.call("experiment.results", {{"job", second}});
  EXPECT_NE(two["report_dir"], one["report_dir"]);
  EXPECT_EQ(test::file_text(folder / "results.json"), results_before);
  EXPECT_EQ(test::file_text(folder / "models" / "4_roll.model"), model_before);
  EXPECT_EQ(c.call("experiment.results", {{"job", first}})["results"], json::parse(results_before));
  EXPECT_EQ(c.call("grasp.plan", plan)["scores"], scores_before);
  const json models = c.call("model.list")["models"];
  ASSERT_EQ(models.size(), 4u);  // 2 jobs × 2 training angle sets × 1 row
  for (const json& m : models) {
    EXPECT_EQ(m["file_state"], "ok") << m.dump();
    EXPECT_EQ(m["sha256"].get<std::string>().size(), 64u);
  }
  EXPECT_EQ(leftovers(fs::path(dir) / "reports"), std::vector<std::string>{});
}

TEST(Reports, ANamedFolderIsOneJobsAndAReplacedModelIsRefused) {
  const std::string dir = make_temp_dir("reports_named");
  ServerProcess server(dir, {"--workers", "2"});
  auto c = server.connect(300.0);
  const std::string job = c.call("experiment.start", quick({{"report", "mine"}}))["job"];
  // While it runs, the name is its: a second job is refused, naming the holder.
  std::string message;
  EXPECT_EQ(code_of(c, "experiment.start", quick({{"report", "mine"}}), &message), -32004);
  EXPECT_NE(message.find(job), std::string::npos) << message;
  ASSERT_EQ(wait_for_job(c, job)["state"], "succeeded");
  EXPECT_EQ(c.call("experiment.results", {{"job", job}})["report_dir"], "reports/mine");
  // Once written, the folder is never replaced.
  EXPECT_EQ(code_of(c, "experiment.start", quick({{"report", "mine"}}), &message), -32004);
  EXPECT_NE(message.find("already exists"), std::string::npos) << message;
  EXPECT_EQ(code_of(c, "experiment.start", quick({{"report", ".hidden"}})), -32602);

  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const std::string cloud =
      c.call("cloud.capture", {{"object", can}, {"width", 80}, {"height", 60}})["object"];
  const json plan = {{"model", job + "/4_roll"}, {"object", cloud}, {"points", {0}}};
  ASSERT_EQ(code_of(c, "grasp.plan", plan), 0);

  // Another model's text in its place: refused, and model.list says so.
  const fs::path models = fs::path(dir) / "reports" / "mine" / "models";
  const std::string original = test::file_text(models / "4_roll.model");
  std::ofstream(models / "4_roll.model", std::ios::trunc)
      << test::file_text(models / "5_roll.model");
  EXPECT_EQ(code_of(c, "grasp.plan", plan, &message), -32004);
  EXPECT_NE(message.find("SHA-256"), std::string::npos) << message;
  const auto state_of = [&](const std::string& model) {
    // Kept: a loop over c.call(…)["models"] would outlive the call's temporary.
    const json listed = c.call("model.list")["models"];
    for (const json& m : listed)
      if (m["model"] == model) return m["file_state"].get<std::string>();
    return "absent from " + listed.dump();
  };
  EXPECT_EQ(state_of(job + "/4_roll"), "changed");
  EXPECT_EQ(state_of(job + "/5_roll"), "ok");
  // Gone: not found. Put back byte for byte: used again.
  fs::remove(models / "4_roll.model");
  EXPECT_EQ(code_of(c, "grasp.plan", plan), -32002);
  EXPECT_EQ(state_of(job + "/4_roll"), "missing");
  std::ofstream(models / "4_roll.model", std::ios::trunc) << original;
  EXPECT_EQ(code_of(c, "grasp.plan", plan), 0);
}

TEST(Reports, AJobKilledAfterPublishingResumesIntoItsOwnFolder) {
  const std::string dir = make_temp_dir("reports_resume");
  {
    ServerProcess server(dir, {"--workers", "2"});
    auto c = server.connect(300.0);
    const std::string job = c.call("experiment.start", quick({{"report", "mine"}}))["job"];
    ASSERT_GE(wait_for_done(c, job, 40)["done"].get<int>(), 40);
    server.kill_hard();
  }
  // As if the learning had published its folder just before the kill, its record unwritten.
  const fs::path mine = fs::path(dir) / "reports" / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "job.json") << R"({"job": "job-1", "kind": "experiment"})";
  std::ofstream(mine / "results.json") << "stale";
  ServerProcess restarted(dir, {"--workers", "2"});
  auto c = restarted.connect(300.0);
  ASSERT_EQ(wait_for_job(c, "job-1")["state"], "succeeded") << restarted.log();
  EXPECT_EQ(c.call("experiment.results", {{"job", "job-1"}})["report_dir"], "reports/mine");
  EXPECT_NE(test::file_text(mine / "results.json"), "stale");
  EXPECT_EQ(json::parse(test::file_text(mine / "job.json"))["job"], "job-1");
  EXPECT_EQ(leftovers(fs::path(dir) / "reports"), std::vector<std::string>{});
}

TEST(Reports, LinksPlantedInReportsAreNeverFollowed) {
  const std::string dir = make_temp_dir("reports_links");
  const std::string outside = make_temp_dir("reports_outside");
  const fs::path victim = fs::path(outside) / "victim.txt";
  std::ofstream(victim) << "precious";
  const fs::path reports = fs::path(dir) / "reports";
  fs::create_directories(reports / "e6");
  // The probe's plants: a link at a temporary name, at a subfolder, at a report folder, at the
  // next job's own staging folder and at its default report name.
  fs::create_symlink(victim, reports / "e6" / "results.json.part");
  fs::create_symlink(outside, reports / "e6" / "models");
  fs::create_symlink(outside, reports / "e7");
  fs::create_symlink(outside, reports / ".job-1.part");
  fs::create_symlink(outside, reports / "job-1-paper-seed1");

  ServerProcess server(dir, {"--workers", "2"});
  auto c = server.connect(300.0);
  std::string message;
  EXPECT_EQ(code_of(c, "experiment.start", quick({{"report", "e6"}}), &message), -32004) << message;
  EXPECT_EQ(code_of(c, "experiment.start", quick({{"report", "e7"}}), &message), -32004) << message;
  const std::string job = c.call("experiment.start", quick())["job"];
  ASSERT_EQ(job, "job-1");
  ASSERT_EQ(wait_for_job(c, job)["state"], "succeeded") << server.log();
  // The default name was taken by a link: the job's report went next to it, into a folder.
  const json outcome = c.call("experiment.results", {{"job", job}});
  EXPECT_EQ(outcome["report_dir"], "reports/job-1-paper-seed1-2");
  EXPECT_TRUE(fs::is_directory(fs::symlink_status(reports / "job-1-paper-seed1-2")));
  EXPECT_TRUE(fs::is_symlink(reports / "job-1-paper-seed1"));
  EXPECT_FALSE(fs::exists(fs::symlink_status(reports / ".job-1.part")));  // removed, not followed
  EXPECT_EQ(test::file_text(victim), "precious");
  EXPECT_EQ(entries_in(outside), 1u);  // the victim alone: nothing was written outside

  // A model folder swapped for a link to a copy outside, digests and all: refused.
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const std::string cloud =
      c.call("cloud.capture", {{"object", can}, {"width", 80}, {"height", 60}})["object"];
  const json plan = {{"model", job + "/4_roll"}, {"object", cloud}, {"points", {0}}};
  ASSERT_EQ(code_of(c, "grasp.plan", plan), 0);
  const fs::path report = reports / "job-1-paper-seed1-2";
  fs::copy(report / "models", fs::path(outside) / "models");
  const std::size_t planted = entries_in(outside);
  fs::rename(report / "models", report / "models.moved");
  fs::create_symlink(fs::path(outside) / "models", report / "models");
  EXPECT_EQ(code_of(c, "grasp.plan", plan, &message), -32005) << message;
  // reports/ itself a link: a job's report is refused, nothing is written outside.
  fs::rename(reports, fs::path(dir) / "reports.moved");
  fs::create_symlink(outside, reports);
  const std::string linked = c.call("experiment.start", quick())["job"];
  const json failed = wait_for_job(c, linked);
  EXPECT_EQ(failed["state"], "failed");
  EXPECT_NE(failed.value("error", "").find("symlink"), std::string::npos) << failed.dump();
  EXPECT_EQ(entries_in(outside), planted);  // the victim and the models copy the test made
  EXPECT_EQ(c.call("server.health")["status"], "ok");
}

TEST(Reports, ACancelOrAShutdownStopsTheLearningAndWritesNothing) {
  const std::string dir = make_temp_dir("reports_cancel");
  // Every row and the extended grid: a learning stage of tens of seconds on two cores.
  const json long_learning = {{"grid", "extended"}, {"bootstrap", 50}};
  {
    ServerProcess server(dir, {"--workers", "2"});
    auto c = server.connect(300.0);
    const std::string job = c.call("experiment.start", long_learning)["job"];
    json s = wait_for_done(c, job, 1);
    ASSERT_EQ(s["state"], "running");
    s = wait_for_done(c, job, s["total"].get<long>() - 1);  // every attempt stored: learning
    ASSERT_EQ(s["state"], "running") << s.dump();
    std::this_thread::sleep_for(std::chrono::seconds(2));
    EXPECT_EQ(c.call("job.cancel", {{"job", job}})["state"], "cancelled");
    // It stops within a training or two: the server goes idle and writes no report.
    std::this_thread::sleep_for(std::chrono::seconds(3));
    const double before = cpu_seconds(server.pid());
    std::this_thread::sleep_for(std::chrono::seconds(3));
    const double busy = cpu_seconds(server.pid()) - before;
    EXPECT_LT(busy, 1.5) << "CPU seconds in 3 s after the cancel";
    std::printf("after the cancel: %.2f CPU s in 3 s\n", busy);
    EXPECT_EQ(entries_in(fs::path(dir) / "reports"), 0u);
    EXPECT_EQ(c.call("job.status", {{"job", job}})["state"], "cancelled");

    // A second one (the authors' grid: about 20 s of learning), stopped by SIGTERM while it
    // learns: the server exits cleanly at once...
    const std::string second = c.call("experiment.start", {{"bootstrap", 50}})["job"];
    s = wait_for_done(c, second, 1);
    s = wait_for_done(c, second, s["total"].get<long>() - 1);
    ASSERT_EQ(s["state"], "running") << s.dump();
    std::this_thread::sleep_for(std::chrono::seconds(2));
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(server.terminate(), 0);
    std::printf("SIGTERM during the learning: exited after %.1f s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    EXPECT_EQ(entries_in(fs::path(dir) / "reports"), 0u);
  }
  // ... and the job resumes, learns again and succeeds; the cancelled one stays cancelled.
  ServerProcess restarted(dir, {"--workers", "2"});
  auto c = restarted.connect(300.0);
  EXPECT_EQ(wait_for_job(c, "job-2")["state"], "succeeded");
  EXPECT_EQ(c.call("job.status", {{"job", "job-1"}})["state"], "cancelled");
  EXPECT_EQ(c.call("experiment.results", {{"job", "job-2"}})["report_dir"],
            "reports/job-2-paper-seed1");
  EXPECT_EQ(leftovers(fs::path(dir) / "reports"), std::vector<std::string>{});
}

TEST(Reports, AFullDiskWhileTheReportIsWrittenPausesAndSpaceReturningFinishesIt) {
  const std::string dir = make_temp_dir("reports_full");
  const fs::path reports = fs::path(dir) / "reports";
  fs::create_directories(reports);
  // reports/ on a 64 KiB tmpfs: the attempts are stored, the report does not fit.
  if (run_command("mount -t tmpfs -o size=64k tmpfs '" + reports.string() + "' 2>&1").first != 0)
    GTEST_SKIP() << "mounting a tmpfs needs root; the full-disk case is skipped";
  struct Unmount {
    std::string path;
    ~Unmount() { run_command("umount -l '" + path + "' 2>&1"); }
  } unmount{reports.string()};

  ServerProcess server(dir, {"--workers", "2"});
  auto c = server.connect(300.0);
  const std::string job = c.call("experiment.start", quick())["job"];
  json health;
  for (int i = 0; i < 3000; ++i) {
    health = c.call("server.health");
    if (health["storage"] != "ok") break;
    ASSERT_EQ(c.call("job.status", {{"job", job}})["state"], "running");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_NE(health["storage"], "ok") << "the report never met the full disk";
  EXPECT_NE(health["storage"].get<std::string>().find("No space left"), std::string::npos)
      << health.dump();
  const json paused = c.call("job.status", {{"job", job}});
  EXPECT_EQ(paused["state"], "running");
  EXPECT_TRUE(paused.contains("paused")) << paused.dump();
  std::this_thread::sleep_for(std::chrono::seconds(2));  // it retries meanwhile; nothing breaks
  EXPECT_EQ(c.call("job.status", {{"job", job}})["state"], "running");

  ASSERT_EQ(run_command("mount -o remount,size=64m '" + reports.string() + "' 2>&1").first, 0);
  const json status = wait_for_job(c, job);
  EXPECT_EQ(status["state"], "succeeded") << status.dump();
  EXPECT_FALSE(status.contains("paused"));
  EXPECT_EQ(c.call("server.health")["storage"], "ok");
  const json outcome = c.call("experiment.results", {{"job", job}});
  EXPECT_TRUE(fs::exists(fs::path(dir) / outcome["report_dir"].get<std::string>() / "report.md"));
  EXPECT_EQ(leftovers(reports), std::vector<std::string>{});
  EXPECT_NE(server.log().find("takes writes again"), std::string::npos) << server.log();
}

}  // namespace
}  // namespace graspd::testing
