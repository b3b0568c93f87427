// methods_fixture.h — the fixture the method tests share (test_methods*.cpp): one live server
// on an ephemeral port for the suite, a plane cloud whose DCH is known exactly, and the message
// of an invalid-params error.
#pragma once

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

using nlohmann::json;

// A 21 × 21 grid on z = 0 with upward normals: DCH of a plane is known exactly (every band's
// mass in the bin that holds θ = 0).
inline json grid_cloud() {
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
inline std::string error_message(client::RpcClient& c, const std::string& method,
                                 const json& params) {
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
  inline static ServerProcess* server = nullptr;
};

}  // namespace graspd::testing
