// object_commands.cpp — graspctl object submit|list|get|delete, capture and describe: the
// objects a server holds, the clouds it senses, and descriptors at their points.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>

#include "clients/graspctl/commands.h"

namespace graspd::graspctl {
namespace {

using nlohmann::json;

void print_object(const json& o) {
  std::printf("%-8s %-10s %-16s", o.value("id", "").c_str(), o.value("type", "").c_str(),
              o.value("name", "").c_str());
  if (o.contains("points")) std::printf(" %zu points", o["points"].get<std::size_t>());
  if (o.contains("triangles"))
    std::printf(" %zu triangles, %zu hull(s), %.3g kg", o["triangles"].get<std::size_t>(),
                o["hulls"].get<std::size_t>(), o["mass_kg"].get<double>());
  std::printf("\n");
}

struct SubmitArgs {
  std::string model, cloud_path, name;
  std::vector<double> box, cylinder;
  double sphere = 0, mass = 0;
};

// object.submit's parameters from exactly one of the source flags.
json submit_params(const SubmitArgs& a) {
  json p;
  if (!a.model.empty())
    p = {{"type", "model"}, {"source", a.model}};
  else if (!a.cloud_path.empty())
    p = {{"type", "cloud"}, {"path", a.cloud_path}};
  else if (!a.box.empty())
    p = {{"type", "primitive"}, {"shape", "box"}, {"size_m", a.box}};
  else if (!a.cylinder.empty())
    p = {{"type", "primitive"},
         {"shape", "cylinder"},
         {"radius_m", a.cylinder[0]},
         {"length_m", a.cylinder[1]}};
  else if (a.sphere > 0)
    p = {{"type", "primitive"}, {"shape", "sphere"}, {"radius_m", a.sphere}};
  else
    throw CLI::ValidationError("give --model, --cloud, --box, --cylinder or --sphere");
  if (!a.name.empty()) p["name"] = a.name;
  if (a.mass > 0) p["mass_kg"] = a.mass;
  return p;
}

void add_object_group(CLI::App& app, const Options& o, Action& action) {
  auto* object = app.add_subcommand("object", "submit, list, get, delete objects");
  object->require_subcommand(1);

  auto args = std::make_shared<SubmitArgs>();
  auto* submit = object->add_subcommand("submit", "add an object");
  submit->add_option("--model", args->model,
                     "stock name (drill, hammer, can) or a data-directory path");
  submit->add_option("--cloud", args->cloud_path, "a .pcd/.ply under the server's data directory");
  submit->add_option("--box", args->box, "a box X,Y,Z (m)")->delimiter(',')->expected(3);
  submit->add_option("--cylinder", args->cylinder, "a cylinder RADIUS,LENGTH (m)")
      ->delimiter(',')
      ->expected(2);
  submit->add_option("--sphere", args->sphere, "a sphere RADIUS (m)");
  submit->add_option("--name", args->name, "label");
  submit->add_option("--mass-kg,--mass", args->mass, "mass in kg");
  submit->callback([&o, &action, args] {
    if (!args->cylinder.empty() && args->cylinder.size() != 2)
      throw CLI::ValidationError("--cylinder needs RADIUS,LENGTH");
    const json params = submit_params(*args);
    action = [&o, params] {
      emit(o, open(o)->call("object.submit", params), print_object);
      return 0;
    };
  });

  object->add_subcommand("list", "every object")->callback([&o, &action] {
    action = [&o] {
      emit(o, open(o)->call("object.list"), [](const json& r) {
        for (const json& x : r["objects"]) print_object(x);
      });
      return 0;
    };
  });

  auto id = std::make_shared<std::string>();
  for (const std::string verb : {"get", "delete"}) {
    auto* sub = object->add_subcommand(verb, verb + " one object");
    sub->add_option("id", *id)->required();
    sub->callback([&o, &action, id, verb] {
      action = [&o, id, verb] {
        emit(o, open(o)->call("object." + verb, {{"object", *id}}), [&](const json& r) {
          if (verb == "get")
            print_object(r);
          else
            std::printf("deleted %s\n", id->c_str());
        });
        return 0;
      };
    });
  }
}

void add_capture(CLI::App& app, const Options& o, Action& action) {
  struct CaptureArgs {
    std::string object, crop = "none", name;
    std::vector<double> pose, camera, look_at;
    bool noise = false, no_table = false;
    std::uint64_t seed = 1;
  };
  auto args = std::make_shared<CaptureArgs>();
  auto* capture =
      app.add_subcommand("capture", "sense a mesh object; store the cloud as a new object");
  capture->add_option("object", args->object)->required();
  capture
      ->add_option("--crop", args->crop,
                   "what of the view to keep: none (all of it), object (the points on the "
                   "object) or drop_plane (all but the support's plane, by RANSAC)")
      ->check(CLI::IsMember({"none", "object", "drop_plane"}))
      ->capture_default_str();
  capture
      ->add_option("--pose", args->pose,
                   "X,Y,CLEARANCE,ROLL,PITCH,YAW: position on the support (m), the lowest "
                   "point's height above it (m), orientation (rad)")
      ->expected(6)
      ->delimiter(',');
  capture->add_option("--camera", args->camera, "camera position X,Y,Z (m)")
      ->expected(3)
      ->delimiter(',');
  capture->add_option("--look-at", args->look_at, "the point the camera aims at X,Y,Z (m)")
      ->expected(3)
      ->delimiter(',');
  capture->add_flag("--no-table", args->no_table, "the object alone, resting on z = 0");
  capture->add_flag("--noise", args->noise, "Kinect-like noise");
  capture->add_option("--seed", args->seed, "noise seed")->capture_default_str();
  capture->add_option("--name", args->name, "label of the stored cloud");
  capture->callback([&o, &action, args] {
    action = [&o, args] {
      json params = {{"object", args->object},
                     {"noise", args->noise},
                     {"seed", args->seed},
                     {"crop", args->crop},
                     {"table", !args->no_table}};
      if (!args->pose.empty()) params["pose"] = args->pose;
      if (!args->camera.empty()) params["camera"] = args->camera;
      if (!args->look_at.empty()) params["look_at"] = args->look_at;
      if (!args->name.empty()) params["name"] = args->name;
      emit(o, open(o)->call("cloud.capture", params), [](const json& r) {
        std::printf("%zu points stored as %s", r["points"].get<std::size_t>(),
                    r.value("object", "-").c_str());
        if (const std::size_t cropped = r.value("cropped_points", std::size_t{0}); cropped > 0)
          std::printf(" (%zu cropped away)", cropped);
        std::printf("\n");
      });
      return 0;
    };
  });
}

// descriptor.compute's answer as rows labelled with their point and angle: CSV
// ("index,angle_deg,v0,…", invalid rows nan) or the JSON document `graspd describe` writes.
// `points` and `angles_deg` are the request's, in its order (every point at every angle).
void write_descriptor_rows(std::FILE* out, const std::string& format, const json& r,
                           const json& points, const json& angles_deg) {
  const std::size_t dim = r["dim"], angles = angles_deg.size();
  const json& values = r["values"];
  if (format == "json") {
    json doc = {{"method", r["method"]},        {"dim", dim},
                {"count", r["count"]},          {"parameters", r["parameters"]},
                {"descriptors", json::array()}, {"invalid", r["invalid"].size()}};
    std::map<std::size_t, std::string> status;
    for (std::size_t i = 0; i < r["invalid"].size(); ++i)
      status[r["invalid"][i]] = r["invalid_status"][i];
    for (std::size_t q = 0; q < values.size(); ++q)
      doc["descriptors"].push_back({{"index", points[q / angles]},
                                    {"angle_deg", angles_deg[q % angles]},
                                    {"status", status.count(q) ? status[q] : "ok"},
                                    {"values", status.count(q) ? json(nullptr) : values[q]}});
    std::fprintf(out, "%s\n", doc.dump().c_str());
    return;
  }
  // Shortest round-trip text, as graspd describe writes (the values are float32).
  auto text = [](auto v) {
    char buffer[64];
    return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
  };
  std::fprintf(out, "index,angle_deg");
  for (std::size_t d = 0; d < dim; ++d) std::fprintf(out, ",v%zu", d);
  std::fprintf(out, "\n");
  for (std::size_t q = 0; q < values.size(); ++q) {
    std::fprintf(out, "%s,%s", points[q / angles].dump().c_str(),
                 text(angles_deg[q % angles].get<double>()).c_str());
    for (const json& x : values[q])
      std::fprintf(out, ",%s", x.is_null() ? "nan" : text(x.get<float>()).c_str());
    std::fprintf(out, "\n");
  }
}

void add_describe(CLI::App& app, const Options& o, Action& action) {
  struct DescribeArgs {
    std::string object, method = "dch", preset = "schulz2017-grasp";
    std::vector<std::int64_t> points;
    std::vector<double> angles_deg{0.0};
    double radius_m = 0;
    std::vector<std::string> params;
    std::string out = "-", format, output;
  };
  auto args = std::make_shared<DescribeArgs>();
  auto* describe = app.add_subcommand("describe", "descriptors of a cloud object at points");
  describe->add_option("object", args->object)->required();
  describe->add_option("--points", args->points, "point indices I,J,K")->delimiter(',')->required();
  describe->add_option("--angle-deg", args->angles_deg, "roll angles in degrees A,B")
      ->delimiter(',');
  describe->add_option("--method", args->method, "dch, shot, spin, fpfh");
  describe->add_option("--preset", args->preset, "DCH preset");
  describe->add_option("--radius-m,--radius", args->radius_m, "support radius (m)")
      ->default_str("the preset's");
  describe
      ->add_option("--param", args->params,
                   "NAME=VALUE: any descriptor.compute parameter by its protocol name "
                   "(band_count=4, band_shape=full_line, axis=[0,0,1]; `graspctl discover` "
                   "lists them); VALUE is JSON, or else a string")
      ->default_str("none");
  describe->add_option("--out", args->out,
                       "write the rows here, labelled with point and angle (- for stdout)");
  describe
      ->add_option("--format", args->format, "csv or json (default: --out's extension, else csv)")
      ->check(CLI::IsMember({"csv", "json"}))
      ->default_str("from --out");
  describe
      ->add_option("--output", args->output,
                   "let the server write NAME in its data directory instead (.npy, .npz, "
                   ".csv, .json; .npy and .csv get NAME.json beside them)")
      ->excludes("--out");
  describe->callback([&o, &action, args] {
    json p = {{"object", args->object},
              {"method", args->method},
              {"points", args->points},
              {"angles_deg", args->angles_deg}};
    if (args->method == "dch") p["preset"] = args->preset;
    if (args->radius_m > 0) p["radius_m"] = args->radius_m;
    for (const std::string& given : args->params) {
      const auto eq = given.find('=');
      if (eq == std::string::npos || eq == 0)
        throw CLI::ValidationError("--param", "'" + given + "' is not NAME=VALUE");
      const json value = json::parse(given.substr(eq + 1), nullptr, false);
      p[given.substr(0, eq)] = value.is_discarded() ? json(given.substr(eq + 1)) : value;
    }
    std::string format = args->format;
    const auto dot = args->out.rfind('.');
    const std::string extension = dot == std::string::npos ? "" : args->out.substr(dot + 1);
    if (format.empty()) format = extension == "json" ? "json" : "csv";
    if ((extension == "csv" || extension == "json") && extension != format)
      throw CLI::ValidationError("--format", format + ", but --out '" + args->out + "' ends in ." +
                                                 extension + ": drop one, or make them agree");
    if (extension == "npy" || extension == "npz")
      throw CLI::ValidationError("--out", "graspctl writes csv or json; for ." + extension +
                                              " give --output NAME, which the server writes");
    if (!args->output.empty())
      p["output"] = args->output;
    else
      p["format"] = "json";
    action = [&o, args, p, format] {
      const json r = open(o)->call("descriptor.compute", p);
      if (!args->output.empty() || o.json_output) {
        emit(o, r,
             [](const json& result) { std::printf("%s\n", result.value("output", "").c_str()); });
        return 0;
      }
      std::FILE* out = args->out == "-" ? stdout : std::fopen(args->out.c_str(), "w");
      if (!out) throw std::runtime_error("cannot open '" + args->out + "' for writing");
      write_descriptor_rows(out, format, r, p["points"], p["angles_deg"]);
      if (out != stdout && std::fclose(out) != 0)
        throw std::runtime_error("writing '" + args->out + "' failed");
      return 0;
    };
  });
}

}  // namespace

void add_object_commands(CLI::App& app, const Options& o, Action& action) {
  add_object_group(app, o, action);
  add_capture(app, o, action);
  add_describe(app, o, action);
}

}  // namespace graspd::graspctl
