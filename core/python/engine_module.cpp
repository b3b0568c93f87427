// engine_module.cpp — graspd_engine, the descriptor engine as an in-process Python module
// (pybind11): NumPy points and normals in, DCH, SHOT, Spin Image or FPFH matrices out, with no
// server. The same functions the server's descriptor.compute runs (core/features), with the same
// parameter names (core/features/dch_fields.h) and defaults, so a matrix computed here is
// bit-identical to the one descriptor.compute returns for the same cloud (tests/core/python).
//
// Arrays: points and normals are n × 3 (any float dtype, copied to float32: a C-contiguous
// n × 3 float32 array has the memory of the engine's 3 × n column-major matrix); a descriptor
// matrix is queries × dim float32, a row per query, NaN where the status is not "ok". Queries run
// point-major (each point at each roll angle), as the server orders them. The GIL is released
// while the engine computes; the functions may be called from several Python threads at once.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/features/compute_descriptors.h"
#include "core/features/dch_fields.h"
#include "core/features/normals.h"
#include "core/geometry/angles.h"
#include "core/io/cloud_io.h"

namespace py = pybind11;

namespace graspd {
namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// `value` as a T, or std::invalid_argument (a ValueError) saying what `what` takes: pybind11's
// own cast_error would reach Python as a RuntimeError without the argument's name.
template <class T>
T cast_as(const py::handle& value, const std::string& what) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    std::string given = py::repr(value).cast<std::string>();
    if (given.size() > 60) given = given.substr(0, 57) + "...";
    throw std::invalid_argument(what + " (got " + given + ")");
  }
}

// "(4, 2)", as NumPy prints a shape.
std::string shape_text(const FloatArray& array) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d)
    text += (d ? ", " : "") + std::to_string(array.shape(d));
  return text + (array.ndim() == 1 ? ",)" : ")");
}

// An n × 3 array (or a flat one of 3n values) as a 3 × n matrix.
Eigen::Matrix3Xf matrix3x(const FloatArray& array, const char* what) {
  const bool rows_of_three = array.ndim() == 2 && array.shape(1) == 3;
  const bool flat = array.ndim() == 1 && array.shape(0) % 3 == 0;
  if (!rows_of_three && !flat)
    throw std::invalid_argument(std::string(what) + " must be an n × 3 array, got shape " +
                                shape_text(array));
  const Eigen::Index n = static_cast<Eigen::Index>(array.size() / 3);
  Eigen::Matrix3Xf m(3, n);
  std::memcpy(m.data(), array.data(), sizeof(float) * static_cast<std::size_t>(array.size()));
  return m;
}

// A column-major dim × count matrix (descriptors, or 3 × n points) as count × dim rows: the
// same memory.
template <class Matrix>
FloatArray rows_of(const Matrix& columns) {
  FloatArray out({columns.cols(), columns.rows()});
  std::memcpy(out.mutable_data(), columns.data(),
              sizeof(float) * static_cast<std::size_t>(columns.size()));
  return out;
}

// The points of a cloud: n × 3, at least one, every coordinate finite.
PointCloud points_of(const FloatArray& points) {
  PointCloud cloud;
  cloud.points = matrix3x(points, "points");
  if (cloud.empty()) throw std::invalid_argument("points: the cloud is empty");
  if (!cloud.points.allFinite())
    throw std::invalid_argument("points: every coordinate must be finite (drop NaN points first)");
  return cloud;
}

PointCloud cloud_of(const FloatArray& points, const py::object& normals) {
  PointCloud cloud = points_of(points);
  if (normals.is_none()) {
    estimate_normals(cloud);  // as the server does for a cloud submitted without normals
    return cloud;
  }
  cloud.normals =
      matrix3x(cast_as<FloatArray>(normals, "normals must be an n × 3 array"), "normals");
  if (cloud.normals.cols() != cloud.points.cols())
    throw std::invalid_argument("normals: " + std::to_string(cloud.normals.cols()) + " rows for " +
                                std::to_string(cloud.size()) + " points");
  if (const auto first = first_invalid_normal(cloud))
    throw std::invalid_argument(invalid_normals_message("normals", cloud, *first));
  return cloud;
}

// A keyword argument as the stated value of a table row: a number, a bool, or a choice's name.
double stated_value(const ParamInfo& field, const py::handle& value, const std::string& name) {
  if (py::isinstance<py::str>(value)) return parse_stated(field, value.cast<std::string>(), name);
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? 1.0 : 0.0;
  return cast_as<double>(value, name + " takes a number");
}

