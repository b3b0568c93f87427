// svm_classifier.cpp — libsvm C-SVC training, our own RBF decision values, and the model text.
#include "core/learning/svm_classifier.h"

#include <libsvm/svm.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace graspd {
namespace {

void quiet(const char*) {}

// libsvm's progress printer is a process-wide pointer: set it once, before any training.
void silence_libsvm() {
  static std::once_flag once;
  std::call_once(once, [] { svm_set_print_string_function(&quiet); });
}

// libsvm's sparse rows over one contiguous node array (zeros left out, as libsvm expects).
struct LibsvmProblem {
  std::vector<svm_node> nodes;
  std::vector<svm_node*> rows;
  std::vector<double> targets;
  svm_problem problem{};
};

std::vector<svm_node> sparse_row(const Eigen::VectorXd& column) {
  std::vector<svm_node> row;
  for (Eigen::Index r = 0; r < column.size(); ++r)
    if (column[r] != 0.0) row.push_back({static_cast<int>(r) + 1, column[r]});
  row.push_back({-1, 0.0});
  return row;
}

void make_problem(const Eigen::MatrixXd& scaled, const std::vector<std::uint8_t>& labels,
                  LibsvmProblem& out) {
  std::vector<std::size_t> starts;
  for (Eigen::Index i = 0; i < scaled.cols(); ++i) {
    starts.push_back(out.nodes.size());
    const std::vector<svm_node> row = sparse_row(scaled.col(i));
    out.nodes.insert(out.nodes.end(), row.begin(), row.end());
  }
  for (std::size_t i = 0; i < starts.size(); ++i) {
    out.rows.push_back(out.nodes.data() + starts[i]);
    out.targets.push_back(labels[i] == 1 ? 1.0 : -1.0);
  }
  out.problem.l = static_cast<int>(out.rows.size());
  out.problem.y = out.targets.data();
  out.problem.x = out.rows.data();
}

void check_params(const SvmParams& params) {
  if (!(params.c > 0.0) || !std::isfinite(params.c))
    throw std::invalid_argument("svm: C must be a positive number");
  if (!(params.gamma > 0.0) || !std::isfinite(params.gamma))
    throw std::invalid_argument("svm: gamma must be a positive number");
  if (!(params.tolerance > 0.0) || !(params.cache_mb > 0.0))
    throw std::invalid_argument("svm: tolerance and cache must be positive");
}

// libsvm's parameters for a C-SVC with class weights N / (2·n_class), kept with the arrays
// they point into.
struct LibsvmParameter {
  int weight_labels[2] = {1, -1};
  double weights[2] = {1.0, 1.0};
  svm_parameter p{};

