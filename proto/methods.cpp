// methods.cpp — the method table: names, parameters with types and ranges, results, errors.
// proto/README.md explains each method with an example; a test checks those examples.
#include "proto/methods.h"

#include <string>
#include <string_view>

#include "proto/jsonrpc.h"
#include "proto/param_specs.h"
#include "proto/requests.h"

namespace graspd::proto {
namespace {

using nlohmann::json;
using T = ParamType;

// A result's schema from (name, type) pairs. A name ending in '?' is optional (sent only in some
// cases); every other member is required. A type "integer|null" allows either.
json object_schema(std::initializer_list<std::pair<const char*, const char*>> fields) {
  json properties = json::object(), required = json::array();
  for (const auto& [field, type_text] : fields) {
    std::string name = field;
    const bool optional = !name.empty() && name.back() == '?';
    if (optional) name.pop_back();
    json type = json::array();
    for (std::size_t start = 0;;) {
      const auto bar = std::string_view(type_text).find('|', start);
      type.push_back(
          std::string(type_text).substr(start, bar == std::string::npos ? bar : bar - start));
      if (bar == std::string::npos) break;
      start = bar + 1;
    }
    properties[name] = {{"type", type.size() == 1 ? type[0] : type}};
    if (!optional) required.push_back(name);
  }
  return {{"type", "object"}, {"properties", properties}, {"required", required}};
}

constexpr int kNotFound = static_cast<int>(ErrorCode::not_found);
constexpr int kLimit = static_cast<int>(ErrorCode::limit_exceeded);
constexpr int kConflict = static_cast<int>(ErrorCode::conflict);
constexpr int kPath = static_cast<int>(ErrorCode::path_forbidden);
constexpr int kStopping = static_cast<int>(ErrorCode::shutting_down);

// A job request's own parameters, then those of submitting it.
std::vector<ParamSpec> with_submit_params(std::vector<ParamSpec> params) {
  params.push_back(param("client_key", T::string, "makes a retried submit idempotent"));
  params.push_back(
      with_default(param("subscribe", T::boolean, "send job.progress notifications here"), false));
  return params;
}

ParamSpec job_id() {
  return param("job", T::string, "job id, as sweep.start or experiment.start returned it", true);
}
ParamSpec object_id(const char* what) {
  return param("object", T::string, what, true);
}

// A job's status; job.cancel adds whether the cancellation was new.
json job_status_schema(bool with_cancel_requested = false) {
  json schema = object_schema({{"job", "string"},
                               {"kind", "string"},
                               {"state", "string"},
                               {"name", "string"},
                               {"total", "integer|null"},
                               {"done", "integer"},
                               {"outcomes", "object"},
                               {"created_at", "number"},
                               {"started_at", "number|null"},
                               {"finished_at", "number|null"},
                               {"error?", "string"},
                               {"client_key?", "string"},
                               {"paused?", "string"}});
  if (with_cancel_requested) {
    schema["properties"]["cancel_requested"] = {{"type", "boolean"}};
    schema["required"].push_back("cancel_requested");
  }
  return schema;
}

// A stored object: meshes (model, mesh, primitive) have the first optional group, clouds the
// second.
json object_summary_schema() {
  return object_schema({{"id", "string"},
                        {"name", "string"},
                        {"type", "string"},
                        {"created_at", "number"},
                        {"bounds_m", "object"},
                        {"vertices?", "integer"},
                        {"triangles?", "integer"},
                        {"hulls?", "integer"},
                        {"mass_kg?", "number"},
                        {"friction?", "number"},
                        {"points?", "integer"},
                        {"has_normals?", "boolean"}});
}

std::vector<MethodSpec> build() {
  std::vector<MethodSpec> m;
  m.push_back({"server.info",
               "version, protocol version, cores, limits and uptime",
               {},
               object_schema({{"name", "string"},
                              {"version", "string"},
                              {"protocol_version", "string"},
                              {"pid", "integer"},
                              {"cores", "integer"},
                              {"workers", "integer"},
                              {"uptime_s", "number"},
                              {"auth_required", "boolean"},
                              {"endpoints", "object"},
                              {"limits", "object"}}),
               {},
               false});
  m.push_back({"server.health",
               "liveness and load: connections, objects, queued and running jobs",
               {},
               object_schema({{"status", "string"},
                              {"connections", "integer"},
                              {"objects", "integer"},
                              {"jobs", "object"},
                              {"pending_requests", "integer"},
                              {"storage", "string"}}),
               {},
               false});
  m.push_back({"rpc.discover",
               "this API as an OpenRPC document",
               {},
               object_schema({{"openrpc", "string"},
                              {"info", "object"},
                              {"methods", "array"},
                              {"components", "object"}}),
               {},
               false});
  m.push_back({"session.auth",
               "authenticate this connection with the server's access token",
               {param("token", T::string, "the token the server was started with", true)},
               object_schema({{"authenticated", "boolean"}}),
               {static_cast<int>(ErrorCode::unauthorized)},
               false});

  m.push_back(
      {"object.submit",
       "add an object: a stock or data-directory model, an inline mesh, a primitive, or "
       "a point cloud",
       {choice(param("type", T::string, "what the object is made from", true),
               {"model", "mesh", "primitive", "cloud"}),
        param("name", T::string, "a label (default: from the source)"),
        param("source", T::string,
              "type model: a stock name (drill, hammer, can) or a path under the data "
              "directory (mesh file, Gazebo model folder, model.sdf or a one-link .urdf)"),
        param("path", T::string, "type cloud: a .pcd or .ply file under the data directory"),
        array_of(param("vertices", T::array, "type mesh: x,y,z of every vertex, metres"), T::number,
                 9),
        param("vertices_base64", T::string, "type mesh: vertices as base64 float32"),
        array_of(param("triangles", T::array, "type mesh: three vertex indices per triangle"),
                 T::integer, 3),
        choice(param("shape", T::string, "type primitive"), {"box", "cylinder", "sphere"}),
        array_of(param("size_m", T::array, "box: edge lengths x,y,z"), T::number, 3, 3),
        ranged(param("radius_m", T::number, "cylinder, sphere: radius"), 0.001, 10.0),
        ranged(param("length_m", T::number, "cylinder: length along z"), 0.001, 10.0),
        array_of(param("points", T::array, "type cloud: x,y,z of every point, metres"), T::number,
                 3),
        param("points_base64", T::string, "type cloud: points as base64 float32"),
        array_of(param("normals", T::array, "type cloud: unit normals, one per point"), T::number,
                 3),
        param("normals_base64", T::string,
              "type cloud: normals as base64 float32; NaN marks an unknown normal"),
        with_default(ranged(param("normal_k", T::integer,
                                  "type cloud without normals: neighbours for PCA normals"),
                            3, 200),
                     10),
        ranged(param("mass_kg", T::number, "mass for grasp sweeps (default: the model's)"), 0.001,
               100.0),
        ranged(param("friction", T::number, "friction coefficient"), 0.0, 10.0)},
       object_summary_schema(),
       {kLimit, kPath, kStopping},
       true});
  m.push_back({"object.list",
               "every object, oldest first",
               {},
               object_schema({{"objects", "array"}}),
               {},
               false});
  m.push_back({"object.get",
               "one object's summary",
               {object_id("object id")},
               object_summary_schema(),
               {kNotFound},
               false});
  m.push_back({"object.delete",
               "remove an object (refused while an unfinished job uses it)",
               {object_id("object id")},
               object_schema({{"deleted", "string"}}),
               {kNotFound, kConflict},
               false});

  m.push_back(
      {"cloud.capture",
       "sense a mesh object with the simulated depth camera; optionally store the cloud",
       {object_id("a mesh object (type model, mesh or primitive)"),
        array_of(param("pose", T::array,
                       "X,Y,CLEARANCE,ROLL,PITCH,YAW: position on the support (m), lowest point "
                       "above it (m), orientation (rad)"),
                 T::number, 6, 6),
        array_of(param("camera", T::array, "camera position (default 0.8 m behind, 0.5 m above)"),
                 T::number, 3, 3),
        array_of(param("look_at", T::array, "aim point (default: the object's centre)"), T::number,
                 3, 3),
        with_default(ranged(param("width", T::integer, "image width, pixels"), 8, 2048), 640),
        with_default(ranged(param("height", T::integer, "image height, pixels"), 8, 2048), 480),
        with_default(param("noise", T::boolean, "Kinect-like depth noise"), false),
        with_default(ranged(param("seed", T::integer, "noise seed"), 0, kMaxExactInteger), 1),
        with_default(param("table", T::boolean, "on the Gazebo table (else on z = 0)"), true),
        with_default(param("store", T::boolean, "keep the cloud as a new object, with normals"),
                     true),
        param("name", T::string, "label of the stored cloud"),
        choice(param("return_points", T::string, "send the points back"),
               {"none", "json", "base64"}, "none")},
       object_schema({{"points", "integer"},
                      {"sensor_origin", "array"},
                      {"object_pose", "object"},
                      {"object?", "string"},
                      {"points_xyz?", "array"},
                      {"points_base64?", "string"}}),
       {kNotFound, kLimit},
       true});

  // The DCH parameters (radius_m, band_count, …; core/features/dch_fields.h) are not listed
  // here: the server adds them from the table that owns them (server/daemon/served_methods.h).
  m.push_back(
      {"descriptor.compute",
       "descriptors of a cloud object at chosen points and roll angles",
       {object_id("a cloud object"),
        choice(param("method", T::string, "descriptor"), {"dch", "shot", "spin", "fpfh"}, "dch"),
        choice(param("preset", T::string, "DCH parameter preset"),
               {"schulz2017-grasp", "schulz2017-label"}, "schulz2017-grasp"),
        array_of(param("points", T::array, "point indices (original file indices)"), T::integer, 1),
        param("all_points", T::boolean, "every point of the cloud, in order"),
        array_of(param("coordinates", T::array, "x,y,z per query: the nearest cloud point"),
                 T::number, 3),
        items_in(
            array_of(param("angles_deg", T::array, "roll angles; every point gets every angle"),
                     T::number, 1, 360),
            -360, 360),
        array_of(param("effector_axes", T::array,
                       "frame effector: the gripper's Z axis x,y,z per point"),
                 T::number, 3),
        param("output", T::string,
              "write the descriptors to this data-directory file instead (.npy, .npz, .csv or "
              ".json; .npy and .csv get FILE.json beside them)"),
        choice(param("format", T::string,
                     "values as JSON arrays or base64 float32; auto: JSON up to 4096 numbers"),
               {"auto", "json", "base64"}, "auto")},
       object_schema({{"object", "string"},
                      {"method", "string"},
                      {"dim", "integer"},
                      {"count", "integer"},
                      {"shape", "array"},
                      {"status_counts", "object"},
                      {"invalid", "array"},
                      {"invalid_status", "array"},
                      {"neighbours", "object"},
                      {"parameters", "object"},
                      {"warnings?", "array"},
                      {"points?", "array"},
                      {"output?", "string"},
                      {"sidecar?", "string"},
                      {"values?", "array"},
                      {"values_base64?", "string"}}),
       {kNotFound, kLimit},
       true});

  m.push_back({"sweep.start",
               "start a grasp sweep job; returns its id at once",
               with_submit_params(request_params(sweep_request_table())),
               object_schema({{"job", "string"}, {"state", "string"}, {"created", "boolean"}}),
               {kNotFound, kLimit, kConflict, kStopping},
               false});
  m.push_back(
      {"experiment.start",
       "start the paper's learning experiment as a job: its attempts, then the SVMs and ROC",
       with_submit_params(request_params(experiment_request_table())),
       object_schema({{"job", "string"}, {"state", "string"}, {"created", "boolean"}}),
       {kLimit, kConflict, kPath, kStopping},
       false});
  m.push_back({"experiment.results",
               "a finished experiment's results.json, report directory and model ids",
               {job_id()},
               object_schema({{"job", "string"},
                              {"results", "object"},
                              {"report_dir", "string"},
                              {"models", "array"},
                              {"model_sha256", "object"},
                              {"notes", "array"}}),
               {kNotFound, kConflict},
               false});
  // On a worker: it reads every model file to check it against its job's digest.
  m.push_back({"model.list",
               "the classifiers finished experiment jobs trained, each file checked against "
               "the digest its job recorded",
               {},
               object_schema({{"models", "array"}}),
               {},
               true});
  m.push_back(
      {"grasp.plan",
       "rank candidate grasps (cloud points × rolls) on a cloud object with a trained model",
       {param("model", T::string, "model id, as model.list gives it (job-N/4_dch)", true),
        object_id("cloud object id"),
        array_of(param("points", T::array, "point indices (original file indices)"), T::integer, 1,
                 100000),
        param("all_points", T::boolean, "every point of the cloud, in order"),
        array_of(param("coordinates", T::array, "x,y,z per candidate: the nearest cloud point"),
                 T::number, 3),
        items_in(array_of(param("angles_deg", T::array, "rolls (default 0,45,90,135)"), T::number,
                          1, 36),
                 -360, 360),
        with_default(
            ranged(param("top_k", T::integer, "how many best candidates to return"), 1, 1000), 3)},
       object_schema({{"model", "string"},
                      {"object", "string"},
                      {"row", "string"},
                      {"count", "integer"},
                      {"points", "array"},
                      {"scores", "array"},
                      {"best", "array"}}),
       {kNotFound, kLimit, kConflict, kPath},
       true});
  m.push_back({"job.status",
               "a job's state and progress",
               {job_id()},
               job_status_schema(),
               {kNotFound},
               false});
  m.push_back({"job.list",
               "every job, oldest first",
               {choice(param("state", T::string, "only jobs in this state"),
                       {"queued", "running", "succeeded", "failed", "cancelled"})},
               object_schema({{"jobs", "array"}}),
               {},
               false});
  m.push_back({"job.cancel",
               "cancel a job; attempts already running finish and are kept",
               {job_id()},
               job_status_schema(/*with_cancel_requested=*/true),
               {kNotFound},
               false});
  m.push_back(
      {"job.results",
       "a page of a job's attempt records, in plan order",
       {job_id(), with_default(ranged(param("offset", T::integer, "first record"), 0, {}), 0),
        with_default(ranged(param("limit", T::integer, "records per page"), 1, 1000), 100)},
       object_schema({{"job", "string"},
                      {"state", "string"},
                      {"offset", "integer"},
                      {"count", "integer"},
                      {"total", "integer|null"},
                      {"done", "integer"},
                      {"records", "array"},
                      {"next_offset", "integer|null"}}),
       {kNotFound},
       false});
  m.push_back({"job.subscribe",
               "send job.progress notifications about this job to this connection",
               {job_id()},
               job_status_schema(),
               {kNotFound},
               false});
  m.push_back({"job.unsubscribe",
               "stop job.progress notifications",
               {job_id()},
               object_schema({{"job", "string"}, {"subscribed", "boolean"}}),
               {kNotFound},
               false});
  return m;
}

}  // namespace

const std::vector<MethodSpec>& method_specs() {
  static const std::vector<MethodSpec> specs = build();
  return specs;
}

const MethodSpec* find_method(std::string_view name) {
  for (const MethodSpec& m : method_specs())
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace graspd::proto