// The preset, then every DCH field named in `params` (the server's rule: a baseline takes only
// radius_m).
DescriptorParams descriptor_params(const std::string& method_name, const std::string& preset,
                                   const py::dict& params) {
  DescriptorParams out;
  const auto method = parse_descriptor_method(method_name);
  if (!method)
    throw std::invalid_argument("method must be dch, shot, spin or fpfh, got '" + method_name +
                                "'");
  out.method = *method;
  out.dch = dch_preset(preset);
  for (const auto& [key, value] : params) {
    const std::string name = key.cast<std::string>();
    const DchField* field = find_field(dch_fields(), name);
    if (!field)
      throw std::invalid_argument("unknown parameter '" + name +
                                  "'; DCH takes: " + field_names(dch_fields()));
    if (out.method != DescriptorMethod::dch && name != "radius_m")
      throw std::invalid_argument(name + " is a DCH parameter; method " + method_name +
                                  " takes only radius_m");
    if (field->components == 1) {
      set_value(out.dch, *field, stated_value(*field, value, name));
      continue;
    }
    const auto parts = cast_as<std::vector<double>>(value, name + " takes a list of numbers");
    if (parts.size() != static_cast<std::size_t>(field->components))
      throw std::invalid_argument(name + " takes " + std::to_string(field->components) +
                                  " numbers");
    for (int c = 0; c < field->components; ++c)
      set_value(out.dch, *field, parts[static_cast<std::size_t>(c)], c);
  }
  if (out.method == DescriptorMethod::dch) validate(out.dch);
  out.baseline.radius_m = out.dch.radius_m;
  return out;
}

std::vector<DescriptorQuery> queries_of(const PointCloud& cloud, const py::object& indices,
                                        const std::vector<double>& angles_deg,
                                        const py::object& effector_axes, bool effector) {
  std::vector<std::uint32_t> points;
  if (indices.is_none()) {
    points.resize(cloud.size());
    for (std::size_t i = 0; i < points.size(); ++i) points[i] = static_cast<std::uint32_t>(i);
  } else {
    for (const long long i :
         cast_as<std::vector<long long>>(indices, "indices must be a list of whole numbers")) {
      if (i < 0 || static_cast<std::size_t>(i) >= cloud.size())
        throw std::invalid_argument("index " + std::to_string(i) + " is outside the cloud's " +
                                    std::to_string(cloud.size()) + " points");
      points.push_back(static_cast<std::uint32_t>(i));
    }
  }
  if (angles_deg.empty()) throw std::invalid_argument("angles_deg: give at least one angle");
  for (const double angle : angles_deg)
    if (!std::isfinite(angle) || std::abs(angle) > 360.0)
      throw std::invalid_argument("angles_deg must be finite and in -360…360");
  Eigen::Matrix3Xf axes;
  if (effector) {
    if (effector_axes.is_none())
      throw std::invalid_argument(
          "frame effector needs effector_axes: the gripper's Z axis for each point (n × 3)");
    axes = matrix3x(cast_as<FloatArray>(effector_axes, "effector_axes must be an n × 3 array"),
                    "effector_axes");
    if (axes.cols() != static_cast<Eigen::Index>(points.size()))
      throw std::invalid_argument("effector_axes: one axis per point, got " +
                                  std::to_string(axes.cols()) + " for " +
                                  std::to_string(points.size()));
  }
  std::vector<DescriptorQuery> queries;
  queries.reserve(points.size() * angles_deg.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (const double angle : angles_deg) {
      DescriptorQuery q{points[i], static_cast<float>(angle * kRadiansPerDegree), {}};
      if (effector) q.effector_axis = axes.col(static_cast<Eigen::Index>(i));
      queries.push_back(q);
    }
  return queries;
}

py::tuple descriptors(const FloatArray& points, const py::object& normals,
                      const py::object& indices, const std::string& method,
                      const std::string& preset, const std::vector<double>& angles_deg,
                      const py::object& effector_axes, int threads, const py::kwargs& params) {
  const DescriptorParams p = descriptor_params(method, preset, params);
  const PointCloud cloud = cloud_of(points, normals);
  const bool effector =
      p.method == DescriptorMethod::dch && p.dch.frame.kind == FrameKind::effector;
  const auto queries = queries_of(cloud, indices, angles_deg, effector_axes, effector);
  DescriptorSet set;
  {
    py::gil_scoped_release unlocked;
    set = compute_descriptors(cloud, queries, p, {threads, {}});
  }
  py::list status;
  for (const DescriptorStatus s : set.status) status.append(std::string(to_string(s)));
  return py::make_tuple(rows_of(set.values), status);
}

FloatArray normals_of(const FloatArray& points, int k_neighbours, float radius_m,
                      const py::object& viewpoint, int threads) {
  PointCloud cloud = points_of(points);
  if (!viewpoint.is_none()) {
    const auto v = cast_as<std::vector<float>>(viewpoint, "viewpoint takes x, y, z");
    if (v.size() != 3) throw std::invalid_argument("viewpoint takes x, y, z");
    cloud.sensor_origin = Eigen::Vector3f(v[0], v[1], v[2]);
  }
  {
    py::gil_scoped_release unlocked;
    estimate_normals(cloud, {k_neighbours, radius_m, NormalOrientation::automatic}, threads);
  }
  return rows_of(cloud.normals);
}

py::tuple read_cloud(const std::string& path) {
  const PointCloud cloud = read_point_cloud(path);
  py::object normals = py::none();
  if (cloud.has_normals()) normals = rows_of(cloud.normals);
  return py::make_tuple(rows_of(cloud.points), normals);
}

// Each DCH parameter as the server's specs state it: name, unit, range, help, the preset's value.
py::list parameters(const std::string& preset) {
  const DchParams values = dch_preset(preset);
  py::list rows;
  for (const DchField& f : dch_fields()) {
    py::dict row;
    row["name"] = f.name;
    row["unit"] = f.unit;
    row["min"] = f.min;
    row["max"] = f.max;
    row["help"] = f.help;
    if (!f.choices.empty()) row["choices"] = f.choices;
    if (f.components == 1) {
      const double v = get_value(values, f);
      switch (f.kind) {
        case ParamKind::choice:
          row["default"] = f.choices[static_cast<std::size_t>(v)];
          break;
        case ParamKind::flag:
          row["default"] = v != 0.0;
          break;
        case ParamKind::integer:
          row["default"] = static_cast<long long>(v);
          break;
        case ParamKind::real:
          row["default"] = v;
          break;
      }
    } else {
      std::vector<double> v;
      for (int c = 0; c < f.components; ++c) v.push_back(get_value(values, f, c));
      row["default"] = v;
    }
    rows.append(row);
  }
  return rows;
}

int length(const std::string& method, const std::string& preset, const py::kwargs& params) {
  return descriptor_length(descriptor_params(method, preset, params));
}

}  // namespace
}  // namespace graspd

