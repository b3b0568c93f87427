// handlers_models.cpp — model.list, grasp.plan and grasp.execute: the classifiers a finished
// experiment job trained (experiment_job.h) and kept in its report directory, the model as a
// grasp planner (scoring candidate grasps, cloud points × rolls, on a cloud object and returning
// the best), and executing chosen grasps as the benchmark does (given_grasps.h).
//
// A model is read from its job's report folder through report_folders.h (no link followed)
// and checked against the SHA-256 the job's record kept: a file replaced since is an error
// (model.list says "changed"), never a silent other model.
#include <algorithm>
#include <filesystem>
#include <optional>

#include "core/common/sha256.h"
#include "core/learning/svm_classifier.h"
#include "core/search/neighbour_counts.h"
#include "proto/base64.h"
#include "server/daemon/cloud_points.h"
#include "server/daemon/dispatcher.h"
#include "server/daemon/report_folders.h"
#include "server/daemon/service_error.h"
#include "server/daemon/stored_models.h"
#include "server/experiment/attempt_features.h"
#include "server/experiment/experiment_setup.h"
#include "server/experiment/frame_planning.h"
#include "server/experiment/given_grasps.h"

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
    if (job.kind != JobKind::experiment || !job.total) continue;
    JobRecords last = s.jobs.results(job.job, *job.total - 1, 1);
    out.emplace_back(job.job, std::move(last.records.at(0).second));
  }
  return out;
}

// {model, job, train_angles, row, dim, c, gamma, cv_auc, file, sha256} of one stored model.
json model_entry(const std::string& job, const json& outcome, const std::string& name) {
  const std::size_t cut = name.find('_');
  const std::string train = name.substr(0, cut), row = name.substr(cut + 1);
  const json digests = outcome.value("model_sha256", json::object());
  json entry = {{"model", job + "/" + name},
                {"job", job},
                {"train_angles", train},
                {"row", row},
                {"report_dir", outcome.value("report_dir", "")},
                {"file", outcome.value("report_dir", "") + "/models/" + name + ".model"},
                {"sha256", digests.value(name, "")}};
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

// The model file's text, as its job wrote it. Throws ServiceError: not_found when it is gone,
// conflict when its bytes are not those the job recorded (or the job kept no digest: a graspd
// before 0.1 of the report folders), path_forbidden for a planted link.
std::string verified_model_text(Services& s, const json& entry) {
  const std::string file = entry["file"];
  const std::string text = read_report_file(
      s.config.data_dir, entry["report_dir"],
      "models/" +
          entry["model"].get<std::string>().substr(entry["job"].get<std::string>().size() + 1) +
          ".model");
  const std::string expected = entry["sha256"];
  if (expected.empty())
    throw ServiceError(Refusal::conflict,
                       "model '" + entry["model"].get<std::string>() +
                           "' was written without a digest, so its file cannot be verified; run "
                           "the experiment again",
                       {{"model", entry["model"]}});
  if (sha256_hex(text) != expected)
    throw ServiceError(Refusal::conflict,
                       "the model file " + file + " is not the one " +
                           entry["job"].get<std::string>() +
                           " wrote (its SHA-256 differs from the job's record); it is not used",
                       {{"model", entry["model"]}, {"path", file}});
  return text;
}

// model.list's word on the file: "ok", "missing", "changed" or "unverified".
std::string file_state(Services& s, const json& entry) {
  try {
    verified_model_text(s, entry);
    return "ok";
  } catch (const ServiceError& e) {
    if (e.refusal() == Refusal::not_found) return "missing";
    if (entry["sha256"].get<std::string>().empty()) return "unverified";
    return "changed";
  }
}

SvmModel load_model(Services& s, const json& entry) {
  return parse_svm_model(verified_model_text(s, entry));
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
  FramePlanParams params;
  if (p.contains("angles_deg")) params.angles_deg = p["angles_deg"].get<std::vector<double>>();
  params.object_only = p.value("object_only", false);
  params.spacing_m = p.value("spacing_m", 0.0f);
  params.top_k = p.value("top_k", 3);
  params.distinct_m = p.value("distinct_m", params.distinct_m);
  params.distinct_deg = p.value("distinct_deg", params.distinct_deg);
  params.threads = s.pool.workers();  // an interactive request: the planning uses every core
  // The limit counts what is asked for: a frame thinned by spacing_m asks for few.
  const std::size_t asked =
      params.spacing_m > 0.0f || params.object_only ? 0 : columns.size() * params.angles_deg.size();
  if (asked > s.config.limits.max_descriptor_queries)
    throw RpcError(ErrorCode::limit_exceeded,
                   std::to_string(asked) + " candidates (points × angles) exceed the limit of " +
                       std::to_string(s.config.limits.max_descriptor_queries) +
                       " (object_only or spacing_m plan on fewer)");
  const SvmModel model = load_model(s, entry);
  FramePlan planned;
  try {
    planned = plan_frame(cloud, columns, model, entry["row"], params);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());  // the model and its row disagree: not the client's fault
  }
  json scores = json::array(), ranked = json::array(), points = json::array();
  for (const std::uint32_t column : planned.points) points.push_back(cloud.original_index(column));
  for (const std::optional<double>& score : planned.scores)
    scores.push_back(score ? json(*score) : json(nullptr));
  const std::size_t angles = params.angles_deg.size();
  for (const std::size_t c : planned.best) {
    const std::uint32_t column = planned.points[c / angles];
    ranked.push_back({{"point", cloud.original_index(column)},
                      {"angle_deg", params.angles_deg[c % angles]},
                      {"score", *planned.scores[c]},
                      {"position", triple(cloud.points.col(column))},
                      {"approach", triple(-cloud.normals.col(column))}});
  }
  json out = {{"model", entry["model"]}, {"object", object->id},
              {"row", entry["row"]},     {"count", planned.scores.size()},
              {"points", points},        {"scores", scores},
              {"best", ranked}};
  if (planned.support)
    out["support"] = {{"found", planned.support->found},
                      {"normal", triple(planned.support->normal)},
                      {"offset_m", planned.support->offset_m},
                      {"inliers", planned.support->inliers}};
  // The models' features use a 3 cm support: a cloud in millimetres gets scores that mean
  // nothing, and positions a thousand times too far. Said as descriptor.compute says it.
  if (const std::string warning = radius_scale_warning(
          cloud, object->neighbour_counts(static_cast<float>(feature_support_radius_m())));
      !warning.empty())
    out["warnings"] = json::array({warning});
  return out;
}