  LibsvmParameter(const SvmParams& params, std::size_t n_total, std::size_t n_success,
                  int kernel_type) {
    const auto n = static_cast<double>(n_total);
    const auto successes = static_cast<double>(n_success);
    weights[0] = n / (2.0 * successes);
    weights[1] = n / (2.0 * (n - successes));
    p.svm_type = C_SVC;
    p.kernel_type = kernel_type;
    p.gamma = params.gamma;
    p.C = params.c;
    p.eps = params.tolerance;
    p.cache_size = params.cache_mb;
    p.shrinking = 1;
    p.probability = 0;
    p.nr_weight = params.balance_classes ? 2 : 0;
    p.weight_label = weight_labels;
    p.weight = weights;
  }
  LibsvmParameter(const LibsvmParameter&) = delete;
};

// Trains with libsvm on `problem` and hands the model to `use` while the problem is alive.
template <typename Use>
void train_libsvm(const svm_problem& problem, const LibsvmParameter& parameter, Use&& use) {
  if (const char* error = svm_check_parameter(&problem, &parameter.p))
    throw std::invalid_argument(std::string("svm: ") + error);
  silence_libsvm();
  svm_model* model = svm_train(&problem, &parameter.p);
  try {
    use(*model);
  } catch (...) {
    svm_free_and_destroy_model(&model);
    throw;
  }
  svm_free_and_destroy_model(&model);
}

// Trains with libsvm and hands the model to `use` while the problem it points into is alive.
template <typename Use>
void with_libsvm_model(const LabelledSet& set, const SvmParams& params,
                       const FeatureScaling& scaling, Use&& use) {
  LibsvmProblem data;
  make_problem(scaling.apply(set.features), set.labels, data);
  const LibsvmParameter parameter(params, set.size(), set.positives(), RBF);
  train_libsvm(data.problem, parameter, std::forward<Use>(use));
}

// Our model from libsvm's: `support_vector(i)` is the i-th support vector, scaled.
template <typename SupportVector>
SvmModel model_of(const svm_model& model, const SvmParams& params, const FeatureScaling& scaling,
                  SupportVector&& support_vector) {
  SvmModel out;
  out.params = params;
  out.scaling = scaling;
  // libsvm's decision value is positive for model.label[0]: make it positive for success.
  const double sign = model.label[0] == 1 ? 1.0 : -1.0;
  out.support_vectors = Eigen::MatrixXd::Zero(scaling.dim(), model.l);
  out.coefficients.resize(model.l);
  for (int i = 0; i < model.l; ++i) {
    out.support_vectors.col(i) = support_vector(i);
    out.coefficients[i] = sign * model.sv_coef[0][i];
  }
  out.rho = sign * model.rho[0];
  return out;
}

// Σ a_r·b_r in index order, as libsvm's Kernel::dot sums the non-zero entries of two sparse
// rows: the zero terms it skips add nothing, so the sum is the same double.
double libsvm_dot(const double* a, const double* b, Eigen::Index dim) {
  double sum = 0;
  for (Eigen::Index r = 0; r < dim; ++r)
    if (a[r] != 0.0 && b[r] != 0.0) sum += a[r] * b[r];
  return sum;
}

void check_training_set(const LabelledSet& set) {
  check_labelled_set(set);
  if (set.size() == 0) throw std::invalid_argument("svm: the training set is empty");
  const std::size_t successes = set.positives();
  if (successes == 0 || successes == set.size())
    throw std::invalid_argument(std::string("svm: the training set has only ") +
                                (successes == 0 ? "failures" : "successes") + " (" +
                                std::to_string(set.size()) + " attempts)");
}

std::string hex(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%a", value);
  return text;
}

}  // namespace

SvmModel train_svm(const LabelledSet& set, const SvmParams& params) {
  check_params(params);
  check_training_set(set);
  const FeatureScaling scaling = fit_feature_scaling(set.features);
  SvmModel out;
  with_libsvm_model(set, params, scaling, [&](const svm_model& model) {
    out = model_of(model, params, scaling, [&](int i) {
      Eigen::VectorXd v = Eigen::VectorXd::Zero(scaling.dim());
      for (const svm_node* node = model.SV[i]; node->index != -1; ++node)
        v(node->index - 1) = node->value;
      return v;
    });
  });
  return out;
}

// Row i: {0, i + 1} (libsvm's serial number), then {j + 1, K(i, j)} for every j, then the end.
struct RbfKernel::Rows {
  std::vector<svm_node> nodes;
  std::vector<svm_node*> rows;
  std::vector<double> targets;
};