PYBIND11_MODULE(graspd_engine, m) {
  using namespace graspd;
  m.doc() =
      "graspd's descriptor engine in process: DCH (the paper's descriptor, with the authors' "
      "presets) and PCL's SHOT, Spin Image and FPFH on NumPy clouds, no server needed.";
  m.attr("__version__") = GRASPD_VERSION;
  m.def("descriptors", &descriptors, py::arg("points"), py::arg("normals") = py::none(),
        py::kw_only(), py::arg("indices") = py::none(), py::arg("method") = "dch",
        py::arg("preset") = "schulz2017-grasp", py::arg("angles_deg") = std::vector<double>{0.0},
        py::arg("effector_axes") = py::none(), py::arg("threads") = 0,
        "descriptors(points, normals=None, *, indices=None, method='dch', "
        "preset='schulz2017-grasp', angles_deg=[0], effector_axes=None, threads=0, **params)\n\n"
        "Returns (X, status): X is queries × dim float32, a row per query (each index at each "
        "roll angle, point-major), NaN where status[i] is not 'ok'. points and normals are n × 3 "
        "in metres; without normals they are estimated as the server does (10 nearest points, "
        "oriented outward). params are DCH parameters by name (parameters() lists them), "
        "radius_m only for the baselines. threads <= 0 uses every core; the result is the same "
        "for any count.");
  m.def("estimate_normals", &normals_of, py::arg("points"), py::kw_only(),
        py::arg("k_neighbours") = 10, py::arg("radius_m") = 0.0f, py::arg("viewpoint") = py::none(),
        py::arg("threads") = 0,
        "PCA normals (n × 3 float32; NaN rows where no plane fits), toward viewpoint when given, "
        "else away from the centroid.");
  m.def("read_cloud", &read_cloud, py::arg("path"),
        "A .pcd or .ply file as (points n × 3, normals n × 3 or None); NaN points are dropped.");
  m.def("parameters", &parameters, py::arg("preset") = "schulz2017-grasp",
        "The DCH parameters: name, unit, min, max, help, choices and the preset's default.");
  m.def("presets", &dch_preset_names, "The DCH presets' names.");
  m.def("descriptor_length", &length, py::arg("method") = "dch",
        py::arg("preset") = "schulz2017-grasp", "Values per descriptor for a method and params.");
}
