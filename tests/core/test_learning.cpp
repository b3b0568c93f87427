// test_learning.cpp — the grasp classifier: libsvm training, decision values, model text,
// ROC and AUC, bootstrap intervals, group folds and the cross-validated grid search.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "core/learning/grid_search.h"
#include "core/learning/group_folds.h"
#include "core/learning/roc.h"
#include "core/learning/svm_classifier.h"

namespace graspd {
namespace {

// Two Gaussian clouds in `dim` dimensions, successes shifted by `separation` along every axis;
// `groups_of` attempts in a row share a group.
LabelledSet two_clouds(int n, int dim, double separation, double success_share, std::uint64_t seed,
                       int groups_of = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  LabelledSet set;
  set.features.resize(dim, n);
  for (int i = 0; i < n; ++i) {
    const bool success = unit(rng) < success_share;
    for (int r = 0; r < dim; ++r)
      set.features(r, i) = static_cast<float>(noise(rng) + (success ? separation : 0.0));
    set.labels.push_back(success ? 1 : 0);
    set.groups.push_back(i / groups_of);
  }
  return set;
}

// AUC by its definition: the share of (success, failure) pairs ranked right, ties one half.
double mann_whitney_auc(const Eigen::VectorXd& scores, const std::vector<std::uint8_t>& labels) {
  double right = 0.0, pairs = 0.0;
  for (std::size_t i = 0; i < labels.size(); ++i)
    for (std::size_t j = 0; j < labels.size(); ++j)
      if (labels[i] == 1 && labels[j] == 0) {
        pairs += 1.0;
        const double a = scores[static_cast<Eigen::Index>(i)];
        const double b = scores[static_cast<Eigen::Index>(j)];
        right += a > b ? 1.0 : (a == b ? 0.5 : 0.0);
      }
  return right / pairs;
}

TEST(Svm, SeparatesTwoCloudsAndAgreesWithLibsvmsOwnDecisionValues) {
  const LabelledSet train = two_clouds(200, 5, 1.5, 0.4, 1);
  const LabelledSet test = two_clouds(100, 5, 1.5, 0.4, 2);
  const SvmParams params{.c = 2.5, .gamma = 0.2};
  const SvmModel model = train_svm(train, params);
  EXPECT_GT(model.support_vectors.cols(), 0);
  const Eigen::VectorXd ours = model.decision_values(test.features);
  const Eigen::VectorXd libsvm = libsvm_decision_values(train, params, test.features);
  for (Eigen::Index i = 0; i < ours.size(); ++i) EXPECT_NEAR(ours[i], libsvm[i], 1e-9);
  // Successes rank above failures: well above chance on unseen data.
  EXPECT_GT(roc_curve(ours, test.labels).auc, 0.9);
  EXPECT_GT(metrics_at_threshold(ours, test.labels).accuracy, 0.8);
}

// A kernel computed once gives, at every C, the model libsvm's own RBF training gives: the same
// support vectors, coefficients and ρ to the bit (the grid search shares one per fold and γ).
TEST(Svm, APrecomputedKernelTrainsTheSameModelsBitForBit) {
  LabelledSet train = two_clouds(180, 6, 1.0, 0.4, 21, 2);
  // A constant feature (scaled to 0) and one mostly at its minimum: zeros libsvm's sparse rows
  // leave out.
  for (Eigen::Index i = 0; i < train.features.cols(); ++i) {
    train.features(4, i) = 3.0f;
    train.features(5, i) = i % 5 ? -1.0f : train.features(5, i);
  }
  for (const double gamma : {1e-5 * 15 * 15, 0.2}) {
    const RbfKernel kernel(train, gamma);
    for (const double c : SvmGrid::authors().c_values) {
      const SvmParams params{.c = c, .gamma = gamma};
      EXPECT_EQ(serialize_svm_model(kernel.train(params)),
                serialize_svm_model(train_svm(train, params)))
          << "C " << c << " gamma " << gamma;
    }
  }
  const RbfKernel kernel(train, 0.2);
  EXPECT_THROW(kernel.train({.c = 1.0, .gamma = 0.3}), std::invalid_argument);
  EXPECT_THROW(RbfKernel(train, 0.0), std::invalid_argument);
}

TEST(Svm, SuccessIsPositiveWhicheverLabelComesFirst) {
  LabelledSet train = two_clouds(80, 3, 2.0, 0.5, 3);
  // Put a failure first, then a success first: libsvm flips its sign, ours does not.
  const auto first = [&](std::uint8_t label) {
    LabelledSet s = train;
    const auto it = std::find(s.labels.begin(), s.labels.end(), label);
    const auto k = static_cast<Eigen::Index>(it - s.labels.begin());
    s.features.col(0).swap(s.features.col(k));
    std::swap(s.labels[0], s.labels[static_cast<std::size_t>(k)]);
    return s;
  };
  const LabelledSet test = two_clouds(60, 3, 2.0, 0.5, 4);
  for (const std::uint8_t label : {std::uint8_t{0}, std::uint8_t{1}}) {
    const SvmModel model = train_svm(first(label), {.c = 1.0, .gamma = 0.3});
    EXPECT_GT(roc_curve(model.decision_values(test.features), test.labels).auc, 0.9)
        << "first label " << int(label);
  }
}

TEST(Svm, ClassWeightsLetTheRareClassBeFound) {
  // 10% successes, overlapping clouds: unweighted, the SVM calls almost everything a failure.
  const LabelledSet train = two_clouds(400, 2, 1.0, 0.1, 5);
  const LabelledSet test = two_clouds(400, 2, 1.0, 0.1, 6);
  SvmParams params{.c = 1.0, .gamma = 0.5};
  const double weighted =
      metrics_at_threshold(train_svm(train, params).decision_values(test.features), test.labels)
          .true_positive_rate;
  params.balance_classes = false;
  const double unweighted =
      metrics_at_threshold(train_svm(train, params).decision_values(test.features), test.labels)
          .true_positive_rate;
  EXPECT_GT(weighted, unweighted + 0.2) << weighted << " vs " << unweighted;
}

TEST(Svm, ModelTextLoadsBackBitForBit) {
  const LabelledSet train = two_clouds(120, 4, 1.0, 0.5, 7);
  const SvmModel model = train_svm(train, {.c = 12.5, .gamma = 0.03375});
  const std::string text = serialize_svm_model(model);
  const SvmModel loaded = parse_svm_model(text);
  EXPECT_EQ(serialize_svm_model(loaded), text);
  const LabelledSet test = two_clouds(50, 4, 1.0, 0.5, 8);
  const Eigen::VectorXd a = model.decision_values(test.features);
  const Eigen::VectorXd b = loaded.decision_values(test.features);
  for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
  // Damaged text is refused with a reason, never half-loaded.
  EXPECT_THROW(parse_svm_model(text.substr(0, text.size() / 2)), std::invalid_argument);
  EXPECT_THROW(parse_svm_model("graspd-svm-model 2\n"), std::invalid_argument);
  EXPECT_THROW(parse_svm_model(text + "0x1p+0\n"), std::invalid_argument);
}

TEST(Svm, BadTrainingSetsGetClearErrors) {
  LabelledSet set = two_clouds(20, 3, 1.0, 0.5, 9);
  const auto message = [](const LabelledSet& s) {
    try {
      (void)train_svm(s, {});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(LabelledSet{}).find("empty"), std::string::npos);
  LabelledSet one_class = set;
  std::fill(one_class.labels.begin(), one_class.labels.end(), 0);
  EXPECT_NE(message(one_class).find("only failures"), std::string::npos);
  LabelledSet with_nan = set;
  with_nan.features(1, 4) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(message(with_nan).find("NaN"), std::string::npos);
  LabelledSet short_labels = set;
  short_labels.labels.pop_back();
  EXPECT_NE(message(short_labels).find("labels"), std::string::npos);
  EXPECT_THROW((void)train_svm(set, {.c = -1.0}), std::invalid_argument);
  const SvmModel model = train_svm(set, {});
  EXPECT_THROW((void)model.decision_values(Eigen::MatrixXf::Zero(4, 2)), std::invalid_argument);
}

TEST(LabelledSet, InvalidDescriptorsAreCountedAndLeftOut) {
  LabelledSet set = two_clouds(10, 3, 1.0, 0.5, 10);
  set.features(0, 2) = std::numeric_limits<float>::quiet_NaN();
  set.features(2, 7) = std::numeric_limits<float>::infinity();
  const ValidColumns valid = keep_finite_columns(set);
  EXPECT_EQ(valid.excluded, 2u);
  EXPECT_EQ(valid.set.size(), 8u);
  EXPECT_EQ(valid.kept, (std::vector<std::size_t>{0, 1, 3, 4, 5, 6, 8, 9}));
  EXPECT_NO_THROW(check_labelled_set(valid.set));
}

TEST(Roc, HandComputedCurvesAndTies) {
  // 0.9 and 0.7 are successes: 3 of the 4 (success, failure) pairs are ranked right.
  RocCurve curve = roc_curve(Eigen::Vector4d(0.9, 0.8, 0.7, 0.6), {1, 0, 1, 0});
  EXPECT_DOUBLE_EQ(curve.auc, 0.75);
  ASSERT_EQ(curve.points.size(), 5u);
  EXPECT_DOUBLE_EQ(curve.points[1].true_positive_rate, 0.5);
  EXPECT_DOUBLE_EQ(curve.points[2].false_positive_rate, 0.5);
  EXPECT_DOUBLE_EQ(curve.points[4].true_positive_rate, 1.0);
  EXPECT_FALSE(curve.constant_scores);
  // A success tied with a failure counts one half: (0.5 + 1) / 2.
  curve = roc_curve(Eigen::Vector3d(1.0, 1.0, 0.0), {1, 0, 0});
  EXPECT_DOUBLE_EQ(curve.auc, 0.75);
  EXPECT_EQ(curve.points.size(), 3u);  // one step for the tie
  curve = roc_curve(Eigen::Vector4d::Constant(0.3), {1, 0, 1, 0});
  EXPECT_DOUBLE_EQ(curve.auc, 0.5);
  EXPECT_TRUE(curve.constant_scores);
  EXPECT_THROW(roc_curve(Eigen::Vector2d(1, 2), {1, 1}), std::invalid_argument);
  EXPECT_THROW(roc_curve(Eigen::Vector2d(1, 2), {1}), std::invalid_argument);
}

TEST(Roc, AucIsTheMannWhitneyStatisticWithManyTies) {
  std::mt19937_64 rng(11);
  Eigen::VectorXd scores(300);
  std::vector<std::uint8_t> labels(300);
  for (int i = 0; i < 300; ++i) {
    labels[i] = rng() % 3 == 0;
    scores[i] = static_cast<double>(rng() % 7) + (labels[i] ? 1.0 : 0.0);  // heavy ties
  }
  EXPECT_NEAR(roc_curve(scores, labels).auc, mann_whitney_auc(scores, labels), 1e-12);
}

TEST(Roc, BootstrapIntervalIsSeededAndNarrowsWithMoreData) {
  const auto interval = [](int n, std::uint64_t seed) {
    const LabelledSet set = two_clouds(n, 1, 1.0, 0.5, 12);
    Eigen::VectorXd scores = set.features.row(0).cast<double>().transpose();
    return std::pair(roc_curve(scores, set.labels).auc,
                     bootstrap_auc_interval(scores, set.labels, 500, seed));
  };
  const auto [auc, small] = interval(60, 1);
  EXPECT_LE(small.lower, auc);
  EXPECT_GE(small.upper, auc);
  const auto again = interval(60, 1).second;
  EXPECT_EQ(small.lower, again.lower);
  EXPECT_EQ(small.upper, again.upper);
  const auto large = interval(2000, 1).second;
  EXPECT_LT(large.upper - large.lower, (small.upper - small.lower) / 2.0);
}

// The curve's band comes from the AUC interval's own resamples: the same interval, bounds in
// order, holding the curve itself at (nearly) every rate, and a single point for a perfect ranking.
TEST(Roc, BootstrapBandSharesTheIntervalsResamplesAndHoldsTheCurve) {
  const LabelledSet set = two_clouds(80, 1, 1.0, 0.5, 12);
  const Eigen::VectorXd scores = set.features.row(0).cast<double>().transpose();
  const RocBootstrap boot = bootstrap_roc(scores, set.labels, 500, 3);
  const AucInterval alone = bootstrap_auc_interval(scores, set.labels, 500, 3);
  EXPECT_EQ(boot.auc.lower, alone.lower);
  EXPECT_EQ(boot.auc.upper, alone.upper);
  ASSERT_EQ(boot.band.fpr.size(), 51u);
  EXPECT_EQ(boot.band.fpr.front(), 0.0);
  EXPECT_EQ(boot.band.fpr.back(), 1.0);
  // The curve's own rate at each grid point, by the same interpolation (ties cross diagonally).
  const RocCurve curve = roc_curve(scores, set.labels);
  std::size_t held = 0;
  for (std::size_t g = 0; g < boot.band.fpr.size(); ++g) {
    const double f = boot.band.fpr[g];
    EXPECT_LE(boot.band.tpr_lower[g], boot.band.tpr_upper[g]);
    double tpr = 1.0;
    for (std::size_t i = 1; i < curve.points.size(); ++i) {
      const RocPoint &a = curve.points[i - 1], &b = curve.points[i];
      if (f <= b.false_positive_rate) {
        tpr = b.false_positive_rate > a.false_positive_rate
                  ? a.true_positive_rate + (b.true_positive_rate - a.true_positive_rate) *
                                               (f - a.false_positive_rate) /
                                               (b.false_positive_rate - a.false_positive_rate)
                  : b.true_positive_rate;
        break;
      }
    }
    held += boot.band.tpr_lower[g] <= tpr && tpr <= boot.band.tpr_upper[g];
  }
  EXPECT_GE(held, 48u);
  EXPECT_EQ(boot.band.tpr_upper.back(), 1.0);
  const RocBootstrap again = bootstrap_roc(scores, set.labels, 500, 3);
  EXPECT_EQ(again.band.tpr_lower, boot.band.tpr_lower);
  // A perfect ranking: every resample is perfect, the band is the line TPR = 1.
  const Eigen::VectorXd perfect = (Eigen::VectorXd(4) << 4, 3, 2, 1).finished();
  const RocBootstrap sure = bootstrap_roc(perfect, {1, 1, 0, 0}, 100, 1, 0.95, 5);
  EXPECT_EQ(sure.band.tpr_lower, std::vector<double>(5, 1.0));
  EXPECT_THROW(bootstrap_roc(perfect, {1, 1, 0, 0}, 100, 1, 0.95, 1), std::invalid_argument);
}

TEST(Roc, MetricsAtTheThreshold) {
  const ThresholdMetrics m =
      metrics_at_threshold(Eigen::Vector4d(2.0, -1.0, 0.5, -0.5), {1, 1, 0, 0}, 0.0);
  EXPECT_EQ(m.true_positives, 1u);
  EXPECT_EQ(m.false_negatives, 1u);
  EXPECT_EQ(m.false_positives, 1u);
  EXPECT_EQ(m.true_negatives, 1u);
  EXPECT_DOUBLE_EQ(m.accuracy, 0.5);
  EXPECT_DOUBLE_EQ(m.precision, 0.5);
  EXPECT_DOUBLE_EQ(m.false_positive_rate, 0.5);
}

TEST(GroupFolds, GroupsStayWholeAndEveryFoldHasBothClasses) {
  const LabelledSet set = two_clouds(400, 1, 0.0, 0.3, 13, 4);  // 100 points × 4 rolls
  const GroupFolds folds = stratified_group_folds(set.labels, set.groups, 10, 1);
  EXPECT_EQ(folds.folds, 10);
  std::vector<int> successes(10), sizes(10);
  for (std::size_t i = 0; i < set.size(); ++i) {
    EXPECT_EQ(folds.fold_of[i], folds.fold_of[i - i % 4]) << "group " << set.groups[i] << " split";
    successes[folds.fold_of[i]] += set.labels[i];
    sizes[folds.fold_of[i]] += 1;
  }
  for (int f = 0; f < 10; ++f) {
    EXPECT_GT(successes[f], 0);
    EXPECT_LT(successes[f], sizes[f]);
    EXPECT_NEAR(sizes[f], 40, 8);
  }
  EXPECT_EQ(stratified_group_folds(set.labels, set.groups, 10, 1).fold_of, folds.fold_of);
  EXPECT_NE(stratified_group_folds(set.labels, set.groups, 10, 2).fold_of, folds.fold_of);
}

TEST(GroupFolds, FewGraspPointsMeanFewerFolds) {
  // Successes at three grasp points only: at most three folds can hold one.
  const std::vector<std::uint8_t> labels{1, 0, 1, 0, 1, 0, 0, 0, 0, 0, 0, 0};
  const std::vector<std::int64_t> groups{0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5};
  const GroupFolds folds = stratified_group_folds(labels, groups, 10, 1);
  EXPECT_EQ(folds.folds, 3);
  EXPECT_EQ(folds.requested, 10);
  EXPECT_THROW(stratified_group_folds({1, 1, 0, 0}, {0, 0, 0, 0}, 10, 1), std::invalid_argument);
}

TEST(GridSearch, GroupFoldsStopIdenticalRollsFromInflatingTheScore) {
  // Every grasp point has one random feature vector, repeated at its 4 rolls, and one random
  // outcome: there is nothing to learn. Folds that split points let the SVM recognise the
  // vectors it was trained on; whole-point folds show chance.
  LabelledSet set = two_clouds(60, 4, 0.0, 0.5, 14);
  LabelledSet rolled;
  rolled.features.resize(4, 240);
  for (int i = 0; i < 240; ++i) {
    rolled.features.col(i) = set.features.col(i / 4);
    rolled.labels.push_back(set.labels[static_cast<std::size_t>(i / 4)]);
    rolled.groups.push_back(i / 4);
  }
  GridSearchParams params;
  const double grouped = train_with_grid_search(rolled, params).best.mean_auc;
  for (int i = 0; i < 240; ++i) rolled.groups[static_cast<std::size_t>(i)] = i;
  const double split = train_with_grid_search(rolled, params).best.mean_auc;
  EXPECT_LT(grouped, 0.7);
  EXPECT_GT(split, 0.9);
}

TEST(GridSearch, SameResultForAnyThreadCountAndAWorkingModel) {
  const LabelledSet train = two_clouds(150, 3, 1.2, 0.35, 15, 3);
  GridSearchParams params;
  params.threads = 1;
  const GridSearchResult one = train_with_grid_search(train, params);
  params.threads = 2;
  const GridSearchResult two = train_with_grid_search(train, params);
  ASSERT_EQ(one.cells.size(), 30u);
  for (std::size_t i = 0; i < one.cells.size(); ++i)
    EXPECT_EQ(one.cells[i].mean_auc, two.cells[i].mean_auc);
  EXPECT_EQ(serialize_svm_model(one.model), serialize_svm_model(two.model));
  EXPECT_EQ(one.folds, 10);
  EXPECT_GT(one.best.mean_auc, 0.8);
  const LabelledSet test = two_clouds(200, 3, 1.2, 0.35, 16);
  EXPECT_GT(roc_curve(one.model.decision_values(test.features), test.labels).auc, 0.8);
  EXPECT_EQ(SvmGrid::extended().c_values.size(), 10u);
}

TEST(GridSearch, TasksScoredInPartsFinishAsTheWholeSearch) {
  const LabelledSet train = two_clouds(80, 3, 1.2, 0.35, 17, 3);
  GridSearchParams params;
  const GridSearchResult whole = train_with_grid_search(train, params);
  const GridSearchSize size = grid_search_size(train, params);
  ASSERT_EQ(size.cells, 30u);
  ASSERT_EQ(size.tasks(), 30u * static_cast<std::size_t>(whole.folds));
  std::vector<std::size_t> even, odd;
  for (std::size_t task = 0; task < size.tasks(); ++task) (task % 2 ? odd : even).push_back(task);
  params.threads = 1;
  const auto even_auc = score_grid_tasks(train, params, even);
  const auto odd_auc = score_grid_tasks(train, params, odd);
  std::vector<std::optional<double>> every(size.tasks());
  for (std::size_t k = 0; k < even.size(); ++k) every[even[k]] = even_auc[k];
  for (std::size_t k = 0; k < odd.size(); ++k) every[odd[k]] = odd_auc[k];
  const GridSearchResult parts = finish_grid_search(train, params, every);
  for (std::size_t i = 0; i < whole.cells.size(); ++i)
    EXPECT_EQ(parts.cells[i].mean_auc, whole.cells[i].mean_auc);
  EXPECT_EQ(serialize_svm_model(parts.model), serialize_svm_model(whole.model));

  every.pop_back();
  EXPECT_THROW(finish_grid_search(train, params, every), std::invalid_argument);
  EXPECT_THROW(score_grid_tasks(train, params, {size.tasks()}), std::invalid_argument);
}

}  // namespace
}  // namespace graspd
