// test_hostile.cpp — malformed and hostile requests: each gets the right JSON-RPC error code,
// nothing changes, and the server stays healthy for everyone else.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "proto/base64.h"
#include "server_process.h"

namespace graspd::testing {
namespace {

using nlohmann::json;

struct Case {
  const char* what;
  std::string line;
  int code;
};

std::string request(const std::string& method, const json& params) {
  return json{{"jsonrpc", "2.0"}, {"id", 7}, {"method", method}, {"params", params}}.dump();
}

TEST(Hostile, EveryBadRequestGetsTheRightError) {
  const std::string dir = make_temp_dir("hostile");
  std::filesystem::create_symlink("/etc", dir + "/escape");
  std::filesystem::create_symlink("/etc/passwd", dir + "/escape.npy");
  std::filesystem::create_directories(dir + "/models");
  // A 147-byte PLY that declares 200 million vertices: refused from its header, before any
  // allocation (it used to reserve 2.4 GB first).
  std::ofstream(dir + "/huge.ply") << "ply\nformat binary_little_endian 1.0\n"
                                      "element vertex 200000000\nproperty float x\n"
                                      "property float y\nproperty float z\nend_header\n"
                                   << std::string(24, '\0');
  std::ofstream(dir + "/huge.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                      "COUNT 1 1 1\nWIDTH 1000\nHEIGHT 1\nPOINTS 1000\n"
                                      "DATA binary\n"
                                   << std::string(24, '\0');
  ServerProcess server(dir, {"--workers", "1", "--max-points", "100000"});
  auto c = server.connect();
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const std::string cloud =
      c.call("cloud.capture", {{"object", can}, {"width", 80}, {"height", 60}})["object"];
  c.call("sweep.start",
         {{"objects", {{{"object", can}, {"points_per_pose", 1}}}}, {"client_key", "k1"}});
  const json objects_before = c.call("object.list");
  const json jobs_before = c.call("job.list");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> nan_points = {0, 0, 0, 1, 0, 0, nan, 1, 0, 0, 0, 1};

  const std::vector<Case> cases = {
      {"truncated JSON", "{", -32700},
      {"not JSON", "hello server", -32700},
      {"NaN literal",
       R"({"jsonrpc":"2.0","id":1,"method":"object.submit","params":{"type":"cloud","points":[NaN,0,0]}})",
       -32700},
      {"empty batch", "[]", -32600},
      {"batch", R"([{"jsonrpc":"2.0","id":1,"method":"server.info"}])", -32600},
      {"a string", R"("server.info")", -32600},
      {"a number", "42", -32600},
      {"no jsonrpc member", R"({"id":1,"method":"server.info"})", -32600},
      {"wrong version", R"({"jsonrpc":"1.0","id":1,"method":"server.info"})", -32600},
      {"no method", R"({"jsonrpc":"2.0","id":1})", -32600},
      {"numeric method", R"({"jsonrpc":"2.0","id":1,"method":5})", -32600},
      {"empty method", R"({"jsonrpc":"2.0","id":1,"method":""})", -32600},
      {"positional params", R"({"jsonrpc":"2.0","id":1,"method":"server.info","params":[1]})",
       -32600},
      {"string params", R"({"jsonrpc":"2.0","id":1,"method":"server.info","params":"x"})", -32600},
      {"object id", R"({"jsonrpc":"2.0","id":{"a":1},"method":"server.info"})", -32600},
      {"fractional id", R"({"jsonrpc":"2.0","id":1.5,"method":"server.info"})", -32600},
      {"extra member", R"({"jsonrpc":"2.0","id":1,"method":"server.info","token":"x"})", -32600},
      {"unknown method", request("server.reboot", json::object()), -32601},
      {"unknown parameter", request("server.info", {{"verbose", true}}), -32602},
      {"missing required", request("object.get", json::object()), -32602},
      {"wrong type", request("object.get", {{"object", 5}}), -32602},
      {"unknown object", request("object.get", {{"object", "obj-999"}}), -32002},
      {"malformed object id", request("object.get", {{"object", "obj-1; DROP TABLE objects"}}),
       -32002},
      {"unknown type", request("object.submit", {{"type", "banana"}}), -32602},
      {"dot-dot path",
       request("object.submit", {{"type", "model"}, {"source", "../../etc/passwd"}}), -32005},
      {"absolute path", request("object.submit", {{"type", "model"}, {"source", "/etc/passwd"}}),
       -32005},
      {"symlink escape", request("object.submit", {{"type", "model"}, {"source", "escape/passwd"}}),
       -32005},
      {"missing file", request("object.submit", {{"type", "cloud"}, {"path", "nothing.pcd"}}),
       -32005},
      {"a sweep too large to plan (16 objects × 64 poses × 1000 points × 36 angles)",
       request("sweep.start",
               {{"objects", json(std::vector<json>(16, {{"object", can},
                                                        {"poses", std::vector<json>(64, {0, 0, 0})},
                                                        {"points_per_pose", 1000}}))},
                {"angles_deg", std::vector<double>(36, 10.0)}}),
       -32003},
      {"two sources for a mesh's vertices",
       request("object.submit",
               {{"type", "mesh"},
                {"vertices", {0, 0, 0, 1, 0, 0, 0, 1, 0}},
                {"vertices_base64", proto::encode_float32(std::vector<float>{0, 0, 0})},
                {"triangles", {0, 1, 2}}}),
       -32602},
      {"points and a cloud file",
       request("object.submit", {{"type", "cloud"}, {"path", "huge.pcd"}, {"points", {0, 0, 0}}}),
       -32602},
      {"a sphere with a box's size",
       request("object.submit", {{"type", "primitive"},
                                 {"shape", "sphere"},
                                 {"radius_m", 0.05},
                                 {"size_m", {0.1, 0.1, 0.1}}}),
       -32602},
      {"a model with points",
       request("object.submit", {{"type", "model"}, {"source", "can"}, {"points", {0, 0, 0}}}),
       -32602},
      {"solver iterations past 32 bits",
       request("sweep.start", {{"objects", {{{"object", can}, {"points_per_pose", 1}}}},
                               {"physics", {{"solver_iterations", std::int64_t{4294967297}}}}}),
       -32602},
      {"a header over the point limit",
       request("object.submit", {{"type", "cloud"}, {"path", "huge.ply"}}), -32003},
      {"a header declaring more points than the file holds",
       request("object.submit", {{"type", "cloud"}, {"path", "huge.pcd"}}), -32602},
      {"a folder without a model",
       request("object.submit", {{"type", "model"}, {"source", "models"}}), -32602},
      {"triangle index out of range",
       request("object.submit", {{"type", "mesh"},
                                 {"vertices", {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}},
                                 {"triangles", {0, 1, 9}}}),
       -32602},
      {"NaN in base64 points",
       request("object.submit",
               {{"type", "cloud"}, {"points_base64", proto::encode_float32(nan_points)}}),
       -32602},
      {"bad base64", request("object.submit", {{"type", "cloud"}, {"points_base64", "@@@@"}}),
       -32602},
      {"points not triples",
       request("object.submit", {{"type", "cloud"}, {"points", {0, 1, 2, 3}}}), -32602},
      {"negative box",
       request("object.submit",
               {{"type", "primitive"}, {"shape", "box"}, {"size_m", {0.1, -0.1, 0.1}}}),
       -32602},
      {"zero radius",
       request("object.submit", {{"type", "primitive"}, {"shape", "sphere"}, {"radius_m", 0}}),
       -32602},
      {"absurd mass",
       request("object.submit",
               {{"type", "primitive"}, {"shape", "sphere"}, {"radius_m", 0.05}, {"mass_kg", 1e9}}),
       -32602},
      {"descriptor of a mesh", request("descriptor.compute", {{"object", can}, {"points", {0}}}),
       -32602},
      {"descriptor radius too large",
       request("descriptor.compute", {{"object", cloud}, {"points", {0}}, {"radius_m", 5}}),
       -32602},
      {"points and coordinates",
       request("descriptor.compute",
               {{"object", cloud}, {"points", {0}}, {"coordinates", {0, 0, 0}}}),
       -32602},
      {"point out of range",
       request("descriptor.compute", {{"object", cloud}, {"points", {99999999}}}), -32602},
      {"roll past a turn",
       request("descriptor.compute",
               {{"object", cloud}, {"points", {0}}, {"angles_deg", {0, 400}}}),
       -32602},
      {"sweep roll past a turn",
       request("sweep.start", {{"objects", {{{"object", can}}}}, {"angles_deg", {-361}}}), -32602},
      {"planner roll past a turn",
       request(
           "grasp.plan",
           {{"model", "job-1/4_dch"}, {"object", cloud}, {"points", {0}}, {"angles_deg", {720}}}),
       -32602},
      {"negative point", request("descriptor.compute", {{"object", cloud}, {"points", {-1}}}),
       -32602},
      {"unknown method name",
       request("descriptor.compute", {{"object", cloud}, {"points", {0}}, {"method", "sift"}}),
       -32602},
      {"effector frame without axes",
       request("descriptor.compute", {{"object", cloud}, {"points", {0}}, {"frame", "effector"}}),
       -32602},
      {"output outside the data directory",
       request("descriptor.compute", {{"object", cloud}, {"points", {0}}, {"output", "../x.npy"}}),
       -32005},
      {"output in a missing folder",
       request("descriptor.compute",
               {{"object", cloud}, {"points", {0}}, {"output", "none/x.npy"}}),
       -32005},
      {"output with an unknown format",
       request("descriptor.compute", {{"object", cloud}, {"points", {0}}, {"output", "x.txt"}}),
       -32602},
      {"output over a symlink",
       request("descriptor.compute",
               {{"object", cloud}, {"points", {0}}, {"output", "escape.npy"}}),
       -32005},
      {"infinite coordinates",
       request("descriptor.compute", {{"object", cloud}, {"coordinates", {1e300, 0, 0}}}), -32602},
      {"descriptor angle out of range",
       request("descriptor.compute", {{"object", cloud}, {"points", {0}}, {"angles_deg", {720}}}),
       -32602},
      {"infinite pose",
       request("cloud.capture", {{"object", can}, {"pose", {0, 0, 0, 1e300, 0, 0}}}), -32602},
      {"camera far away", request("cloud.capture", {{"object", can}, {"camera", {1e300, 0, 0}}}),
       -32602},
      {"camera at the aim point",
       request("cloud.capture",
               {{"object", can}, {"camera", {0, 0, 1.05}}, {"look_at", {0, 0, 1.05}}}),
       -32602},
      {"sweep angle out of range",
       request("sweep.start", {{"objects", {{{"object", can}}}}, {"angles_deg", {1e300}}}), -32602},
      {"huge grasp-point count",
       request("sweep.start", {{"objects", {{{"object", can}, {"points_per_pose", 1e12}}}}}),
       -32602},
      {"capture of a cloud", request("cloud.capture", {{"object", cloud}}), -32602},
      {"unknown crop", request("cloud.capture", {{"object", can}, {"crop", "table"}}), -32602},
      {"plane crop without a table",
       request("cloud.capture", {{"object", can}, {"crop", "drop_plane"}, {"table", false}}),
       -32602},
      {"huge image", request("cloud.capture", {{"object", can}, {"width", 1000000}}), -32602},
      {"sweep without objects", request("sweep.start", json::object()), -32602},
      {"sweep of a missing object",
       request("sweep.start", {{"objects", {{{"object", "obj-404"}}}}}), -32002},
      {"sweep of a cloud", request("sweep.start", {{"objects", {{{"object", cloud}}}}}), -32602},
      {"unknown physics parameter",
       request("sweep.start", {{"objects", {{{"object", can}}}}, {"physics", {{"warp", 9}}}}),
       -32602},
      {"time step out of range",
       request("sweep.start",
               {{"objects", {{{"object", can}}}}, {"physics", {{"time_step_s", 10}}}}),
       -32602},
      {"paper with angles", request("sweep.start", {{"paper", true}, {"angles_deg", {0, 90}}}),
       -32602},
      {"object set without paper",
       request("sweep.start", {{"objects", {{{"object", can}}}}, {"object_set", "gazebo"}}),
       -32602},
      {"solver iterations past int",
       request("sweep.start", {{"objects", {{{"object", can}}}},
                               {"physics", {{"solver_iterations", std::int64_t{4294967297}}}}}),
       -32602},
      {"fractional solver iterations",
       request("sweep.start",
               {{"objects", {{{"object", can}}}}, {"physics", {{"solver_iterations", 1.5}}}}),
       -32602},
      {"unknown success model",
       request("sweep.start",
               {{"objects", {{{"object", can}}}}, {"physics", {{"success_model", "magic"}}}}),
       -32602},
      {"flag as a number",
       request("sweep.start", {{"objects", {{{"object", can}}}}, {"physics", {{"shake", 1}}}}),
       -32602},
      {"bad pose", request("sweep.start", {{"objects", {{{"object", can}, {"poses", {{1, 2}}}}}}}),
       -32602},
      {"client key reused",
       request("sweep.start",
               {{"objects", {{{"object", can}, {"points_per_pose", 2}}}}, {"client_key", "k1"}}),
       -32004},
      {"unknown job", request("job.status", {{"job", "job-404"}}), -32002},
      {"job id garbage", request("job.cancel", {{"job", "../../job-1"}}), -32002},
      {"zero page", request("job.results", {{"job", "job-1"}, {"limit", 0}}), -32602},
      {"negative offset", request("job.results", {{"job", "job-1"}, {"offset", -5}}), -32602},
      {"bad state filter", request("job.list", {{"state", "exploded"}}), -32602},
  };
  ASSERT_GE(cases.size(), 30u);
  for (const Case& k : cases) {
    c.send_line(k.line);
    const json response = json::parse(c.read_line());
    ASSERT_TRUE(response.contains("error")) << k.what << ": " << response.dump();
    EXPECT_EQ(response["error"]["code"], k.code) << k.what << ": " << response.dump();
    EXPECT_FALSE(response["error"]["message"].get<std::string>().empty()) << k.what;
  }
  // Nothing changed, and the same connection still works.
  EXPECT_EQ(c.call("object.list"), objects_before);
  EXPECT_EQ(c.call("job.list")["jobs"].size(), jobs_before["jobs"].size());
  EXPECT_EQ(c.call("server.health")["status"], "ok");
  EXPECT_TRUE(server.running());
}

TEST(Hostile, OversizedLineClosesOnlyThatConnection) {
  ServerProcess server(make_temp_dir("oversize"), {"--max-message-bytes", "4096"});
  auto bystander = server.connect();
  auto c = server.connect(10.0);
  c.send_line(request("server.info", {{"padding", std::string(10000, 'x')}}));
  const json response = json::parse(c.read_line());
  EXPECT_EQ(response["error"]["code"], -32007);
  EXPECT_THROW(c.read_line(), client::ConnectionError);  // closed by the server
  EXPECT_EQ(bystander.call("server.health")["status"], "ok");
  EXPECT_EQ(server.connect().call("server.health")["status"], "ok");
}

TEST(Hostile, ConnectionLimit) {
  ServerProcess server(make_temp_dir("connlimit"), {"--max-connections", "2"});
  auto a = server.connect();
  auto b = server.connect();
  a.call("server.health");
  b.call("server.health");
  auto refused = server.connect(10.0);
  try {
    refused.call("server.health");
    ADD_FAILURE() << "a third connection was served";
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::limit_exceeded);
  }
  EXPECT_EQ(a.call("server.health")["connections"], 2);
}

TEST(Hostile, TokenIsRequiredWhenConfigured) {
  ServerProcess server(make_temp_dir("token"), {"--token", "correct-horse-battery-staple"});
  auto c = server.connect();
  try {
    c.call("server.info");
    ADD_FAILURE() << "served without the token";
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::unauthorized);
  }
  try {
    c.call("session.auth", {{"token", "guess"}});
    ADD_FAILURE() << "accepted a wrong token";
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::unauthorized);
  }
  EXPECT_EQ(c.call("session.auth", {{"token", "correct-horse-battery-staple"}})["authenticated"],
            true);
  EXPECT_EQ(c.call("server.info")["auth_required"], true);
  // Guessing: the third wrong token closes the connection.
  auto guesser = server.connect(10.0);
  for (int i = 0; i < 3; ++i)
    EXPECT_THROW(guesser.call("session.auth", {{"token", "guess"}}), proto::RpcError);
  EXPECT_THROW(guesser.call("server.health"), client::ConnectionError);
  EXPECT_EQ(c.call("server.health")["status"], "ok");
}

