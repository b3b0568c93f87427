// test_methods.cpp — every method of graspd driven through the C++ client and through graspctl
// against a live server on an ephemeral port.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "../common/file_text.h"
#include "core/features/dch.h"
#include "core/features/dch_fields.h"
#include "proto/base64.h"
#include "proto/methods.h"
#include "server_process.h"

namespace graspd::testing {
namespace {

using nlohmann::json;

// A 21 × 21 grid on z = 0 with upward normals: DCH of a plane is known exactly (every band's
// mass in the bin that holds θ = 0).
json grid_cloud() {
  std::vector<float> points, normals;
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 21; ++j) {
      points.insert(points.end(),
                    {0.002f * static_cast<float>(i), 0.002f * static_cast<float>(j), 0.0f});
      normals.insert(normals.end(), {0.0f, 0.0f, 1.0f});
    }
  return {{"type", "cloud"},
          {"name", "plane"},
          {"points_base64", proto::encode_float32(points)},
          {"normals_base64", proto::encode_float32(normals)}};
}

// The message of the invalid-params error `method` answers `params` with ("" when it succeeds).
std::string error_message(client::RpcClient& c, const std::string& method, const json& params) {
  try {
    c.call(method, params);
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::invalid_params) << e.what();
    return e.what();
  }
  return "";
}

class Methods : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server = new ServerProcess(make_temp_dir("methods"), {"--workers", "2"});
  }
  static void TearDownTestSuite() {
    delete server;
    server = nullptr;
  }
  static ServerProcess* server;
};
ServerProcess* Methods::server = nullptr;

TEST_F(Methods, ServerInfoHealthDiscover) {
  auto c = server->connect();
  const json info = c.call("server.info");
  EXPECT_EQ(info["name"], "graspd");
  EXPECT_EQ(info["protocol_version"], "1.0");
  EXPECT_GE(info["workers"].get<int>(), 1);
  EXPECT_EQ(info["limits"]["max_connections"], 256);
  EXPECT_EQ(info["auth_required"], false);
  const json health = c.call("server.health");
  EXPECT_EQ(health["status"], "ok");
  EXPECT_GE(health["connections"].get<int>(), 1);
  const json doc = c.call("rpc.discover");
  EXPECT_EQ(doc["openrpc"], "1.2.6");
  ASSERT_EQ(doc["methods"].size(), proto::method_specs().size());
  for (std::size_t i = 0; i < doc["methods"].size(); ++i)
    EXPECT_EQ(doc["methods"][i]["name"], proto::method_specs()[i].name);
  EXPECT_EQ(c.call("session.auth", {{"token", "anything"}})["authenticated"],
            true);  // no token set
}

