// The parameter table: every default inside its range, names unique and snake_case, set_value
// refusing what the range, the type or the model names refuse.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "physics/simulation/physics_params.h"

namespace graspd {
namespace {

TEST(PhysicsParams, EveryDefaultLiesInItsRangeAndNamesAreUnique) {
  const PhysicsParams defaults;
  std::set<std::string> names;
  for (const PhysicsField& f : physics_fields()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    EXPECT_EQ(std::string(f.name).find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_"),
              std::string::npos)
        << f.name;
    const double v = get_value(defaults, f);
    EXPECT_GE(v, f.min) << f.name;
    EXPECT_LE(v, f.max) << f.name;
    EXPECT_EQ(find_physics_field(f.name), &f);
  }
  EXPECT_EQ(find_physics_field("warp_drive"), nullptr);
  EXPECT_NO_THROW(validate(defaults));
  // The paper's check: reorientation on, no shake, the grasp fix.
  EXPECT_TRUE(defaults.reorient);
  EXPECT_FALSE(defaults.shake);
  EXPECT_EQ(defaults.success_model, SuccessModel::grasp_fix);  // the paper's, everywhere
}

TEST(PhysicsParams, SetValueChecksRangeTypeAndModel) {
  PhysicsParams p;
  set_value(p, *find_physics_field("time_step_s"), 0.002);
  EXPECT_EQ(p.time_step_s, 0.002);
  EXPECT_THROW(set_value(p, *find_physics_field("time_step_s"), 10.0), std::invalid_argument);
  EXPECT_THROW(set_value(p, *find_physics_field("solver_iterations"), 4294967297.0),
               std::invalid_argument);
  EXPECT_THROW(set_value(p, *find_physics_field("solver_iterations"), 1.5), std::invalid_argument);
  set_value(p, *find_physics_field("solver_iterations"), 100);
  EXPECT_EQ(p.solver_iterations, 100);
  set_value(p, *find_physics_field("shake"), 1);
  EXPECT_TRUE(p.shake);
  set_value(p, *find_physics_field("success_model"), 1);
  EXPECT_EQ(p.success_model, SuccessModel::grasp_fix);
  EXPECT_EQ(parse_success_model("hold"), SuccessModel::hold);
  EXPECT_THROW(parse_success_model("magic"), std::invalid_argument);
  EXPECT_THROW(set_value(p, *find_physics_field("gravity_mps2"), std::nan("")),
               std::invalid_argument);
  p.grasp_depth_m = 0.06;  // past the 5 cm fingers
  EXPECT_THROW(validate(p), std::invalid_argument);
}

}  // namespace
}  // namespace graspd

namespace graspd {
namespace {

TEST(PhysicsParams, OverridesThatChangeNoOutcomeAreNamed) {
  PhysicsParams hold;  // no shake, reorient, no reach check
  hold.success_model = SuccessModel::hold;
  EXPECT_TRUE(inert_physics_notes(hold, {"time_step_s", "finger_force_n"}).empty());
  const auto notes = inert_physics_notes(
      hold, {"shake_time_s", "grasp_fix_time_s", "reach_m", "time_step_s", "shake"});
  ASSERT_EQ(notes.size(), 3u);  // shake given as false: off, as by default, so no note
  EXPECT_EQ(notes[0].rfind("shake_time_s changes no outcome", 0), 0u);
  EXPECT_EQ(notes[1].rfind("grasp_fix_time_s changes no outcome", 0), 0u);
  EXPECT_EQ(notes[2].rfind("reach_m changes no outcome", 0), 0u);

  PhysicsParams fixed;
  fixed.success_model = SuccessModel::grasp_fix;
  fixed.shake = true;
  fixed.reorient = false;
  const auto under_fix = inert_physics_notes(
      fixed, {"shake", "shake_time_s", "grasp_fix_time_s", "reorient_speed_dps"});
  ASSERT_EQ(under_fix.size(), 2u);
  EXPECT_EQ(under_fix[0].rfind("reorient_speed_dps changes no outcome", 0), 0u);
  EXPECT_NE(under_fix[1].find("under success_model grasp_fix"), std::string::npos);

  PhysicsParams every_step;
  every_step.skip_free_motion = false;
  const auto margin = inert_physics_notes(every_step, {"free_motion_margin_m"});
  ASSERT_EQ(margin.size(), 1u);
  EXPECT_EQ(margin[0].rfind("free_motion_margin_m changes no outcome", 0), 0u);
  EXPECT_TRUE(inert_physics_notes(PhysicsParams{}, {"free_motion_margin_m"}).empty());
}

}  // namespace
}  // namespace graspd
