// methods_models.cpp — the method table's entries for model.list, grasp.plan and grasp.execute
// (its parameters are the request table of requests.h).
#include <string>

#include "proto/method_groups.h"
#include "proto/requests.h"

namespace graspd::proto::method_groups {

using nlohmann::json;
using T = ParamType;

void model_methods(std::vector<MethodSpec>& m) {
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
            ranged(param("top_k", T::integer, "how many best candidates to return"), 1, 1000), 3),
        with_default(param("object_only", T::boolean,
                           "plan on the object alone: the support plane (the table) found by "
                           "RANSAC and its points left out, of the candidates and the features"),
                     false),
        with_default(
            ranged(param("spacing_m", T::number,
                         "thin the candidate points to one per cube of this edge (0: all)"),
                   0, 1),
            0.0),
        with_default(ranged(param("distinct_m", T::number,
                                  "best picks: no two within this distance and distinct_deg "
                                  "(0: no suppression)"),
                            0, 1),
                     0.02),
        with_default(
            ranged(param("distinct_deg", T::number,
                         "best picks: no two within this roll (modulo 180) and distinct_m"),
                   0, 90),
            45.0)},
       object_schema({{"model", "string"},
                      {"object", "string"},
                      {"row", "string"},
                      {"count", "integer"},
                      {"points", "array"},
                      {"scores", "array"},
                      {"best", "array"},
                      {"support?", "object"},
                      {"warnings?", "array"}}),
       {kNotFound, kLimit, kConflict, kPath},
       true});
  // On a worker: it settles, senses and grasps in Bullet (seconds).
  m.push_back({"grasp.execute",
               "execute chosen grasps (sensed points × rolls) on an object's resting pose, as "
               "the benchmark executes its candidates",
               request_params(execute_request_table()),
               object_schema({{"object", "string"},
                              {"pose", "string"},
                              {"poses", "array"},
                              {"cloud_points", "integer"},
                              {"records", "array"},
                              {"notes?", "array"},
                              {"points_base64?", "string"},
                              {"normals_base64?", "string"}}),
               {kPath},
               true});
}

}  // namespace graspd::proto::method_groups