RbfKernel::RbfKernel(const LabelledSet& set, double gamma) : gamma_(gamma), rows_(nullptr) {
  SvmParams check;
  check.gamma = gamma;
  check_params(check);
  check_training_set(set);
  scaling_ = fit_feature_scaling(set.features);
  scaled_ = scaling_.apply(set.features);
  labels_ = set.labels;
  successes_ = set.positives();
  const auto n = static_cast<Eigen::Index>(set.size());
  const Eigen::Index dim = scaled_.rows();
  std::vector<double> square(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    square[static_cast<std::size_t>(i)] = libsvm_dot(&scaled_(0, i), &scaled_(0, i), dim);
  auto rows = std::make_unique<Rows>();
  const auto width = static_cast<std::size_t>(n) + 2;
  rows->nodes.resize(static_cast<std::size_t>(n) * width);
  for (Eigen::Index i = 0; i < n; ++i) {
    svm_node* row = rows->nodes.data() + static_cast<std::size_t>(i) * width;
    row[0] = {0, static_cast<double>(i + 1)};
    row[n + 1] = {-1, 0.0};
    rows->rows.push_back(row);
    rows->targets.push_back(labels_[static_cast<std::size_t>(i)] == 1 ? 1.0 : -1.0);
  }
  // libsvm's kernel_rbf, term for term, on the upper triangle, mirrored: K(i, j) and K(j, i)
  // are the same bits (the products, the sums in feature order and sq_i + sq_j all commute).
  // The dot products run over the features in order for several j at once (by_feature holds
  // feature r of every attempt contiguously), each j its own sum: the same operations as
  // libsvm_dot, whose skipped zero terms add nothing (a product with a zero is ±0, and a sum
  // that starts at +0 never becomes −0).
  const Eigen::MatrixXd by_feature = scaled_.transpose();  // n × dim
  std::vector<double> dots(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    std::fill(dots.begin() + i, dots.end(), 0.0);
    for (Eigen::Index r = 0; r < dim; ++r) {
      const double a = scaled_(r, i);
      const double* column = by_feature.col(r).data();
      for (Eigen::Index j = i; j < n; ++j) dots[static_cast<std::size_t>(j)] += a * column[j];
    }
    svm_node* row = rows->rows[static_cast<std::size_t>(i)];
    for (Eigen::Index j = i; j < n; ++j) {
      const double value = std::exp(-gamma * (square[static_cast<std::size_t>(i)] +
                                              square[static_cast<std::size_t>(j)] -
                                              2 * dots[static_cast<std::size_t>(j)]));
      row[j + 1] = {static_cast<int>(j + 1), value};
      rows->rows[static_cast<std::size_t>(j)][i + 1] = {static_cast<int>(i + 1), value};
    }
  }
  rows_ = rows.release();
}

RbfKernel::~RbfKernel() {
  delete rows_;
}

SvmModel RbfKernel::train(const SvmParams& params) const {
  check_params(params);
  if (params.gamma != gamma_)
    throw std::invalid_argument("svm: the kernel was computed for another gamma");
  svm_problem problem{};
  problem.l = static_cast<int>(rows_->rows.size());
  problem.y = rows_->targets.data();
  problem.x = rows_->rows.data();
  const LibsvmParameter parameter(params, labels_.size(), successes_, PRECOMPUTED);
  SvmModel out;
  train_libsvm(problem, parameter, [&](const svm_model& model) {
    out = model_of(model, params, scaling_, [&](int i) -> Eigen::VectorXd {
      return scaled_.col(static_cast<Eigen::Index>(model.SV[i][0].value) - 1);
    });
  });
  return out;
}

Eigen::VectorXd SvmModel::decision_values(const Eigen::MatrixXf& features) const {
  if (!features.allFinite())
    throw std::invalid_argument("svm: a feature to score is NaN or infinite");
  const Eigen::MatrixXd scaled = scaling.apply(features);
  Eigen::VectorXd values(scaled.cols());
  for (Eigen::Index j = 0; j < scaled.cols(); ++j) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < support_vectors.cols(); ++i)
      sum += coefficients[i] *
             std::exp(-params.gamma * (support_vectors.col(i) - scaled.col(j)).squaredNorm());
    values[j] = sum - rho;
  }
  return values;
}

Eigen::VectorXd libsvm_decision_values(const LabelledSet& training, const SvmParams& params,
                                       const Eigen::MatrixXf& features) {
  check_params(params);
  check_training_set(training);
  const FeatureScaling scaling = fit_feature_scaling(training.features);
  const Eigen::MatrixXd scaled = scaling.apply(features);
  Eigen::VectorXd values(scaled.cols());
  with_libsvm_model(training, params, scaling, [&](const svm_model& model) {
    const double sign = model.label[0] == 1 ? 1.0 : -1.0;
    for (Eigen::Index j = 0; j < scaled.cols(); ++j) {
      const std::vector<svm_node> row = sparse_row(scaled.col(j));
      double value = 0.0;
      svm_predict_values(&model, row.data(), &value);
      values[j] = sign * value;
    }
  });
  return values;
}