// grasp.execute: on one worker thread (the others serve other requests and jobs).
json execute(Services& s, const json& p) {
  proto::ExecuteRequest request;
  std::vector<std::string> notes;
  std::optional<ExecutedGrasps> executed;
  try {
    request = proto::request_from_json(proto::execute_request_table(), p);
    check_object_names({request.object});
    executed = execute_grasps(request, s.objects.context().objects_dir,
                              s.objects.context().cache_dir, 1, /*confined=*/true, &notes);
  } catch (const std::invalid_argument& e) {
    refuse_params(e.what());
  }
  json out = executed_json(*executed);
  if (!notes.empty()) out["notes"] = notes;
  if (request.with_cloud) {
    const PointCloud& cloud = *executed->pose.cloud;
    out["points_base64"] =
        proto::encode_float32({cloud.points.data(), static_cast<std::size_t>(cloud.points.size())});
    out["normals_base64"] = proto::encode_float32(
        {cloud.normals.data(), static_cast<std::size_t>(cloud.normals.size())});
  }
  return out;
}

}  // namespace

GivenModel stored_model(Services& s, const std::string& id) {
  const json entry = find_model(s, id);
  GivenModel model;
  model.name = id;
  model.row = entry["row"];
  model.svm = load_model(s, entry);
  for (const auto& [job, outcome] : experiment_outcomes(s))
    if (job == entry["job"]) {
      const json& configuration = outcome["results"]["configuration"];
      if (configuration.contains("train_objects"))
        model.train_objects = configuration["train_objects"].get<std::vector<std::string>>();
    }
  return model;
}

void add_model_handlers(HandlerTable& table, Services& s) {
  table["model.list"] = [&s](const json&, ClientSession&) {
    json models = json::array();
    for (const auto& [job, outcome] : experiment_outcomes(s))
      for (const json& name : outcome.value("models", json::array())) {
        json entry = model_entry(job, outcome, name);
        entry["file_state"] = file_state(s, entry);
        models.push_back(std::move(entry));
      }
    return json{{"models", models}};
  };
  table["grasp.plan"] = [&s](const json& p, ClientSession&) { return plan(s, p); };
  table["grasp.execute"] = [&s](const json& p, ClientSession&) { return execute(s, p); };
}

}  // namespace graspd::server