TEST_F(Methods, ObjectsCaptureDescriptors) {
  auto c = server->connect();
  const json can = c.call("object.submit", {{"type", "model"}, {"source", "can"}});
  EXPECT_EQ(can["type"], "model");
  EXPECT_EQ(can["hulls"], 1);
  EXPECT_NEAR(can["mass_kg"].get<double>(), 0.39, 1e-9);
  const json box = c.call(
      "object.submit",
      {{"type", "primitive"}, {"shape", "box"}, {"size_m", {0.05, 0.06, 0.1}}, {"mass_kg", 0.2}});
  EXPECT_NEAR(box["bounds_m"]["max"][1].get<double>(), 0.03, 1e-6);
  const json tetra =
      c.call("object.submit", {{"type", "mesh"},
                               {"vertices", {0, 0, 0, 0.05, 0, 0, 0, 0.05, 0, 0, 0, 0.05}},
                               {"triangles", {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}}});
  EXPECT_EQ(tetra["triangles"], 4);
  const json plane = c.call("object.submit", grid_cloud());
  EXPECT_EQ(plane["points"], 441);
  EXPECT_EQ(plane["has_normals"], true);

  EXPECT_EQ(c.call("object.get", {{"object", box["id"]}})["name"], "box");
  const json list = c.call("object.list")["objects"];
  ASSERT_GE(list.size(), 4u);

  // DCH at the grid's centre point (index 220), two roll angles, the label preset.
  const json d = c.call("descriptor.compute", {{"object", plane["id"]},
                                               {"preset", "schulz2017-label"},
                                               {"radius_m", 0.01},
                                               {"points", {220}},
                                               {"angles_deg", {0, 90}}});
  EXPECT_EQ(d["dim"], 32);
  EXPECT_EQ(d["count"], 2);
  EXPECT_EQ(d["status_counts"]["ok"], 2);
  // Base64 answers carry the same numbers.
  const json b = c.call("descriptor.compute", {{"object", plane["id"]},
                                               {"preset", "schulz2017-label"},
                                               {"radius_m", 0.01},
                                               {"points", {220}},
                                               {"angles_deg", {0, 90}},
                                               {"format", "base64"}});
  const std::vector<float> values = proto::decode_float32(b["values_base64"].get<std::string>());
  ASSERT_EQ(values.size(), 64u);
  for (std::size_t k = 0; k < 64; ++k)
    EXPECT_EQ(values[k], d["values"][k / 32][k % 32].get<float>());
  // Coordinates resolve to the nearest point.
  const json near = c.call(
      "descriptor.compute",
      {{"object", plane["id"]}, {"coordinates", {0.0201, 0.0199, 0.001}}, {"radius_m", 0.01}});
  EXPECT_EQ(near["points"][0], 220);
  // Large results can go to a file in the data directory instead of the line.
  std::filesystem::create_directories(server->data_dir() + "/results");
  const json written = c.call("descriptor.compute", {{"object", plane["id"]},
                                                     {"all_points", true},
                                                     {"radius_m", 0.01},
                                                     {"output", "results/plane.npy"}});
  EXPECT_EQ(written["output"], "results/plane.npy");
  EXPECT_FALSE(written.contains("values"));
  // 441 × 72 float32 after the .npy header.
  const auto size = std::filesystem::file_size(server->data_dir() + "/results/plane.npy");
  EXPECT_GT(size, 441u * 72u * 4u);
  EXPECT_LT(size, 441u * 72u * 4u + 256u);
  // Beside it, each row's point, angle and status, and what computed them.
  EXPECT_EQ(written["sidecar"], "results/plane.npy.json");
  std::ifstream sidecar_file(server->data_dir() + "/results/plane.npy.json");
  const json sidecar = json::parse(sidecar_file);
  EXPECT_EQ(sidecar["shape"], json({441, 72}));
  EXPECT_EQ(sidecar["index"].size(), 441u);
  EXPECT_EQ(sidecar["index"][440], 440);
  EXPECT_EQ(sidecar["parameters"]["dch"]["radius_m"], 0.01);
  EXPECT_EQ(sidecar["parameters"]["source"]["object"], plane["id"]);
  // An .npz holds all of that itself.
  const json npz =
      c.call("descriptor.compute",
             {{"object", plane["id"]}, {"points", {220}}, {"output", "results/plane.npz"}});
  EXPECT_FALSE(npz.contains("sidecar"));
  EXPECT_EQ(graspd::test::file_text(server->data_dir() + "/results/plane.npz").substr(0, 4),
            std::string("PK\x03\x04"));
  // A PCL baseline through the same method.
  const json fpfh =
      c.call("descriptor.compute",
             {{"object", plane["id"]}, {"method", "fpfh"}, {"radius_m", 0.01}, {"points", {220}}});
  EXPECT_EQ(fpfh["dim"], 33);

  // Capture the can and describe the captured cloud.
  const json cap =
      c.call("cloud.capture",
             {{"object", can["id"]}, {"width", 160}, {"height", 120}, {"return_points", "base64"}});
  ASSERT_GT(cap["points"].get<int>(), 100);
  EXPECT_EQ(proto::decode_float32(cap["points_base64"].get<std::string>()).size(),
            3 * cap["points"].get<std::size_t>());
  const json captured = c.call("object.get", {{"object", cap["object"]}});
  EXPECT_EQ(captured["type"], "cloud");
  const json dch = c.call("descriptor.compute", {{"object", cap["object"]}, {"points", {0, 1, 2}}});
  EXPECT_EQ(dch["dim"], 72);
  // Cropped to the can: the table's points are gone, and the stored cloud is the cropped one.
  EXPECT_EQ(cap["cropped_points"], 0);
  const json on_can =
      c.call("cloud.capture",
             {{"object", can["id"]}, {"width", 160}, {"height", 120}, {"crop", "object"}});
  EXPECT_GT(on_can["cropped_points"].get<int>(), 0);
  EXPECT_EQ(on_can["points"].get<int>() + on_can["cropped_points"].get<int>(), cap["points"]);
  EXPECT_EQ(c.call("object.get", {{"object", on_can["object"]}})["points"], on_can["points"]);

  EXPECT_EQ(c.call("object.delete", {{"object", tetra["id"]}})["deleted"], tetra["id"]);
  EXPECT_THROW(c.call("object.get", {{"object", tetra["id"]}}), proto::RpcError);
}

