// requests.cpp — the request tables (requests.h): every job parameter's name, type, range and
// help, once.
#include "proto/requests.h"

#include <algorithm>
#include <stdexcept>

#include "proto/param_specs.h"

namespace graspd::proto {
namespace {

using nlohmann::json;
using T = ParamType;

[[noreturn]] void refuse(const std::string& what) {
  throw std::invalid_argument(what);
}

double number(const json& v, const std::string& what) {
  if (!v.is_number()) refuse(what + " must be a number");
  return v.get<double>();
}

// sweep.start's objects: [{object, poses: [[roll, pitch, yaw], …], points_per_pose}].
std::vector<SweepObjectRequest> sweep_objects(const json& entries) {
  std::vector<SweepObjectRequest> out;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const json& entry = entries[i];
    const std::string where = "objects[" + std::to_string(i) + "]";
    if (!entry.is_object()) refuse(where + " must be {object, poses, points_per_pose}");
    for (const auto& [key, _] : entry.items())
      if (key != "object" && key != "poses" && key != "points_per_pose")
        refuse(where + "." + key + " is not known (object, poses, points_per_pose)");
    if (!entry.contains("object") || !entry["object"].is_string())
      refuse(where + ".object must be an object id");
    SweepObjectRequest object;
    object.object = entry["object"].get<std::string>();
    if (entry.contains("poses")) {
      const json& poses = entry["poses"];
      if (!poses.is_array() || poses.empty() || poses.size() > 64)
        refuse(where + ".poses must be a list of 1…64 [roll, pitch, yaw]");
      for (std::size_t k = 0; k < poses.size(); ++k) {
        const std::string what = where + ".poses[" + std::to_string(k) + "]";
        if (!poses[k].is_array() || poses[k].size() != 3)
          refuse(what + " must be [roll, pitch, yaw] in radians");
        object.poses_rpy.push_back(
            {number(poses[k][0], what), number(poses[k][1], what), number(poses[k][2], what)});
      }
    }
    const json points = entry.value("points_per_pose", json(object.points_per_pose));
    if (!points.is_number_integer() || points.get<std::int64_t>() < 1 ||
        points.get<std::int64_t>() > 1000)
      refuse(where + ".points_per_pose must be an integer in 1…1000");
    object.points_per_pose = points.get<int>();
    out.push_back(std::move(object));
  }
  return out;
}

json sweep_objects_json(const std::vector<SweepObjectRequest>& objects) {
  if (objects.empty()) return nullptr;
  json out = json::array();
  for (const SweepObjectRequest& o : objects) {
    json entry = {{"object", o.object}, {"points_per_pose", o.points_per_pose}};
    if (!o.poses_rpy.empty()) entry["poses"] = o.poses_rpy;
    out.push_back(std::move(entry));
  }
  return out;
}

json smoothing_json(const std::optional<SmoothingRequest>& s) {
  if (!s) return nullptr;
  return {{"sigma_m", s->sigma_m}, {"radius_m", s->radius_m}};
}

ParamSpec seed_spec(const char* help) {
  return ranged(param("seed", T::integer, help), 0, kMaxExactInteger);
}
ParamSpec object_set_spec(const char* help) {
  return choice(param("object_set", T::string, help), {"schulz2017", "gazebo"});
}
ParamSpec object_list_spec(const char* name, const char* help) {
  return array_of(
      param(name, T::array,
            std::string(help) + ": stock names, or model folders, URDFs and object sets (folders "
                                "of model folders) under the objects folder"),
      T::string, 1, 64);
}
ParamSpec rest_poses_spec(const char* name = "rest_poses") {
  return ranged(param(name, T::integer,
                      "resting poses swept per object other than can, drill, hammer (found by "
                      "dropping it 32 times)"),
                1, 16);
}
ParamSpec folds_spec() {
  return ranged(param("folds", T::integer, "cross-validation folds"), 2, 100);
}
ParamSpec grid_spec() {
  return choice(param("grid", T::string, "C and gamma grid"), {"authors", "extended"});
}

// A paper sweep.start request: the protocol of the paper's data set on these objects.
SweepRequest paper_sweep(const std::string& object_set, bool scaled,
                         std::vector<std::string> objects, int rest_poses, std::uint64_t seed,
                         const json& physics) {
  SweepRequest s;
  s.paper = true;
  s.object_set = object_set;
  s.scaled = scaled;
  s.paper_objects = std::move(objects);
  s.rest_poses = rest_poses;
  s.seed = seed;
  s.physics = physics;
  return s;
}

ParamSpec physics_spec() {
  return param("physics", T::object, "overrides of the simulation parameters (see README)");
}

}  // namespace

