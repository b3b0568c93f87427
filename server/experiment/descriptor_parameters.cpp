// descriptor_parameters.cpp — see descriptor_parameters.h.
#include "server/experiment/descriptor_parameters.h"

#include "core/features/dch_fields.h"
#include "server/experiment/param_json.h"

namespace graspd {

nlohmann::json descriptor_parameters_json(const DescriptorParams& params, const std::string& preset,
                                          nlohmann::json source) {
  nlohmann::json out = {{"graspd_version", GRASPD_VERSION},
                        {"method", std::string(to_string(params.method))},
                        {"source", std::move(source)}};
  if (params.method == DescriptorMethod::dch) {
    out["preset"] = preset;
    out["dch"] = fields_json(dch_fields(), params.dch);
  } else {
    out["radius_m"] = params.baseline.radius_m;
  }
  return out;
}

std::string sidecar_path(const std::string& descriptor_path) {
  return descriptor_path + ".json";
}

}  // namespace graspd