TEST(Hostile, RequestsInProgressPerConnectionAreLimited) {
  ServerProcess server(make_temp_dir("pending"), {"--max-pending", "2", "--workers", "1"});
  auto c = server.connect();
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  // Eight captures pipelined without waiting: at most two may be in progress at once.
  for (int i = 0; i < 8; ++i)
    c.send_line(json{{"jsonrpc", "2.0"},
                     {"id", i},
                     {"method", "cloud.capture"},
                     {"params", {{"object", can}, {"store", false}}}}
                    .dump());
  int refused = 0, served = 0;
  for (int i = 0; i < 8; ++i) {
    const json r = json::parse(c.read_line());
    if (r.contains("error")) {
      EXPECT_EQ(r["error"]["code"], -32003);
      ++refused;
    } else {
      ++served;
    }
  }
  EXPECT_GE(refused, 1);
  EXPECT_GE(served, 2);
  EXPECT_EQ(c.call("server.health")["pending_requests"], 0);
}

TEST(Hostile, GraspctlSendsTheToken) {
  ServerProcess server(make_temp_dir("ctl-token"), {"--token", "correct-horse-battery-staple"});
  const std::string ctl = std::string(GRASPCTL_BINARY) + " --connect " + server.endpoint() + " ";
  EXPECT_EQ(run_command(ctl + "health 2>/dev/null").first, 1);  // -32001
  EXPECT_EQ(run_command(ctl + "--token correct-horse-battery-staple health").first, 0);
  EXPECT_EQ(run_command("GRASPD_TOKEN=correct-horse-battery-staple " + ctl + "health").first, 0);
}