SmoothingRequest smoothing_from_json(const json& p) {
  if (!p.is_object() || !p.contains("sigma_m"))
    refuse("'smoothing' must be {sigma_m, radius_m} in metres (radius_m defaults to 2 sigma_m)");
  for (const auto& [key, _] : p.items())
    if (key != "sigma_m" && key != "radius_m") refuse("smoothing." + key + " is not known");
  SmoothingRequest s;
  s.sigma_m = number(p["sigma_m"], "smoothing.sigma_m");
  s.radius_m =
      p.contains("radius_m") ? number(p["radius_m"], "smoothing.radius_m") : 2.0 * s.sigma_m;
  if (!(s.sigma_m > 0.0 && s.sigma_m <= 0.1) || !(s.radius_m > 0.0 && s.radius_m <= 0.2))
    refuse("smoothing.sigma_m must be in (0, 0.1] and radius_m in (0, 0.2] metres");
  return s;
}

const RequestTable<SweepRequest>& sweep_request_table() {
  using R = SweepRequest;
  static const RequestTable<R> table = {
      request_field<R>(
          array_of(param("objects", T::array,
                         "[{object, poses: [[roll,pitch,yaw],…], points_per_pose}] (radians)"),
                   T::object, 1, 16),
          [](R& r, const json& v) { r.objects = sweep_objects(v); },
          [](const R& r) { return sweep_objects_json(r.objects); }),
      request_field<&R::paper>(
          param("paper", T::boolean, "the paper's data set (4- and 5-angle sweeps)")),
      request_field<&R::object_set>(object_set_spec("paper: whose objects")),
      request_field<&R::scaled>(
          param("scaled", T::boolean, "paper: every pose, finer sampling (>= 10x)")),
      request_field<&R::paper_objects>(
          object_list_spec("paper_objects", "paper: these objects instead of can, drill, hammer")),
      request_field<&R::rest_poses>(rest_poses_spec()),
      request_field<&R::angles_deg>(
          items_in(array_of(param("angles_deg", T::array, "roll angles (default 0,45,90,135)"),
                            T::number, 1, 36),
                   -360, 360)),
      request_field<&R::seed>(seed_spec("grasp-point sampling and noise seed")),
      request_field<&R::noise>(param("noise", T::boolean, "sense with depth noise")),
      request_field<&R::physics>(physics_spec()),
      request_field<&R::name>(param("name", T::string, "a label"), FieldUse::server_only),
  };
  return table;
}

const RequestTable<ExperimentRequest>& experiment_request_table() {
  using R = ExperimentRequest;
  static const RequestTable<R> table = {
      request_field<&R::scaled>(
          param("scaled", T::boolean, "the scaled configuration (>= 10x attempts)")),
      request_field<&R::object_set>(object_set_spec("whose objects")),
      request_field<&R::train>(
          object_list_spec("train", "objects trained on (default: the paper's can, drill)")),
      request_field<&R::test>(
          object_list_spec("test", "unseen objects tested on (default: the paper's hammer)")),
      request_field<&R::leave_one_out>(
          object_list_spec("leave_one_out",
                           "instead of train and test: each held out in turn, trained on the "
                           "others, per object and pooled")),
      request_field<&R::rest_poses>(rest_poses_spec()),
      request_field<&R::seed>(seed_spec("sampling, noise, folds and bootstrap seed")),
      request_field<&R::noise>(param("noise", T::boolean, "sense with depth noise")),
      request_field<R>(
          param("smoothing", T::object, "{sigma_m, radius_m}: smooth the sensed clouds"),
          [](R& r, const json& v) { r.smoothing = smoothing_from_json(v); },
          [](const R& r) { return smoothing_json(r.smoothing); }),
      request_field<&R::physics>(physics_spec()),
      request_field<&R::rows>(
          array_of(param("rows", T::array, "feature rows (default all: dch, shot, spin, fpfh, …)"),
                   T::string, 1, 8)),
      request_field<&R::folds>(folds_spec()),
      request_field<&R::grid>(grid_spec()),
      request_field<&R::bootstrap>(
          ranged(param("bootstrap", T::integer, "bootstrap resamples"), 1, 100000)),
      request_field<&R::report>(
          param("report", T::string, "report directory name under DATA_DIR/reports"),
          FieldUse::server_only),
      request_field<&R::name>(param("name", T::string, "a label"), FieldUse::server_only),
  };
  return table;
}

