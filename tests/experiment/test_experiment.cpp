// test_experiment.cpp — the learning experiment on plans built by hand: the per-attempt features
// (DCH's effector-frame convention, the rotation-invariant baselines, the roll rows) and
// run_experiment's selection of attempts, folds and scores, and its grid searches run as shards.
#include <gtest/gtest.h>

#include <cmath>

#include "../core/synthetic_clouds.h"
#include "core/features/dch.h"
#include "server/experiment/attempt_features.h"
#include "server/experiment/grasp_experiment.h"
#include "server/experiment/search_shard.h"

namespace graspd {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A cylinder of radius 4 cm along y, its points moved by up to 20 µm: on an exact grid whole
// rows of points sit exactly on a band's boundary, where two equal formulas may round apart.
std::shared_ptr<const PointCloud> jittered_cylinder() {
  PointCloud cloud = test::cylinder_y(0.04f, 0.1f, 90, 80);
  std::uint64_t state = 12345;
  for (Eigen::Index i = 0; i < cloud.points.size(); ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    cloud.points(i) +=
        static_cast<float>((static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5) * 4e-5);
  }
  return std::make_shared<const PointCloud>(std::move(cloud));
}

// One pose per object: the cylinder, sensed all round, grasp points spread over its middle,
// each tried at every roll.
SweepPlan cylinder_plan(const std::vector<std::string>& objects, const std::vector<double>& rolls,
                        int points_per_pose) {
  SweepPlan plan;
  const auto cloud = jittered_cylinder();
  for (std::size_t o = 0; o < objects.size(); ++o) {
    PlannedPose pose;
    pose.object = objects[o];
    pose.pose_name = "lying";
    pose.cloud = cloud;
    plan.poses.push_back(pose);
    for (int g = 0; g < points_per_pose; ++g) {
      // Around the cylinder, away from its ends.
      const std::uint32_t index =
          static_cast<std::uint32_t>((g * 7 % 90) * 80 + 30 + (g * 3 + static_cast<int>(o)) % 20);
      for (const double roll : rolls) {
        GraspInput in;
        in.point = cloud->points.col(index);
        in.normal = cloud->normals.col(index);
        in.roll_deg = roll;
        in.grasp_point = g;
        in.cloud_index = index;
        plan.attempts.push_back(in);
        plan.attempt_pose.push_back(o);
      }
    }
  }
  return plan;
}

TEST(AttemptFeatures, DchIsTheGlobalFrameDchAtMinusTheRoll) {
  const SweepPlan plan = cylinder_plan({"can"}, {0.0, 36.0, 72.0, 108.0, 144.0}, 6);
  const DescriptorSet ours = attempt_features(plan, "dch");
  ASSERT_EQ(ours.values.rows(), 72);
  const PointCloud& cloud = *plan.poses[0].cloud;
  for (std::size_t a = 0; a < plan.attempts.size(); ++a) {
    const GraspInput& in = plan.attempts[a];
    DchParams global = dch_preset("schulz2017-grasp");
    global.frame.kind = FrameKind::global;
    global.frame.global_axis = effector_axes(in.normal, 0.0).col(2);
    const DescriptorQuery query{in.cloud_index, static_cast<float>(-in.roll_deg * kPi / 180.0), {}};
    const DescriptorSet reference = compute_dch(cloud, {&query, 1}, global);
    ASSERT_EQ(ours.status[a], DescriptorStatus::ok);
    EXPECT_LT((ours.values.col(static_cast<Eigen::Index>(a)) - reference.values.col(0))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6f)
        << "attempt " << a << " at roll " << in.roll_deg;
  }
}

TEST(AttemptFeatures, TheReferenceAxisIsTheGrippersZAndRollsChangeOnlyDch) {
  const SweepPlan plan = cylinder_plan({"can"}, {0.0, 90.0}, 3);
  for (const GraspInput& in : plan.attempts) {
    const Eigen::Matrix3f axes = effector_axes(in.normal, in.roll_deg);
    EXPECT_TRUE(effector_reference_axis(in.normal, in.roll_deg).isApprox(axes.col(2)));
    EXPECT_NEAR(axes.col(0).dot(-in.normal), 1.0f, 1e-5f);  // approach along −n
  }
  // On a cylinder, along the axis and around it differ: DCH at 0° and 90° differ, the
  // rotation-invariant baselines do not.
  for (const std::string row : {"dch", "fpfh", "spin", "roll"}) {
    const DescriptorSet f = attempt_features(plan, row);
    const double change = (f.values.col(0) - f.values.col(1)).cwiseAbs().maxCoeff();
    if (row == "dch" || row == "roll")
      EXPECT_GT(change, 0.1) << row;
    else
      EXPECT_EQ(change, 0.0) << row;
  }
  const DescriptorSet with_roll = attempt_features(plan, "fpfh+roll");
  EXPECT_EQ(with_roll.values.rows(), 35);
  EXPECT_FLOAT_EQ(with_roll.values(34, 1), -1.0f);  // cos 2α at 90°
  EXPECT_THROW(attempt_features(plan, "sift"), std::invalid_argument);
}

// Success when the fingers close along the cylinder's axis (the band at 90° runs along y): a
// rule that the roll and DCH can learn and a rotation-invariant descriptor cannot.
std::vector<GraspRecord> records_by_rule(const SweepPlan& plan) {
  std::vector<GraspRecord> records;
  for (std::size_t a = 0; a < plan.attempts.size(); ++a) {
    const GraspInput& in = plan.attempts[a];
    GraspRecord r;
    r.object = plan.poses[plan.attempt_pose[a]].object;
    r.roll_deg = in.roll_deg;
    r.grasp_point = in.grasp_point;
    const double closing_along_axis = std::abs(effector_axes(in.normal, in.roll_deg).col(1).y());
    r.outcome = closing_along_axis > 0.7 ? GraspOutcome::success : GraspOutcome::failed;
    if (in.grasp_point == 0) r.outcome = GraspOutcome::unfeasible;
    records.push_back(r);
  }
  return records;
}

// The paper's two angle sets on three cylinder "objects" of 12 points each, labelled by the rule.
std::vector<AngleSetData> roll_rule_data() {
  std::vector<AngleSetData> data;
  for (const auto& [name, rolls] :
       {std::pair<AngleSet, std::vector<double>>{AngleSet::four, {0, 45, 90, 135}},
        {AngleSet::five, {0, 36, 72, 108, 144}}}) {
    AngleSetData set{name, cylinder_plan({"can", "drill", "hammer"}, rolls, 12), {}};
    set.records = records_by_rule(set.plan);
    data.push_back(std::move(set));
  }
  return data;
}

TEST(Experiment, LearnsARollRuleOnHeldOutObjectsAndLeavesUnfeasibleOut) {
  const std::vector<AngleSetData> data = roll_rule_data();
  ExperimentOptions options;
  options.rows = {"dch", "fpfh", "roll"};
  options.bootstrap_resamples = 200;
  ExperimentCache cache;
  const std::vector<ExperimentResult> results =
      run_experiments(data, paper_experiments(), options, cache);
  ASSERT_EQ(results.size(), 4u);
  for (const ExperimentResult& result : results) {
    const std::size_t rolls = result.spec.train_angles == AngleSet::four ? 4 : 5;
    const std::size_t test_rolls = result.spec.test_angles == AngleSet::four ? 4 : 5;
    for (const RowResult& row : result.rows) {
      // 12 points on each of two training objects, point 0 unfeasible.
      EXPECT_EQ(row.n_train, 2 * 11 * rolls);
      EXPECT_EQ(row.n_test, 11 * test_rolls);
      EXPECT_EQ(row.test_scores.size(), row.n_test);
      EXPECT_LE(row.auc_ci.lower, row.roc.auc);
      EXPECT_GE(row.auc_ci.upper, row.roc.auc);
      if (row.row == "fpfh")
        EXPECT_LT(row.roc.auc, 0.8) << result.spec.name;  // it cannot see the roll
      else
        EXPECT_GT(row.roc.auc, 0.9) << result.spec.name << ' ' << row.row;
    }
  }
  // The same inputs give the same numbers.
  ExperimentCache again;
  const auto repeat = run_experiments(data, {paper_experiments()[2]}, options, again);
  EXPECT_EQ(repeat[0].rows[0].test_scores, results[2].rows[0].test_scores);
}

TEST(Experiment, AMissingAngleSetOrOneClassIsAClearError) {
  AngleSetData set{AngleSet::four, cylinder_plan({"can", "hammer"}, {0, 90}, 6), {}};
  set.records = records_by_rule(set.plan);
  ExperimentOptions options;
  options.rows = {"roll"};
  options.train_objects = {"can"};
  ExperimentCache cache;
  EXPECT_THROW(run_experiments({set}, {{"4→5", AngleSet::four, AngleSet::five}}, options, cache),
               std::invalid_argument);
  for (GraspRecord& r : set.records)
    if (r.outcome == GraspOutcome::success) r.outcome = GraspOutcome::failed;
  EXPECT_THROW(run_experiments({set}, {{"4→4", AngleSet::four, AngleSet::four}}, options, cache),
               std::invalid_argument);
}

TEST(SearchShard, ThreeShardsCombineIntoTheUnshardedResultsAndGapsAreRefused) {
  const std::vector<AngleSetData> data = roll_rule_data();
  ExperimentOptions options;
  options.rows = {"roll", "dch"};
  options.bootstrap_resamples = 50;
  ExperimentCache whole_cache;
  const auto whole = run_experiments(data, paper_experiments(), options, whole_cache);

  std::vector<SearchScores> scores;
  std::size_t scored = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    ExperimentCache shard_cache;  // as on another machine
    for (SearchScores& s :
         score_search_shard(data, paper_experiments(), options, shard_cache, SweepShard{i, 3})) {
      scored += s.tasks.size();
      scores.push_back(std::move(s));
    }
  }
  ASSERT_EQ(scores.size(), 3u * 4u);  // per shard: angle sets 4 and 5 × two rows
  EXPECT_EQ(scored, 4u * scores.front().size.tasks());
  ExperimentCache combined_cache;
  use_search_scores(data, paper_experiments(), options, combined_cache, scores);
  const auto combined = run_experiments(data, paper_experiments(), options, combined_cache);
  for (std::size_t e = 0; e < whole.size(); ++e)
    for (std::size_t r = 0; r < whole[e].rows.size(); ++r) {
      const RowResult& a = whole[e].rows[r];
      const RowResult& b = combined[e].rows[r];
      EXPECT_EQ(a.test_scores, b.test_scores) << whole[e].spec.name << ' ' << a.row;
      EXPECT_EQ(a.search.best.mean_auc, b.search.best.mean_auc);
      for (std::size_t c = 0; c < a.search.cells.size(); ++c)
        EXPECT_EQ(a.search.cells[c].mean_auc, b.search.cells[c].mean_auc);
    }

  const auto refused = [&](std::vector<SearchScores> given, const std::string& words) {
    ExperimentCache cache;
    try {
      use_search_scores(data, paper_experiments(), options, cache, given);
      ADD_FAILURE() << "accepted scores that should say: " << words;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  std::vector<SearchScores> gap = scores;
  gap.pop_back();  // shard 2's last search
  refused(gap, "a grid shard is missing");
  std::vector<SearchScores> twice = scores;
  twice.push_back(scores.front());
  refused(twice, "given twice");
  std::vector<SearchScores> other = scores;
  other.front().row = "shot";
  refused(other, "which these experiments do not run");
  options.search.folds = 5;  // the shards' sizes are now another search's
  refused(scores, "they come from other records or options");
}

}  // namespace
}  // namespace graspd