TEST_F(Methods, LargeDescriptorRequestsSplitAcrossWorkersGiveIdenticalValues) {
  auto c = server->connect();
  const json can = c.call("object.submit", {{"type", "model"}, {"source", "can"}});
  const std::string cloud =
      c.call("cloud.capture", {{"object", can["id"]}, {"width", 320}, {"height", 240}})["object"];
  const std::size_t n = std::min<std::size_t>(
      c.call("object.get", {{"object", cloud}})["points"].get<std::size_t>(), 12000);
  ASSERT_GT(n, 4096u);  // large enough to be split into chunks
  json all = json::array();
  for (std::size_t i = 0; i < n; ++i) all.push_back(i);
  const json whole =
      c.call("descriptor.compute", {{"object", cloud}, {"points", all}, {"format", "base64"}});
  const std::vector<float> together =
      proto::decode_float32(whole["values_base64"].get<std::string>());
  ASSERT_EQ(together.size(), 72 * n);
  // The same points in small requests, each computed in one piece.
  for (std::size_t first = 0; first < n; first += 1000) {
    json some = json::array();
    for (std::size_t i = first; i < std::min(n, first + 1000); ++i) some.push_back(i);
    const json part =
        c.call("descriptor.compute", {{"object", cloud}, {"points", some}, {"format", "base64"}});
    const std::vector<float> values =
        proto::decode_float32(part["values_base64"].get<std::string>());
    for (std::size_t k = 0; k < values.size(); ++k) {
      const float a = values[k], b = together[72 * first + k];
      ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << "query " << first + k / 72;
    }
  }
}

// descriptor.compute says how many neighbours its radius gathers, and warns when a cloud's
// scale does not fit it (millimetres read as metres); a NaN normal sent as base64 gives that
// point's descriptor the status invalid_normal.
TEST_F(Methods, DescriptorsReportNeighbourCountsScaleAndUnknownNormals) {
  auto c = server->connect();
  for (const double spacing : {0.002, 2.0}) {
    std::vector<float> points, normals;
    for (int i = 0; i < 225; ++i) {
      points.insert(points.end(), {static_cast<float>(spacing * (i % 15)),
                                   static_cast<float>(spacing * (i / 15)), 0.0f});
      normals.insert(normals.end(), {0.0f, 0.0f, i == 3 ? std::nanf("") : 1.0f});
    }
    const json cloud =
        c.call("object.submit", {{"type", "cloud"},
                                 {"points_base64", proto::encode_float32(points)},
                                 {"normals_base64", proto::encode_float32(normals)}});
    const json r = c.call("descriptor.compute",
                          {{"object", cloud["id"]}, {"points", {3, 112}}, {"radius_m", 0.005}});
    EXPECT_EQ(r["status_counts"]["invalid_normal"], 1) << r.dump();
    EXPECT_EQ(r["invalid"], json::array({0}));
    EXPECT_EQ(r["neighbours"]["sampled"], 225);
    if (spacing < 0.01) {
      EXPECT_EQ(r["neighbours"]["median"], 21) << r.dump();
      EXPECT_FALSE(r.contains("warnings")) << r.dump();
    } else {
      EXPECT_EQ(r["neighbours"]["median"], 1) << r.dump();
      ASSERT_TRUE(r.contains("warnings")) << r.dump();
      EXPECT_NE(r["warnings"][0].get<std::string>().find("is the file in millimetres?"),
                std::string::npos);
    }
  }
  // A broken normal is refused naming its point.
  std::vector<float> points(27, 0.0f), normals(27, 0.0f);
  for (int i = 0; i < 9; ++i)
    points[3 * i] = 0.01f * static_cast<float>(i), normals[3 * i + 2] = 1.0f;
  normals[3 * 4 + 2] = 2.0f;
  try {
    c.call("object.submit", {{"type", "cloud"},
                             {"points_base64", proto::encode_float32(points)},
                             {"normals_base64", proto::encode_float32(normals)}});
    ADD_FAILURE() << "a normal of length 2 was accepted";
  } catch (const proto::RpcError& e) {
    EXPECT_NE(std::string(e.what()).find("the first point 4 (file index 4) with (0, 0, 2)"),
              std::string::npos)
        << e.what();
  }
}

