// methods.cpp — the method table (methods.h), assembled from its groups (method_groups.h),
// and what the groups share. proto/README.md explains each method with an example; a test
// checks those examples.
#include "proto/methods.h"

#include <string>
#include <string_view>

#include "proto/method_groups.h"

namespace graspd::proto {
namespace method_groups {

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
json job_status_schema(bool with_cancel_requested) {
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
                               {"paused?", "string"},
                               {"task_progress?", "number"}});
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

}  // namespace method_groups

const std::vector<MethodSpec>& method_specs() {
  static const std::vector<MethodSpec> specs = [] {
    std::vector<MethodSpec> m;
    method_groups::server_methods(m);
    method_groups::object_methods(m);
    method_groups::descriptor_methods(m);
    method_groups::job_methods(m);
    method_groups::model_methods(m);
    return m;
  }();
  return specs;
}

const MethodSpec* find_method(std::string_view name) {
  for (const MethodSpec& m : method_specs())
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace graspd::proto
