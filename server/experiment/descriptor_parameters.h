// descriptor_parameters.h — what computed a set of descriptors, as the JSON object that descriptor
// files carry (core/io/descriptor_writer.h: inside .json and .npz files, beside .csv and .npy),
// so that a file alone says what it holds: the graspd version, the method, and every parameter
// (for DCH the preset and each row of the DCH table; for the baselines the radius).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/features/compute_descriptors.h"

namespace graspd {

// `preset` names the DCH preset the parameters started from; `source` says what was described
// (a cloud file and its normals, a server object), and is stored as is.
nlohmann::json descriptor_parameters_json(const DescriptorParams& params, const std::string& preset,
                                          nlohmann::json source);

// The sidecar's name for a descriptor file: "scene.npy" → "scene.npy.json".
std::string sidecar_path(const std::string& descriptor_path);

}  // namespace graspd
