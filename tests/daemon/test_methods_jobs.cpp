// test_methods_jobs.cpp — sweep jobs through the C++ client: their life cycle, cancel, a job
// outliving its connection, the physics notes and the paper set's records; the Unix socket.
#include "methods_fixture.h"

namespace graspd::testing {
namespace {

using nlohmann::json;

TEST_F(Methods, SweepJobLifecycle) {
  auto c = server->connect();
  const json can = c.call("object.submit", {{"type", "model"}, {"source", "can"}});
  const json params = {{"objects", {{{"object", can["id"]}, {"points_per_pose", 3}}}},
                       {"angles_deg", {0, 90}},
                       {"client_key", "lifecycle-1"},
                       {"subscribe", true}};
  std::vector<json> notifications;
  c.set_notification_handler([&](const json& n) { notifications.push_back(n); });
  const json started = c.call("sweep.start", params);
  EXPECT_EQ(started["created"], true);
  // The same key and parameters: the same job, not a second one.
  const json again = c.call("sweep.start", params);
  EXPECT_EQ(again["job"], started["job"]);
  EXPECT_EQ(again["created"], false);
  // An object used by an unfinished job cannot be deleted (if the job is still running).
  const json status = wait_for_job(c, started["job"]);
  EXPECT_EQ(status["state"], "succeeded");
  EXPECT_EQ(status["total"], 6);
  EXPECT_EQ(status["done"], 6);
  const json& o = status["outcomes"];
  EXPECT_EQ(o["success"].get<int>() + o["failed"].get<int>() + o["unfeasible"].get<int>(), 6);
  // Paged results cover every attempt in plan order.
  const json page1 = c.call("job.results", {{"job", started["job"]}, {"limit", 4}});
  ASSERT_EQ(page1["records"].size(), 4u);
  const json page2 = c.call(
      "job.results", {{"job", started["job"]}, {"offset", page1["next_offset"]}, {"limit", 4}});
  ASSERT_EQ(page2["records"].size(), 2u);
  EXPECT_TRUE(page2["next_offset"].is_null());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(page1["records"][i]["attempt"], i);
  EXPECT_EQ(page2["records"][0]["roll_deg"], 0.0);
  EXPECT_EQ(page2["records"][1]["roll_deg"], 90.0);
  // The notifications arrived while we waited, the last one final.
  while (c.wait_notification(0.2)) {
  }
  ASSERT_FALSE(notifications.empty());
  EXPECT_EQ(notifications.back()["method"], "job.progress");
  EXPECT_EQ(notifications.back()["params"]["state"], "succeeded");
  // list, subscribe/unsubscribe, cancel of a finished job (no change).
  EXPECT_GE(c.call("job.list", {{"state", "succeeded"}})["jobs"].size(), 1u);
  EXPECT_EQ(c.call("job.subscribe", {{"job", started["job"]}})["state"], "succeeded");
  EXPECT_EQ(c.call("job.unsubscribe", {{"job", started["job"]}})["subscribed"], false);
  EXPECT_EQ(c.call("job.cancel", {{"job", started["job"]}})["state"], "succeeded");
}

TEST_F(Methods, CancelStopsBetweenAttempts) {
  auto c = server->connect();
  const json can = c.call("object.submit", {{"type", "model"}, {"source", "can"}});
  const json started =
      c.call("sweep.start", {{"objects", {{{"object", can["id"]}, {"points_per_pose", 60}}}}});
  // While it runs, its object cannot be deleted.
  try {
    c.call("object.delete", {{"object", can["id"]}});
    ADD_FAILURE() << "deleting an object in use succeeded";
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::conflict);
    // The error's data names both: the object and the job that holds it.
    EXPECT_EQ(e.data(), json({{"object", can["id"]}, {"job", started["job"]}})) << e.data().dump();
  }
  c.call("job.cancel", {{"job", started["job"]}});
  const json status = wait_for_job(c, started["job"]);
  EXPECT_EQ(status["state"], "cancelled");
  EXPECT_LT(status["done"].get<int>(), 240);
  const json results = c.call("job.results", {{"job", started["job"]}, {"limit", 1000}});
  EXPECT_EQ(results["records"].size(), status["done"].get<std::size_t>());
  EXPECT_EQ(c.call("object.delete", {{"object", can["id"]}})["deleted"], can["id"]);  // now allowed
}

TEST_F(Methods, AJobOutlivesItsConnection) {
  std::string job;
  {
    auto c = server->connect();
    const json can = c.call("object.submit", {{"type", "model"}, {"source", "can"}});
    job = c.call("sweep.start", {{"objects", {{{"object", can["id"]}, {"points_per_pose", 4}}}},
                                 {"subscribe", true}})["job"];
  }  // the submitting connection closes here
  auto other = server->connect();
  const json status = wait_for_job(other, job);
  EXPECT_EQ(status["state"], "succeeded");
  EXPECT_EQ(status["done"], 16);
}

TEST_F(Methods, PhysicsOverridesThatChangeNothingAreNamedWhenAJobStarts) {
  auto c = server->connect();
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const json objects = {{{"object", can}, {"points_per_pose", 1}}};
  const json inert =
      c.call("sweep.start",
             {{"objects", objects}, {"physics", {{"shake_time_s", 2.0}, {"reach_m", 0.5}}}});
  ASSERT_EQ(inert["warnings"].size(), 2u) << inert.dump();
  EXPECT_EQ(inert["warnings"][0], "shake_time_s changes no outcome: shake is off (set shake true)");
  EXPECT_NE(inert["warnings"][1].get<std::string>().find("reach_m changes no outcome"),
            std::string::npos);
  const json useful =
      c.call("sweep.start", {{"objects", objects}, {"physics", {{"solver_iterations", 60}}}});
  EXPECT_FALSE(useful.contains("warnings"));
  // The paper's protocol judges by grasp_fix: the shake tests only grasps never fixed.
  const json shaken =
      c.call("experiment.start", {{"physics", {{"shake", true}}}, {"rows", {"dch"}}});
  ASSERT_EQ(shaken["warnings"].size(), 1u) << shaken.dump();
  EXPECT_NE(shaken["warnings"][0].get<std::string>().find("under success_model grasp_fix"),
            std::string::npos);
  for (const json* started : {&inert, &useful, &shaken})
    c.call("job.cancel", {{"job", (*started)["job"]}});
}

TEST_F(Methods, PaperDataSetCarriesItsSettingsAndOverridesInEveryRecord) {
  auto c = server->connect();
  const std::string job =
      c.call("sweep.start",
             {{"paper", true},
              {"seed", 2},
              {"physics", {{"success_model", "grasp_fix"}, {"solver_iterations", 60}}}})["job"];
  const json status = wait_for_job(c, job);
  ASSERT_EQ(status["state"], "succeeded") << status.dump();
  std::map<std::string, int> per_set;
  std::set<std::string> poses;
  std::size_t attempt = 0;
  for (const json& r : job_records(c, job)) {
    ++per_set[r["object"].get<std::string>() + "/" + r["angle_set"].get<std::string>()];
    poses.insert(r["object"].get<std::string>() + "/" + r["pose_name"].get<std::string>());
    EXPECT_EQ(r["attempt"], attempt++);
    EXPECT_EQ(r["object_set"], "schulz2017");
    EXPECT_EQ(r["sampler"], "labels");
    EXPECT_EQ(r["seed"], 2);
    EXPECT_EQ(r["noise"], false);
    EXPECT_EQ(r["physics"]["success_model"], "grasp_fix");
    EXPECT_EQ(r["physics"]["solver_iterations"], 60);
    EXPECT_EQ(r["physics"]["shake"], false);
    EXPECT_EQ(r["physics"]["reorient"], true);
    EXPECT_GT(r["physics"].size(), 40u);
    EXPECT_TRUE(r.contains("object_width_m") && r.contains("grasp_depth_m"));
  }
  EXPECT_EQ(attempt, status["total"].get<std::size_t>());
  // The paper's poses: the can twice, the drill three times, the hammer twice; and the same
  // grasp points under both angle sets.
  EXPECT_EQ(poses,
            (std::set<std::string>{"can/upright", "can/lying", "drill/yaw_0", "drill/yaw_-90",
                                   "drill/yaw_180", "hammer/upright", "hammer/lying"}));
  for (const std::string object : {"can", "drill", "hammer"}) {
    EXPECT_GT(per_set[object + "/4"], 0) << object;
    EXPECT_EQ(per_set[object + "/4"] / 4, per_set[object + "/5"] / 5) << object;
  }
}

TEST_F(Methods, UnixSocketServesTheSameApi) {
  client::RpcClient c(server->unix_endpoint(), 30.0);
  EXPECT_EQ(c.call("server.health")["status"], "ok");
}

}  // namespace
}  // namespace graspd::testing