std::string serialize_svm_model(const SvmModel& model) {
  std::ostringstream out;
  out << "graspd-svm-model 1\n"
      << "dim " << model.dim() << " support_vectors " << model.support_vectors.cols() << "\n"
      << "c " << hex(model.params.c) << " gamma " << hex(model.params.gamma) << " balance "
      << (model.params.balance_classes ? 1 : 0) << " tolerance " << hex(model.params.tolerance)
      << " cache_mb " << hex(model.params.cache_mb) << "\n"
      << "rho " << hex(model.rho) << "\n";
  out << "min";
  for (Eigen::Index r = 0; r < model.dim(); ++r) out << ' ' << hex(model.scaling.minimum[r]);
  out << "\nmax";
  for (Eigen::Index r = 0; r < model.dim(); ++r) out << ' ' << hex(model.scaling.maximum[r]);
  out << "\n";
  for (Eigen::Index i = 0; i < model.support_vectors.cols(); ++i) {
    out << hex(model.coefficients[i]);
    for (Eigen::Index r = 0; r < model.dim(); ++r) out << ' ' << hex(model.support_vectors(r, i));
    out << "\n";
  }
  return out.str();
}

namespace {

class ModelReader {
 public:
  explicit ModelReader(std::string_view text) : in_(std::string(text)) {}
  void expect(const std::string& word) {
    std::string got;
    if (!(in_ >> got) || got != word)
      throw std::invalid_argument("svm model: expected '" + word + "', found '" + got + "'");
  }
  double number(const char* what) {
    std::string token;
    if (!(in_ >> token)) throw std::invalid_argument(std::string("svm model: missing ") + what);
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || !std::isfinite(value))
      throw std::invalid_argument(std::string("svm model: bad ") + what + " '" + token + "'");
    return value;
  }
  Eigen::Index count(const char* what, double limit) {
    const double value = number(what);
    if (value < 0 || value > limit || value != std::floor(value))
      throw std::invalid_argument(std::string("svm model: bad ") + what);
    return static_cast<Eigen::Index>(value);
  }
  bool at_end() {
    std::string rest;
    return !(in_ >> rest);
  }

 private:
  std::istringstream in_;
};

}  // namespace

SvmModel parse_svm_model(std::string_view text) {
  ModelReader in(text);
  in.expect("graspd-svm-model");
  in.expect("1");
  SvmModel model;
  in.expect("dim");
  const Eigen::Index dim = in.count("dim", 1e6);
  in.expect("support_vectors");
  const Eigen::Index n_sv = in.count("support vector count", 1e8);
  if (dim == 0 || static_cast<double>(dim) * static_cast<double>(n_sv) > 1e9)
    throw std::invalid_argument("svm model: implausible size");
  in.expect("c");
  model.params.c = in.number("C");
  in.expect("gamma");
  model.params.gamma = in.number("gamma");
  in.expect("balance");
  model.params.balance_classes = in.count("balance", 1) == 1;
  in.expect("tolerance");
  model.params.tolerance = in.number("tolerance");
  in.expect("cache_mb");
  model.params.cache_mb = in.number("cache_mb");
  check_params(model.params);
  in.expect("rho");
  model.rho = in.number("rho");
  model.scaling.minimum.resize(dim);
  model.scaling.maximum.resize(dim);
  in.expect("min");
  for (Eigen::Index r = 0; r < dim; ++r) model.scaling.minimum[r] = in.number("minimum");
  in.expect("max");
  for (Eigen::Index r = 0; r < dim; ++r) model.scaling.maximum[r] = in.number("maximum");
  model.support_vectors.resize(dim, n_sv);
  model.coefficients.resize(n_sv);
  for (Eigen::Index i = 0; i < n_sv; ++i) {
    model.coefficients[i] = in.number("coefficient");
    for (Eigen::Index r = 0; r < dim; ++r)
      model.support_vectors(r, i) = in.number("support vector value");
  }
  if (!in.at_end()) throw std::invalid_argument("svm model: text after the last support vector");
  return model;
}

}  // namespace graspd
