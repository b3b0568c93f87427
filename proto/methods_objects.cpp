// methods_objects.cpp — the method table's entries for object.submit, list, get and delete, and
// cloud.capture.
#include <string>

#include "proto/method_groups.h"

namespace graspd::proto::method_groups {

using nlohmann::json;
using T = ParamType;

void object_methods(std::vector<MethodSpec>& m) {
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
        choice(param("crop", T::string,
                     "what of the view to keep: all of it, the points on the object, or all "
                     "but the support's plane (RANSAC)"),
               {"none", "object", "drop_plane"}, "none"),
        with_default(param("store", T::boolean, "keep the cloud as a new object, with normals"),
                     true),
        param("name", T::string, "label of the stored cloud"),
        choice(param("return_points", T::string, "send the points back"),
               {"none", "json", "base64"}, "none")},
       object_schema({{"points", "integer"},
                      {"cropped_points", "integer"},
                      {"sensor_origin", "array"},
                      {"object_pose", "object"},
                      {"object?", "string"},
                      {"points_xyz?", "array"},
                      {"points_base64?", "string"}}),
       {kNotFound, kLimit},
       true});
}

}  // namespace graspd::proto::method_groups