// A PyBullet-style URDF in the data directory: its two convex parts are the body's hulls.
TEST_F(Methods, UrdfObjectsKeepTheirConvexParts) {
  const std::string folder = server->data_dir() + "/urdf_tee";
  std::filesystem::create_directories(folder);
  for (const char* file : {"tee.urdf", "tee_collision.obj", "tee_visual.obj"})
    std::filesystem::copy_file(std::string(GRASPD_SOURCE_DIR) + "/data/objects/urdf_tee/" + file,
                               folder + "/" + file,
                               std::filesystem::copy_options::overwrite_existing);
  auto c = server->connect();
  const json tee = c.call("object.submit", {{"type", "model"}, {"source", "urdf_tee/tee.urdf"}});
  EXPECT_EQ(tee["name"], "tee");
  EXPECT_EQ(tee["hulls"], 2);
  EXPECT_NEAR(tee["mass_kg"].get<double>(), 0.39, 1e-9);
}

// descriptor.compute takes every DCH field of core's table under its name, with its range and
// choices (rpc.discover says so), and computes what core computes with those parameters.
TEST_F(Methods, DchParametersAreCoresTable) {
  auto c = server->connect();
  const json doc = c.call("rpc.discover");
  json params;
  for (const json& m : doc["methods"])
    if (m["name"] == "descriptor.compute") params = m["params"];
  for (const DchField& f : dch_fields()) {
    json spec;
    for (const json& p : params)
      if (p["name"] == f.name) spec = p["schema"];
    ASSERT_FALSE(spec.is_null()) << f.name << " is not a descriptor.compute parameter";
    if (f.kind == ParamKind::real && f.components == 1) {
      EXPECT_EQ(spec["type"], "number") << f.name;
      EXPECT_EQ(spec["minimum"], f.min) << f.name;
      EXPECT_EQ(spec["maximum"], f.max) << f.name;
    }
    if (f.kind == ParamKind::choice) {
      EXPECT_EQ(spec["enum"], json(f.choices)) << f.name;
    }
  }

  const json plane = c.call("object.submit", grid_cloud());
  const json request = {{"object", plane["id"]},     {"radius_m", 0.01},
                        {"points", {220, 0}},        {"angle_min_deg", -45.0},
                        {"angle_max_deg", 45.0},     {"bin_width_deg", 15.0},
                        {"normalize_bands", false},  {"truncate_toward_zero", false},
                        {"band_shape", "full_line"}, {"band_count", 3}};
  const json d = c.call("descriptor.compute", request);
  DchParams expected = dch_preset("schulz2017-grasp");
  expected.radius_m = 0.01;
  expected.angle_min_rad = -45.0 * 0.017453292519943295;
  expected.angle_max_rad = 45.0 * 0.017453292519943295;
  expected.bin_width_rad = 15.0 * 0.017453292519943295;
  expected.normalize_bands = false;
  expected.truncate_toward_zero = false;
  expected.band_shape = BandShape::full_line;
  expected.band_count = 3;
  ASSERT_EQ(d["dim"], dch_length(expected));  // 3 bands × 6 bins
  PointCloud cloud;                           // grid_cloud(), in process
  cloud.points.resize(3, 441);
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 21; ++j)
      cloud.points.col(21 * i + j) =
          Eigen::Vector3f(0.002f * static_cast<float>(i), 0.002f * static_cast<float>(j), 0.0f);
  cloud.normals = Eigen::Matrix3Xf::Zero(3, 441);
  cloud.normals.row(2).setOnes();
  std::vector<DescriptorQuery> queries(2);
  queries[0].point = 220;
  const DescriptorSet local = compute_dch(cloud, queries, expected);
  for (int q = 0; q < 2; ++q)
    for (int v = 0; v < local.values.rows(); ++v)
      EXPECT_EQ(d["values"][q][v].get<float>(), local.values(v, q)) << q << "," << v;
  // Counts, not fractions: the centre's first band holds every neighbour on its line.
  float band0 = 0.0f;
  for (int v = 0; v < 6; ++v) band0 += d["values"][0][v].get<float>();
  EXPECT_GT(band0, 1.0f);

  // The wire takes the table's names only (the command line also takes "full").
  for (const auto& [name, value] : std::vector<std::pair<std::string, json>>{
           {"band_shape", "full"}, {"band_count", 0}, {"axis", {1, 0}}, {"normalize_bands", 1}}) {
    json bad = request;
    bad[name] = value;
    const std::string message = error_message(c, "descriptor.compute", bad);
    EXPECT_NE(message.find(name), std::string::npos) << name << ": " << message;
  }
  // A baseline refuses a DCH-only parameter instead of ignoring it.
  const std::string message = error_message(
      c, "descriptor.compute",
      {{"object", plane["id"]}, {"method", "shot"}, {"points", {220}}, {"band_count", 4}});
  EXPECT_NE(message.find("band_count is a DCH parameter"), std::string::npos) << message;
}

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
  const json inert = c.call(
      "sweep.start",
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

TEST_F(Methods, Graspctl) {
  const std::string ctl = std::string(GRASPCTL_BINARY) + " --data-dir " + server->data_dir() + " ";
  auto [rc, out] = run_command(ctl + "info");
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("graspd 0.1.0"), std::string::npos) << out;
  std::tie(rc, out) = run_command(ctl + "--json health");
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(json::parse(out)["status"], "ok");
  std::tie(rc, out) = run_command(ctl + "discover");
  EXPECT_NE(out.find("descriptor.compute"), std::string::npos);
  std::tie(rc, out) = run_command(ctl + "--json object submit --model can");
  ASSERT_EQ(rc, 0) << out;
  const std::string id = json::parse(out)["id"];
  std::tie(rc, out) = run_command(ctl + "object submit --cylinder 0.03,0.1 --name tube");
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("tube"), std::string::npos);
  std::tie(rc, out) = run_command(ctl + "object list");
  EXPECT_NE(out.find("coke_can"), std::string::npos);
  std::tie(rc, out) = run_command(ctl + "--json capture " + id);
  ASSERT_EQ(rc, 0) << out;
  const std::string cloud = json::parse(out)["object"];
  // Rows labelled with their point and angle, as graspd describe writes them.
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 0,1 --angle-deg 0,90");
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 5) << out;
  EXPECT_EQ(out.rfind("index,angle_deg,v0,v1,", 0), 0u) << out;
  EXPECT_NE(out.find("\n1,90,"), std::string::npos) << out;
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 0 --points 1,2");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 4) << "one roll (0) by default";
  // A JSON file that says what it holds; any DCH parameter by its protocol name.
  const std::string rows = server->data_dir() + "/../graspctl_rows.json";
  std::tie(rc, out) = run_command(ctl + "describe " + cloud +
                                  " --points 3 --param band_count=4 --param band_shape=full_line "
                                  "--param axis=[0,0,1] --out " +
                                  rows);
  ASSERT_EQ(rc, 0) << out;
  std::ifstream rows_file(rows);
  const json doc = json::parse(rows_file);
  EXPECT_EQ(doc["dim"], 36);
  EXPECT_EQ(doc["descriptors"][0]["index"], 3);
  EXPECT_EQ(doc["parameters"]["dch"]["band_shape"], "full_line");
  EXPECT_EQ(doc["parameters"]["dch"]["axis"], json({0.0, 0.0, 1.0}));
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 3 --param bands=4 2>&1");
  EXPECT_EQ(rc, 1) << out;  // the server names what it does not know
  EXPECT_NE(out.find("bands"), std::string::npos) << out;
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 3 --out x.npz 2>&1");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("--output"), std::string::npos) << out;
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 3 --output rows.npz");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_TRUE(std::filesystem::exists(server->data_dir() + "/rows.npz")) << out;
  // Bad lists are usage errors (2), before any connection.
  std::tie(rc, out) = run_command(ctl + "describe " + cloud + " --points 0,x 2>&1");
  EXPECT_EQ(rc, 2) << out;
  std::tie(rc, out) = run_command(ctl + "sweep --object " + id + " --pose 0,0 2>&1");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("ROLL,PITCH,YAW"), std::string::npos) << out;
  std::tie(rc, out) = run_command(ctl + "--json sweep --object " + id +
                                  " --points 2 --pose 0,0,0 --angle-deg 0,90 --follow");
  ASSERT_EQ(rc, 0) << out;
  const json job = json::parse(out);
  EXPECT_EQ(job["state"], "succeeded");
  const std::string job_id = job["job"];
  std::tie(rc, out) = run_command(ctl + "job status " + job_id);
  EXPECT_NE(out.find("succeeded"), std::string::npos);
  std::tie(rc, out) = run_command(ctl + "job list");
  EXPECT_NE(out.find(job_id), std::string::npos);
  std::tie(rc, out) = run_command(ctl + "job results " + job_id);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 4);
  std::tie(rc, out) = run_command(ctl + "call job.status '{\"job\":\"" + job_id + "\"}'");
  EXPECT_EQ(json::parse(out)["done"], 4);
  std::tie(rc, out) = run_command(ctl + "job cancel " + job_id);
  EXPECT_EQ(rc, 0);
  std::tie(rc, out) = run_command(ctl + "object delete " + id + " 2>&1");
  EXPECT_EQ(rc, 0) << out;
  // Exit codes: a server error is 1, a usage error 2, no server 3.
  EXPECT_EQ(run_command(ctl + "object get obj-999 2>/dev/null").first, 1);
  EXPECT_EQ(run_command(ctl + "object frobnicate 2>/dev/null").first, 2);
  EXPECT_EQ(
      run_command(std::string(GRASPCTL_BINARY) + " --connect 127.0.0.1:1 info 2>/dev/null").first,
      3);
}

