// methods_descriptors.cpp — the method table's entries for descriptor.compute (the DCH parameters
// are added by the server from core's table: server/daemon/served_methods.h).
#include <string>

#include "proto/method_groups.h"

namespace graspd::proto::method_groups {

using nlohmann::json;
using T = ParamType;

void descriptor_methods(std::vector<MethodSpec>& m) {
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
}

}  // namespace graspd::proto::method_groups
