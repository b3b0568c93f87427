// test_grasp_record_json.cpp — a grasp record through its JSON and back: every outcome reason
// the simulation can write is read back (records files and the server's stored results are read
// by name), and an unknown one is refused.
#include <gtest/gtest.h>

#include "server/experiment/grasp_record_json.h"

namespace graspd {
namespace {

GraspRecord record_with(GraspReason reason) {
  GraspRecord r;
  r.object = "box";
  r.point = Eigen::Vector3f(0.01f, 0.02f, 0.03f);
  r.normal = Eigen::Vector3f::UnitZ();
  r.roll_deg = 45.0;
  r.reason = reason;
  r.outcome = reason == GraspReason::none ? GraspOutcome::success : GraspOutcome::failed;
  return r;
}

TEST(GraspRecordJson, EveryReasonIsReadBackByName) {
  for (int v = 0; v <= static_cast<int>(kLastGraspReason); ++v) {
    const auto reason = static_cast<GraspReason>(v);
    const nlohmann::json written = to_json(record_with(reason), RecordContext{});
    EXPECT_EQ(written["reason"], to_string(reason));
    const GraspRecord read = record_from_json(written);
    EXPECT_EQ(read.reason, reason) << to_string(reason);
    EXPECT_EQ(read.outcome, record_with(reason).outcome) << to_string(reason);
  }
  nlohmann::json unknown = to_json(record_with(GraspReason::none), RecordContext{});
  unknown["reason"] = "teleported";
  EXPECT_THROW(outcome_of(unknown), std::invalid_argument);
}

}  // namespace
}  // namespace graspd
