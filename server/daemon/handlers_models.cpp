// handlers_models.cpp — model.list and grasp.plan: the classifiers a finished experiment job
// trained (experiment_job.h) and kept in its report directory, and the model as a grasp planner:
// scoring candidate grasps (cloud points × rolls) on a cloud object and returning the best.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/learning/svm_classifier.h"
#include "physics/experiments/attempt_features.h"
#include "server/daemon/cloud_points.h"
#include "server/daemon/dispatcher.h"

namespace graspd::server {
namespace {

using nlohmann::json;
using proto::ErrorCode;
using proto::RpcError;
using proto::throw_invalid_params;

// The outcome record of every succeeded experiment job, oldest first.
std::vector<std::pair<std::string, json>> experiment_outcomes(Services& s) {
  std::vector<std::pair<std::string, json>> out;
  for (const JobStatus& job : s.jobs.list(JobState::succeeded)) {
    if (job.kind != "experiment" || !job.total) continue;
    JobRecords last = s.jobs.results(job.job, *job.total - 1, 1);
    out.emplace_back(job.job, std::move(last.records.at(0).second));
  }
  return out;
}

// {model, job, train_angles, row, dim, c, gamma, cv_auc, file} of one stored model.
json model_entry(const std::string& job, const json& outcome, const std::string& name) {
  const std::size_t cut = name.find('_');
  const std::string train = name.substr(0, cut), row = name.substr(cut + 1);
  json entry = {{"model", job + "/" + name},
                {"job", job},
                {"train_angles", train},
                {"row", row},
                {"file", outcome.value("report_dir", "") + "/models/" + name + ".model"}};
  for (const json& e : outcome["results"]["experiments"])
    if (e["train_angles"] == train && e["descriptors"].contains(row)) {
      const json& d = e["descriptors"][row];
      entry["dim"] = d["dim"];
      entry["c"] = d["params"]["c"];
      entry["gamma"] = d["params"]["gamma"];
      entry["cv_auc"] = d["params"]["cv_auc"];
      entry["support_vectors"] = d["params"]["support_vectors"];
      break;
    }
  return entry;
}

json find_model(Services& s, const std::string& id) {
  for (const auto& [job, outcome] : experiment_outcomes(s))
    for (const json& name : outcome.value("models", json::array()))
      if (job + "/" + name.get<std::string>() == id) return model_entry(job, outcome, name);
  throw RpcError(ErrorCode::not_found, "no model '" + id + "' (model.list lists them)",
                 {{"model", id}});
}

SvmModel load_model(Services& s, const json& entry) {
  std::ifstream in(std::filesystem::path(s.config.data_dir) / entry["file"].get<std::string>(),
                   std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && text.str().empty())
    throw std::runtime_error("the model file " + entry["file"].get<std::string>() +
                             " is missing from the data directory");
  return parse_svm_model(text.str());
}

json triple(const Eigen::Vector3f& v) {
  return {v.x(), v.y(), v.z()};
}

json plan(Services& s, const json& p) {
  const json entry = find_model(s, p["model"]);
  const auto object = s.objects.get(p["object"]);
  if (!object->cloud)
    throw_invalid_params("'" + object->id + "' is a mesh; planning needs a cloud object");
  const PointCloud& cloud = *object->cloud;
  // The same point rule as descriptor.compute: an index there is the same point here.
  const std::vector<std::uint32_t> columns = resolve_points(cloud, p);
  const json angles = p.value("angles_deg", json::array({0.0, 45.0, 90.0, 135.0}));
  const std::size_t count = columns.size() * angles.size();
  if (count > s.config.limits.max_descriptor_queries)
    throw RpcError(ErrorCode::limit_exceeded,
                   std::to_string(count) + " candidates (points × angles) exceed the limit of " +
                       std::to_string(s.config.limits.max_descriptor_queries));
  std::vector<GraspQuery> queries;
  queries.reserve(count);
  for (const std::uint32_t column : columns)
    for (const json& a : angles)  // in ±360: the method table's rule
      queries.push_back({column, cloud.normals.col(column), a.get<double>()});
  const SvmModel model = load_model(s, entry);
  const DescriptorSet features = grasp_features(cloud, queries, entry["row"], 1);
  if (features.values.rows() != model.dim())
    throw std::runtime_error("the model expects " + std::to_string(model.dim()) +
                             " features, the row gives " + std::to_string(features.values.rows()));
  json scores = json::array(), ranked = json::array(), points = json::array();
  for (const std::uint32_t column : columns) points.push_back(cloud.original_index(column));
  std::vector<std::pair<double, std::size_t>> order;  // (−score, candidate): best first, stable
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const auto column = features.values.col(static_cast<Eigen::Index>(q));
    // The descriptor failed here (status in descriptor.compute), or the point has no normal
    // to approach along (a roll-only row would still score it).
    if (!column.allFinite() || normal_is_missing(queries[q].normal.data())) {
      scores.push_back(nullptr);
      continue;
    }
    const double score = model.decision_values(column)[0];
    scores.push_back(score);
    order.emplace_back(-score, q);
  }
  std::sort(order.begin(), order.end());
  const std::size_t k = std::min<std::size_t>(p.value("top_k", 3), order.size());
  for (std::size_t i = 0; i < k; ++i) {
    const GraspQuery& q = queries[order[i].second];
    ranked.push_back({{"point", cloud.original_index(q.point)},
                      {"angle_deg", q.roll_deg},
                      {"score", -order[i].first},
                      {"position", triple(cloud.points.col(q.point))},
                      {"approach", triple(-q.normal)}});
  }
  return {{"model", entry["model"]}, {"object", object->id}, {"row", entry["row"]},
          {"count", queries.size()}, {"points", points},     {"scores", scores},
          {"best", ranked}};
}

}  // namespace

void add_model_handlers(HandlerTable& table, Services& s) {
  table["model.list"] = [&s](const json&, ClientSession&) {
    json models = json::array();
    for (const auto& [job, outcome] : experiment_outcomes(s))
      for (const json& name : outcome.value("models", json::array()))
        models.push_back(model_entry(job, outcome, name));
    return json{{"models", models}};
  };
  table["grasp.plan"] = [&s](const json& p, ClientSession&) { return plan(s, p); };
}

}  // namespace graspd::server