// Every binary names its version, and a bad flag is a usage error (exit 2) in each.
TEST(Binaries, EveryOneHasVersionAndUsageExitCodes) {
  for (const auto& [binary, name] : {std::pair<std::string, std::string>{GRASPD_BINARY, "graspd"},
                                     {GRASPCTL_BINARY, "graspctl"},
                                     {GRASPD_LOAD_BINARY, "graspd-load"}}) {
    const auto [rc, out] = run_command(binary + " --version");
    EXPECT_EQ(rc, 0) << name;
    EXPECT_EQ(out.rfind(name + " ", 0), 0u) << out;
    EXPECT_EQ(run_command(binary + " --no-such-flag 2>/dev/null").first, 2) << name;
  }
}

// The command-line conventions every binary keeps: help lists the commands, an unknown command
// is a usage error that lists them, --help shows defaults, graspctl's options also come after
// the command, a thread count has a sane range, and every serve flag has its GRASPD_ variable.
TEST(Binaries, HelpDefaultsAndEnvironmentFollowOneConvention) {
  const std::string graspd = GRASPD_BINARY, graspctl = GRASPCTL_BINARY;
  for (const std::string& binary : {graspd, graspctl}) {
    const auto [rc, out] = run_command(binary + " help");
    EXPECT_EQ(rc, 0) << binary;
    EXPECT_NE(out.find("describe"), std::string::npos) << out;
  }
  auto [rc, out] = run_command(graspd + " frobnicate 2>&1");
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("unknown command 'frobnicate'"), std::string::npos) << out;
  EXPECT_NE(out.find("experiment"), std::string::npos) << out;
  std::tie(rc, out) = run_command(graspd + " describe --help");
  EXPECT_NE(out.find("--preset TEXT:{schulz2017-grasp,schulz2017-label}=schulz2017-grasp"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("--radius-m,--radius FLOAT:0.0001…1=the preset's"), std::string::npos) << out;
  std::tie(rc, out) = run_command(graspd + " describe x.pcd --threads 5000 2>&1");
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("must be 0 (every core) or a thread count from 1 to 1024, got '5000'"),
            std::string::npos)
      << out;
  // After the command: reaches the (absent) server, so no usage error (exit 3, not 2).
  EXPECT_EQ(run_command(graspctl + " info --json --connect 127.0.0.1:1 2>/dev/null").first, 3);
  std::tie(rc, out) = run_command(graspd + " serve --help");
  std::istringstream lines(out);
  int flags = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto at = line.find("  --");
    if (at != 0 || line.find("--help") != std::string::npos) continue;
    ++flags;
    EXPECT_NE(line.find("(Env:GRASPD_"), std::string::npos) << line;
  }
  EXPECT_GE(flags, 20);
  EXPECT_NE(out.find("(Env:GRASPD_MAX_POINTS)"), std::string::npos) << out;
  EXPECT_NE(out.find("(Env:GRASPD_NO_TCP)"), std::string::npos) << out;
}

}  // namespace
}  // namespace graspd::testing
