// handlers_descriptors.cpp — descriptor.compute: DCH (engines cached per cloud and parameters)
// and the PCL baselines at chosen points and roll angles. Runs on a worker; large DCH requests
// spread over every worker. In order: the parameters, the queries, the descriptors, the
// summary every answer has, then the values into a file or into the answer.
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/features/compute_descriptors.h"
#include "core/features/dch_fields.h"
#include "core/geometry/angles.h"
#include "core/io/descriptor_writer.h"
#include "proto/base64.h"
#include "server/daemon/cloud_points.h"
#include "server/daemon/dispatcher.h"
#include "server/daemon/output_file.h"
#include "server/experiment/descriptor_parameters.h"
#include "server/experiment/param_json.h"

namespace graspd::server {
namespace {

using nlohmann::json;
using proto::ErrorCode;
using proto::RpcError;

constexpr std::size_t kInlineLimit = 4096;  // numbers; more go as base64 under "auto"

constexpr std::size_t kChunkQueries = 2048;  // DCH requests are split into chunks of this size

// DCH for many queries on every worker, in chunks (TaskPool::run_shared). Queries are
// independent, so the result is bit-identical to one call.
void compute_dch_parallel(Services& s, const DchEngine& engine, int dim,
                          const std::vector<DescriptorQuery>& queries, DescriptorSet& set) {
  set.values.resize(dim, static_cast<Eigen::Index>(queries.size()));
  set.status.assign(queries.size(), DescriptorStatus::ok);
  const std::size_t chunks = (queries.size() + kChunkQueries - 1) / kChunkQueries;
  s.pool.run_shared(
      chunks,
      [&](std::size_t c) {
        const std::size_t first = c * kChunkQueries;
        const std::size_t n = std::min(kChunkQueries, queries.size() - first);
        DescriptorSet part;
        engine.compute(std::span(queries.data() + first, n), part, {1, {}});
        // Chunks write disjoint columns.
        set.values.middleCols(static_cast<Eigen::Index>(first), static_cast<Eigen::Index>(n)) =
            part.values;
        std::copy(part.status.begin(), part.status.end(),
                  set.status.begin() + static_cast<std::ptrdiff_t>(first));
      },
      /*interactive=*/true);
}

using proto::throw_invalid_params;

// The preset, then every DCH field the request names (core/features/dch_fields.h).
DescriptorParams descriptor_params(const json& p) {
  DescriptorParams params;
  params.method = *parse_descriptor_method(p.value("method", "dch"));
  DchParams& d = params.dch;
  if (params.method != DescriptorMethod::dch)
    for (const DchField& f : dch_fields())
      if (f.name != "radius_m" && p.contains(f.name))
        throw_invalid_params(f.name + " is a DCH parameter; method " +
                             p["method"].get<std::string>() + " takes only radius_m");
  try {
    d = dch_preset(p.value("preset", "schulz2017-grasp"));
    apply_named_fields(dch_fields(), p, d);
    if (params.method == DescriptorMethod::dch) validate(d);
  } catch (const std::invalid_argument& e) {
    throw_invalid_params(e.what());
  }
  params.baseline.radius_m = d.radius_m;
  return params;
}

// The queries of a request: every point at every roll angle, in that order.
struct Queries {
  std::vector<DescriptorQuery> list;
  std::size_t angles = 0;  // per point
};

Queries build_queries(const PointCloud& cloud, const json& p, const DescriptorParams& params,
                      const Limits& limits) {
  const std::vector<std::uint32_t> columns = resolve_points(cloud, p);
  std::vector<float> angles_rad;
  for (const json& a : p.value("angles_deg", json::array({0.0})))  // in ±360: the table's rule
    angles_rad.push_back(static_cast<float>(a.get<double>() * kRadiansPerDegree));
  const std::size_t count = columns.size() * angles_rad.size();
  if (count > limits.max_descriptor_queries)
    throw RpcError(ErrorCode::limit_exceeded,
                   std::to_string(count) + " queries (points × angles) exceed the limit of " +
                       std::to_string(limits.max_descriptor_queries));
  const bool effector =
      params.method == DescriptorMethod::dch && params.dch.frame.kind == FrameKind::effector;
  if (effector && (!p.contains("effector_axes") || p["effector_axes"].size() != 3 * columns.size()))
    throw_invalid_params(
        "frame effector needs 'effector_axes': the gripper's Z axis x,y,z for each point");
  Queries queries;
  queries.angles = angles_rad.size();
  queries.list.reserve(count);
  for (std::size_t i = 0; i < columns.size(); ++i)
    for (const float angle : angles_rad) {
      DescriptorQuery q{columns[i], angle, {}};
      if (effector) {
        const json& a = p["effector_axes"];
        q.effector_axis = {a[3 * i].get<float>(), a[3 * i + 1].get<float>(),
                           a[3 * i + 2].get<float>()};
      }
      queries.list.push_back(q);
    }
  return queries;
}

// DCH through the object's cached engine (keyed by the parameters alone), on every worker for
// large requests; the baselines in one PCL call.
DescriptorSet compute_set(Services& s, const StoredObject& object, const DescriptorParams& params,
                          const std::vector<DescriptorQuery>& queries) {
  DescriptorSet set;
  try {
    if (params.method == DescriptorMethod::dch) {
      const auto engine = object.dch_engine(params.dch, dch_params_key(params.dch));
      if (queries.size() >= 2 * kChunkQueries)
        compute_dch_parallel(s, *engine, dch_length(params.dch), queries, set);
      else
        engine->compute(queries, set, {1, {}});
    } else {
      set = compute_descriptors(*object.cloud, queries, params, {1, {}});
    }
  } catch (const std::invalid_argument& e) {
    throw_invalid_params(e.what());
  }
  return set;
}

// What every answer says: the shape, the status of each query, and with `coordinates` the
// point chosen for each.
json summary_of(const StoredObject& object, const json& p, const Queries& queries,
                const DescriptorSet& set) {
  const std::size_t dim = static_cast<std::size_t>(set.values.rows()), count = queries.list.size();
  json out = {{"object", object.id},
              {"method", p.value("method", "dch")},
              {"dim", dim},
              {"count", count},
              {"shape", {count, dim}}};
  json point_of_query = json::array(), invalid = json::array(), invalid_status = json::array();
  std::map<std::string, std::size_t> counts;
  for (std::size_t q = 0; q < count; ++q) {
    const auto status = set.status[q];
    ++counts[std::string(to_string(status))];
    if (status != DescriptorStatus::ok) {
      invalid.push_back(q);
      invalid_status.push_back(std::string(to_string(status)));
    }
    if (p.contains("coordinates") && q % queries.angles == 0)
      point_of_query.push_back(object.cloud->original_index(queries.list[q].point));
  }
  out["status_counts"] = counts;
  out["invalid"] = invalid;
  out["invalid_status"] = invalid_status;
  if (p.contains("coordinates")) out["points"] = point_of_query;
  return out;
}

// The descriptors into the client's file, and for .csv and .npy (which cannot hold them) the
// rows and parameters into FILE.json beside it; each appears only when complete.
void write_to_file(const OutputTarget& target, const std::optional<OutputTarget>& sidecar,
                   DescriptorFormat format, const StoredObject& object,
                   const std::vector<DescriptorQuery>& queries, const DescriptorSet& set,
                   const DescriptorParams& params, const std::string& parameters) {
  std::vector<std::uint32_t> indices;
  std::vector<float> angles;
  for (const DescriptorQuery& q : queries) {
    indices.push_back(object.cloud->original_index(q.point));
    angles.push_back(static_cast<float>(q.angle_rad / kRadiansPerDegree));
  }
  const auto method = std::string(to_string(params.method));
  std::string sidecar_text;
  std::vector<OutputContents> files{
      {&target, [&](std::ostream& file) {
         DescriptorStreamWriter writer(file, format, method, static_cast<int>(set.values.rows()),
                                       queries.size(), parameters);
         writer.write(set, {indices, angles});
         writer.finish();
         if (sidecar) sidecar_text = writer.sidecar_json(target.name);
       }}};
  // Written second, after the descriptors gave its text; neither file appears without the other.
  if (sidecar) files.push_back({&*sidecar, [&](std::ostream& file) { file << sidecar_text; }});
  write_output_files(files);
}

// The values in the answer: JSON arrays (invalid rows null) or base64 float32.
void add_values(json& out, const DescriptorSet& set, const std::string& format) {
  const auto dim = static_cast<std::size_t>(set.values.rows());
  const auto count = static_cast<std::size_t>(set.values.cols());
  const bool inline_json = format == "json" || (format == "auto" && dim * count <= kInlineLimit);
  if (!inline_json) {
    // Column-major dim × count is row-major count × dim: one descriptor after another.
    out["values_base64"] = proto::encode_float32({set.values.data(), dim * count});
    return;
  }
  json values = json::array();
  for (std::size_t q = 0; q < count; ++q) {
    json column = json::array();
    for (std::size_t k = 0; k < dim; ++k) {
      const float v = set.values(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(q));
      column.push_back(std::isfinite(v) ? json(v) : json(nullptr));
    }
    values.push_back(std::move(column));
  }
  out["values"] = std::move(values);
}

json compute(Services& s, const json& p) {
  const auto object = s.objects.get(p["object"]);
  if (!object->cloud)
    throw_invalid_params("'" + object->id +
                         "' is a mesh; descriptors need a cloud object (cloud.capture makes one)");
  const DescriptorParams params = descriptor_params(p);
  const Queries queries = build_queries(*object->cloud, p, params, s.config.limits);
  // The output name is checked before any work: a refused name costs nothing.
  std::optional<OutputTarget> output_target;
  std::optional<DescriptorFormat> output_format;
  std::optional<OutputTarget> sidecar_target;
  if (p.contains("output")) {
    const std::string name = p["output"].get<std::string>();
    output_target = check_output_path(s.config.data_dir, name);
    output_format = descriptor_format_of_path(output_target->name);
    if (!output_format) throw_invalid_params("'output' must end in .npy, .npz, .csv or .json");
    if (*output_format == DescriptorFormat::csv || *output_format == DescriptorFormat::npy)
      sidecar_target = check_output_path(s.config.data_dir, sidecar_path(name));
  }
  const DescriptorSet set = compute_set(s, *object, params, queries.list);
  json out = summary_of(*object, p, queries, set);
  // What computed them, as descriptor files carry it: a client can label what it keeps.
  out["parameters"] = descriptor_parameters_json(params, p.value("preset", "schulz2017-grasp"),
                                                 {{"object", object->id}, {"name", object->name}});
  // A radius that does not fit the cloud's scale (a cloud in millimetres) still gives `ok`
  // descriptors: the counts are always sent, and a misfit is said plainly.
  const auto radius = static_cast<float>(
      params.method == DescriptorMethod::dch ? params.dch.radius_m : params.baseline.radius_m);
  const NeighbourCounts neighbours = object->neighbour_counts(radius);
  out["neighbours"] = {{"radius_m", neighbours.radius_m},
                       {"median", neighbours.median},
                       {"p5", neighbours.p5},
                       {"p95", neighbours.p95},
                       {"sampled", neighbours.sampled}};
  if (const std::string warning = radius_scale_warning(*object->cloud, neighbours);
      !warning.empty())
    out["warnings"] = json::array({warning});
  if (output_target) {
    write_to_file(*output_target, sidecar_target, *output_format, *object, queries.list, set,
                  params, out["parameters"].dump());
    out["output"] = output_target->client_path;
    if (sidecar_target) out["sidecar"] = sidecar_target->client_path;
  } else {
    add_values(out, set, p.value("format", "auto"));
  }
  return out;
}

}  // namespace

void add_descriptor_handlers(HandlerTable& table, Services& s) {
  table["descriptor.compute"] = [&s](const json& params, ClientSession&) {
    return compute(s, params);
  };
}

}  // namespace graspd::server