const RequestTable<BenchmarkRequest>& benchmark_request_table() {
  using R = BenchmarkRequest;
  static const RequestTable<R> table = {
      request_field<&R::train>(
          object_list_spec("train", "objects the models train on (default: can, drill)")),
      request_field<&R::test>(
          object_list_spec("test", "unseen objects the planners pick on (default: hammer)")),
      request_field<&R::leave_one_out>(object_list_spec(
          "leave_one_out", "instead of train and test: each tested on, trained on the others")),
      request_field<&R::model>(
          param("model", T::string,
                "instead of training: a model the experiment trained (graspd: its file, "
                "REPORT/models/4_dch.model; the server: its id from model.list, job-3/4_dch)")),
      request_field<&R::object_set>(object_set_spec("whose can, drill and hammer")),
      request_field<&R::scaled>(
          param("scaled", T::boolean, "train on the scaled configuration's grasp points")),
      request_field<&R::poses>(rest_poses_spec("poses")),
      request_field<&R::planners>(array_of(
          param("planners", T::array,
                "planner kinds: random, antipodal, model, antipodal+model (model kinds: one per "
                "row)"),
          T::string, 1, 4)),
      request_field<&R::rows>(
          array_of(param("rows", T::array, "feature rows of the model planners (default dch)"),
                   T::string, 1, 8)),
      request_field<&R::top_k>(ranged(param("top_k", T::integer, "picks per pose"), 1, 100)),
      request_field<&R::candidate_points>(ranged(
          param("candidate_points", T::integer, "grasp points per pose (k-means), x 4 rolls"), 1,
          1000)),
      request_field<&R::friction_cone_deg>(ranged(
          param("friction_cone_deg", T::number, "antipodal: friction cone half-angle"), 1, 89)),
      request_field<&R::seed>(seed_spec("sampling, random planner and folds seed")),
      request_field<&R::folds>(folds_spec()),
      request_field<&R::grid>(grid_spec()),
      request_field<&R::physics>(physics_spec()),
  };
  return table;
}

const RequestTable<ExecuteRequest>& execute_request_table() {
  using R = ExecuteRequest;
  static const RequestTable<R> table = {
      request_field<&R::object>(param(
          "object", T::string,
          "the object: a stock name, or a model folder or URDF under the objects folder", true)),
      request_field<&R::pose>(param(
          "pose", T::string,
          "its resting pose, as the benchmark names it (rest1, rest2, …; the paper's: upright, …; "
          "default the first)")),
      request_field<&R::points>(array_of(
          param("points", T::array, "indices into the sensed cloud (candidates.csv's cloud_index)"),
          T::integer, 1, 256)),
      request_field<&R::coordinates>(array_of(
          param("coordinates", T::array, "x,y,z per grasp, metres: the nearest sensed point"),
          T::number, 3, 768)),
      request_field<&R::angles_deg>(
          items_in(array_of(param("angles_deg", T::array, "rolls, each tried at every point"),
                            T::number, 1, 36),
                   -360, 360)),
      request_field<&R::object_set>(object_set_spec("whose can, drill and hammer")),
      request_field<&R::scaled>(
          param("scaled", T::boolean, "the scaled configuration's poses of can, drill, hammer")),
      request_field<&R::poses>(rest_poses_spec("poses")),
      request_field<&R::seed>(seed_spec("resting-pose survey seed")),
      request_field<&R::physics>(physics_spec()),
      request_field<&R::with_cloud>(
          param("with_cloud", T::boolean,
                "return the sensed cloud: points_base64 and normals_base64, float32"),
          FieldUse::server_only),
  };
  return table;
}

SweepRequest execute_sweep(const ExecuteRequest& e) {
  return paper_sweep(e.object_set, e.scaled, {e.object}, e.poses, e.seed, e.physics);
}

SweepRequest benchmark_training_sweep(const BenchmarkRequest& b) {
  return paper_sweep(b.object_set, b.scaled, b.train, b.poses, b.seed, b.physics);
}

const std::vector<std::string>& benchmark_planner_kinds() {
  static const std::vector<std::string> kinds{"random", "antipodal", "model", "antipodal+model"};
  return kinds;
}

SweepRequest experiment_sweep(const ExperimentRequest& e) {
  std::vector<std::string> objects = e.leave_one_out.empty() ? e.train : e.leave_one_out;
  for (const std::string& object : e.test)
    if (std::find(objects.begin(), objects.end(), object) == objects.end())
      objects.push_back(object);
  SweepRequest s = paper_sweep(e.object_set, e.scaled, objects, e.rest_poses, e.seed, e.physics);
  s.noise = e.noise;
  s.smoothing = e.smoothing;
  return s;
}

}  // namespace graspd::proto
