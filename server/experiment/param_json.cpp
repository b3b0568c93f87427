// param_json.cpp — see param_json.h.
#include "server/experiment/param_json.h"

namespace graspd {

nlohmann::json value_json(const ParamInfo& info, const std::vector<double>& stated) {
  auto one = [&](double v) -> nlohmann::json {
    switch (info.kind) {
      case ParamKind::flag:
        return v != 0.0;
      case ParamKind::choice:
        return value_text(info, v);
      case ParamKind::integer:
        return static_cast<long long>(v);
      default:
        return v;
    }
  };
  if (info.components == 1) return one(stated.at(0));
  nlohmann::json array = nlohmann::json::array();
  for (const double v : stated) array.push_back(one(v));
  return array;
}

std::vector<double> stated_of_json(const ParamInfo& info, const nlohmann::json& value) {
  auto one = [&](const nlohmann::json& v) -> double {
    switch (info.kind) {
      case ParamKind::flag:
        if (!v.is_boolean()) throw std::invalid_argument(info.name + " must be true or false");
        return v.get<bool>() ? 1.0 : 0.0;
      case ParamKind::choice:
        if (!v.is_string())
          throw std::invalid_argument(info.name + " must be one of its names, as a string");
        for (std::size_t i = 0; i < info.choices.size(); ++i)
          if (info.choices[i] == v.get<std::string>()) return static_cast<double>(i);
        throw std::invalid_argument(info.name + " must be one of " + choice_names(info));
      case ParamKind::integer:
        if (!v.is_number_integer()) throw std::invalid_argument(info.name + " must be an integer");
        return v.get<double>();
      default:
        if (!v.is_number()) throw std::invalid_argument(info.name + " must be a number");
        return v.get<double>();
    }
  };
  std::vector<double> stated;
  if (info.components == 1) {
    stated.push_back(one(value));
  } else {
    if (!value.is_array() || value.size() != static_cast<std::size_t>(info.components))
      throw std::invalid_argument(info.name + " must be an array of " +
                                  std::to_string(info.components) + " numbers");
    for (const nlohmann::json& v : value) stated.push_back(one(v));
  }
  for (const double v : stated) check_stated(info, v);
  return stated;
}

}  // namespace graspd