// graspctl's mistakes are answered before anything is sent: the valid commands, the nearest
// flag.
TEST(Hostile, GraspctlNamesTheValidCommandsAndTheNearestFlag) {
  const std::string ctl = std::string(GRASPCTL_BINARY) + " --connect 127.0.0.1:1 ";
  const auto [code, out] = run_command(ctl + "job frob 2>&1");
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("'frob' is not a command of job ("), std::string::npos) << out;
  const auto [flag_code, flag_out] = run_command(ctl + "benchmark --top-kk 2 2>&1");
  EXPECT_EQ(flag_code, 2);
  EXPECT_NE(flag_out.find("--top-kk: did you mean --top-k?"), std::string::npos) << flag_out;
}

TEST(Hostile, OneServerPerDataDirectory) {
  ServerProcess first(make_temp_dir("twice"));
  const auto [rc, out] = run_command(std::string(GRASPD_BINARY) + " serve --data-dir " +
                                     first.data_dir() + " --port 0 2>&1");
  EXPECT_EQ(rc, 1);
  EXPECT_NE(out.find("in use by another graspd (pid " + std::to_string(first.pid()) + ")"),
            std::string::npos)
      << out;
  EXPECT_EQ(first.connect().call("server.health")["status"], "ok");
}

TEST(Hostile, NonLoopbackBindNeedsAToken) {
  const auto [rc, out] = run_command(std::string(GRASPD_BINARY) + " serve --data-dir " +
                                     make_temp_dir("bind") + " --bind 0.0.0.0 --port 0 2>&1");
  EXPECT_EQ(rc, 1);
  EXPECT_NE(out.find("needs --token"), std::string::npos) << out;
}

TEST(Hostile, AServerWithNoEndpointDoesNotStart) {
  const auto [rc, out] = run_command(std::string(GRASPD_BINARY) + " serve --data-dir " +
                                     make_temp_dir("noend") + " --no-tcp --unix-socket none 2>&1");
  EXPECT_EQ(rc, 1);
  EXPECT_NE(out.find("no endpoint"), std::string::npos) << out;
}

TEST(Hostile, TheStoreAndTheEndpointsFileAreTheServersAlone) {
  const std::string dir = make_temp_dir("modes");
  ServerProcess server(dir);
  server.connect().call("object.submit",
                        {{"type", "primitive"}, {"shape", "sphere"}, {"radius_m", 0.03}});
  for (const char* name : {"graspd.db", "server.json"}) {
    const auto perms = std::filesystem::status(dir + "/" + name).permissions();
    EXPECT_EQ(perms & (std::filesystem::perms::group_all | std::filesystem::perms::others_all),
              std::filesystem::perms::none)
        << name;
  }
}

}  // namespace
}  // namespace graspd::testing
