// stored_object.h — an object the server holds: built once from its object.submit
// specification, immutable afterwards, shared by requests and jobs through shared_ptr.
//
// A mesh object (type model, mesh or primitive) has a cleaned mesh and a simulated body
// (convex decomposition, mass, friction) for sweeps and captures; a cloud object has a point
// cloud with normals for descriptors. The DCH engines built for a cloud are cached here (a few,
// by parameters), so repeated descriptor requests skip the neighbour grid. Thread-safe.
#pragma once

#include <filesystem>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

#include "core/features/dch.h"
#include "core/geometry/point_cloud.h"
#include "core/search/neighbour_counts.h"
#include "physics/objects/triangle_mesh.h"
#include "physics/simulation/grasp_attempt.h"

namespace graspd::server {

struct ObjectBuildContext {
  std::filesystem::path data_dir;  // canonical; client paths are confined to it
  std::string objects_dir;         // stock models
  std::string cache_dir;           // convex decompositions
  std::size_t max_points_per_cloud = 2'000'000;
};

class StoredObject {
 public:
  std::string id, name, type;
  nlohmann::json spec;  // as submitted (what the database keeps)
  double created_at = 0.0;

  std::shared_ptr<const TriangleMesh> mesh;          // mesh objects; model frame, metres
  std::shared_ptr<const SimulatedObject> simulated;  // mesh objects
  std::shared_ptr<const PointCloud> cloud;           // cloud objects; always has normals
  nlohmann::json bounds_m;  // {min, max} of the mesh or cloud, computed once when built

  [[nodiscard]] bool is_mesh() const { return mesh != nullptr; }
  [[nodiscard]] nlohmann::json summary() const;

  // The engine for `params`, built on first use (throws std::invalid_argument on bad params).
  std::shared_ptr<const DchEngine> dch_engine(const DchParams& params,
                                              const std::string& key) const;
  // How many points a support radius gathers on the cloud (2000 sampled points), measured once
  // per radius: what descriptor.compute reports and warns about.
  NeighbourCounts neighbour_counts(float radius_m) const;

 private:
  mutable std::mutex engines_mutex_;
  mutable std::list<std::pair<std::string, std::shared_ptr<const DchEngine>>> engines_;
  mutable std::map<float, NeighbourCounts> neighbour_counts_;  // under engines_mutex_
};

// Builds an object from object.submit parameters (already schema-validated). Throws ServiceError:
// invalid_params for inconsistent or unusable input, path_forbidden for paths outside the data
// directory, limit_exceeded for too many points. Expensive (mesh loading, decomposition,
// normal estimation): runs on a worker.
std::shared_ptr<StoredObject> build_object(const nlohmann::json& spec,
                                           const ObjectBuildContext& context);

}  // namespace graspd::server
