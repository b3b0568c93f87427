// test_methods.cpp — the server's, objects', captures' and descriptors' methods driven through
// the C++ client against a live server on an ephemeral port (methods_fixture.h).
#include "methods_fixture.h"

namespace graspd::testing {
namespace {

using nlohmann::json;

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

}  // namespace
}  // namespace graspd::testing
