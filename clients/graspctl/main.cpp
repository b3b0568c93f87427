// graspctl — the command-line client of graspd: one subcommand per method, human-readable
// output by default and the server's JSON with --json, a progress bar while following a job.
//
// Exit codes: 0 success; 1 the server answered with an error; 2 usage error; 3 no connection
// (or it broke); 4 a followed job ended failed or cancelled.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "client_session.h"
#include "experiment_command.h"
#include "rpc/rpc_client.h"

namespace {

using graspd::client::ConnectionError;
using graspd::client::RpcCallError;
using graspd::client::RpcClient;
using nlohmann::json;
using namespace graspd::graspctl;

std::vector<double> numbers(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || item.empty())
      throw CLI::ValidationError("'" + item + "' is not a number");
    out.push_back(v);
  }
  return out;
}

void print_object(const json& o) {
  std::printf("%-8s %-10s %-16s", o.value("id", "").c_str(), o.value("type", "").c_str(),
              o.value("name", "").c_str());
  if (o.contains("points")) std::printf(" %zu points", o["points"].get<std::size_t>());
  if (o.contains("triangles"))
    std::printf(" %zu triangles, %zu hull(s), %.3g kg", o["triangles"].get<std::size_t>(),
                o["hulls"].get<std::size_t>(), o["mass_kg"].get<double>());
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspctl — command-line client of the graspd experiment server"};
  app.require_subcommand(1);
  Options o;
  app.add_option("--connect", o.connect,
                 "tcp://HOST:PORT, HOST:PORT or unix:PATH (env GRASPD_CONNECT)");
  app.add_option("--data-dir", o.data_dir, "find the server through DIR/server.json");
  app.add_option("--token", o.token, "access token (for servers bound beyond loopback)")
      ->envname("GRASPD_TOKEN");
  app.add_flag("--json", o.json_output, "print the server's JSON result");
  app.add_option("--timeout", o.timeout_s, "seconds to wait for an answer (0: no limit)");

  std::function<int()> action;
  auto simple = [&](const std::string& name, const std::string& method, const std::string& help,
                    std::function<void(const json&)> human) {
    app.add_subcommand(name, help)->callback([&, method, human] {
      action = [&, method, human] {
        emit(o, open(o)->call(method), human);
        return 0;
      };
    });
  };
  simple("info", "server.info", "version, cores, limits, uptime", [](const json& r) {
    std::printf("graspd %s (protocol %s), pid %ld, %d workers on %d cores, up %.1f s\n",
                r.value("version", "").c_str(), r.value("protocol_version", "").c_str(),
                r["pid"].get<long>(), r["workers"].get<int>(), r["cores"].get<int>(),
                r["uptime_s"].get<double>());
    for (const auto& [k, v] : r["limits"].items())
      std::printf("  %-28s %s\n", k.c_str(), v.dump().c_str());
  });
  simple("health", "server.health", "liveness and load", [](const json& r) {
    std::printf("%s: %zu connections, %zu objects, %zu queued and %zu running jobs\n",
                r.value("status", "").c_str(), r["connections"].get<std::size_t>(),
                r["objects"].get<std::size_t>(), r["jobs"]["queued"].get<std::size_t>(),
                r["jobs"]["running"].get<std::size_t>());
  });
  simple("discover", "rpc.discover", "the OpenRPC document", [](const json& r) {
    for (const json& m : r["methods"])
      std::printf("%-20s %s\n", m.value("name", "").c_str(), m.value("summary", "").c_str());
  });

  // graspctl call METHOD [PARAMS]: any method with JSON parameters.
  std::string call_method, call_params = "{}";
  auto* call =
      app.add_subcommand("call", "call any method with JSON parameters; prints the JSON result");
  call->add_option("method", call_method)->required();
  call->add_option("params", call_params, "a JSON object");
  call->callback([&] {
    action = [&] {
      const json params = json::parse(call_params, nullptr, false);
      if (params.is_discarded()) throw CLI::ValidationError("params is not valid JSON");
      std::cout << open(o)->call(call_method, params).dump(2) << '\n';
      return 0;
    };
  });

  // Objects.
  auto* object = app.add_subcommand("object", "submit, list, get, delete objects");
  object->require_subcommand(1);
  std::string model, cloud_path, name, id;
  std::vector<double> box;
  std::string cylinder;
  double sphere = 0, mass = 0;
  auto* submit = object->add_subcommand("submit", "add an object");
  submit->add_option("--model", model, "stock name (drill, hammer, can) or a data-directory path");
  submit->add_option("--cloud", cloud_path, "a .pcd/.ply under the server's data directory");
  submit->add_option("--box", box, "a box X,Y,Z (m)")->delimiter(',')->expected(3);
  submit->add_option("--cylinder", cylinder, "a cylinder RADIUS,LENGTH (m)");
  submit->add_option("--sphere", sphere, "a sphere RADIUS (m)");
  submit->add_option("--name", name, "label");
  submit->add_option("--mass", mass, "mass in kg");
  submit->callback([&] {
    action = [&] {
      json p;
      if (!model.empty())
        p = {{"type", "model"}, {"source", model}};
      else if (!cloud_path.empty())
        p = {{"type", "cloud"}, {"path", cloud_path}};
      else if (!box.empty())
        p = {{"type", "primitive"}, {"shape", "box"}, {"size_m", box}};
      else if (!cylinder.empty()) {
        const auto v = numbers(cylinder);
        if (v.size() != 2) throw CLI::ValidationError("--cylinder needs RADIUS,LENGTH");
        p = {{"type", "primitive"}, {"shape", "cylinder"}, {"radius_m", v[0]}, {"length_m", v[1]}};
      } else if (sphere > 0)
        p = {{"type", "primitive"}, {"shape", "sphere"}, {"radius_m", sphere}};
      else
        throw CLI::ValidationError("give --model, --cloud, --box, --cylinder or --sphere");
      if (!name.empty()) p["name"] = name;
      if (mass > 0) p["mass_kg"] = mass;
      emit(o, open(o)->call("object.submit", p), print_object);
      return 0;
    };
  });
  object->add_subcommand("list", "every object")->callback([&] {
    action = [&] {
      emit(o, open(o)->call("object.list"), [](const json& r) {
        for (const json& x : r["objects"]) print_object(x);
      });
      return 0;
    };
  });
  for (const char* verb : {"get", "delete"}) {
    auto* sub = object->add_subcommand(verb, std::string(verb) + " one object");
    sub->add_option("id", id)->required();
    sub->callback([&, method = std::string("object.") + verb] {
      action = [&, method] {
        emit(o, open(o)->call(method, {{"object", id}}), [&](const json& r) {
          if (method == "object.get")
            print_object(r);
          else
            std::printf("deleted %s\n", id.c_str());
        });
        return 0;
      };
    });
  }

  // Capture and descriptors.
  bool noise = false;
  auto* capture =
      app.add_subcommand("capture", "sense a mesh object; store the cloud as a new object");
  capture->add_option("object", id)->required();
  capture->add_flag("--noise", noise, "Kinect-like noise");
  capture->callback([&] {
    action = [&] {
      emit(o, open(o)->call("cloud.capture", {{"object", id}, {"noise", noise}}),
           [](const json& r) {
             std::printf("%zu points stored as %s\n", r["points"].get<std::size_t>(),
                         r.value("object", "-").c_str());
           });
      return 0;
    };
  });
  std::string method = "dch", preset = "schulz2017-grasp", points_text, angles_text = "0", out;
  double radius = 0;
  auto* describe = app.add_subcommand("describe", "descriptors of a cloud object at points");
  describe->add_option("object", id)->required();
  describe->add_option("--points", points_text, "point indices I,J,K")->required();
  describe->add_option("--angles", angles_text, "roll angles in degrees A,B");
  describe->add_option("--method", method, "dch, shot, spin, fpfh");
  describe->add_option("--preset", preset, "DCH preset");
  describe->add_option("--radius", radius, "support radius (m)");
  describe->callback([&] {
    action = [&] {
      json p = {{"object", id},
                {"method", method},
                {"angles_deg", numbers(angles_text)},
                {"format", "json"}};
      json indices = json::array();
      for (const double v : numbers(points_text)) indices.push_back(static_cast<long>(v));
      p["points"] = indices;
      if (method == "dch") p["preset"] = preset;
      if (radius > 0) p["radius_m"] = radius;
      emit(o, open(o)->call("descriptor.compute", p), [](const json& r) {
        for (const json& v : r["values"]) {
          for (const json& x : v) std::printf("%s ", x.is_null() ? "nan" : x.dump().c_str());
          std::printf("\n");
        }
      });
      return 0;
    };
  });

  // Sweeps and jobs.
  std::vector<std::string> sweep_objects;
  int points_per_pose = 5;
  bool paper = false, follow_job = false;
  std::string key;
  std::int64_t seed = 1;
  auto* sweep = app.add_subcommand("sweep", "start a grasp sweep job");
  sweep->add_option("--object", sweep_objects, "mesh object id (repeatable)");
  sweep->add_option("--points", points_per_pose, "grasp points per pose");
  sweep->add_flag("--paper", paper, "the paper's 231-attempt data set");
  sweep->add_option("--seed", seed, "sampling seed");
  std::vector<std::string> poses;
  std::string angles;
  sweep->add_option("--pose", poses, "start orientation ROLL,PITCH,YAW in radians (repeatable)");
  sweep->add_option("--angles", angles, "roll angles in degrees A,B,… (default 0,45,90,135)");
  sweep->add_option("--key", key, "client key: retrying with it does not start a second job");
  sweep->add_flag("--follow", follow_job, "show progress until the job ends");
  sweep->callback([&] {
    action = [&] {
      json p = {{"seed", seed}};
      if (paper) p["paper"] = true;
      json pose_list = json::array();
      for (const std::string& text : poses) {
        const auto v = numbers(text);
        if (v.size() != 3)
          throw CLI::ValidationError("--pose needs ROLL,PITCH,YAW, got '" + text + "'");
        pose_list.push_back(v);
      }
      for (const std::string& x : sweep_objects) {
        json entry = {{"object", x}, {"points_per_pose", points_per_pose}};
        if (!pose_list.empty()) entry["poses"] = pose_list;
        p["objects"].push_back(entry);
      }
      if (!angles.empty()) p["angles_deg"] = numbers(angles);
      if (!key.empty()) p["client_key"] = key;
      auto client = open(o);
      const json started = client->call("sweep.start", p);
      if (!follow_job) {
        emit(o, started, [](const json& r) {
          std::printf("%s %s\n", r.value("job", "").c_str(), r.value("state", "").c_str());
        });
        return 0;
      }
      const json status = follow(*client, started["job"], o.json_output);
      emit(o, status, print_job);
      return status["state"] == "succeeded" ? 0 : 4;
    };
  });
  auto* job = app.add_subcommand("job", "status, list, cancel, results, follow");
  job->require_subcommand(1);
  for (const char* verb : {"status", "cancel", "follow"}) {
    auto* sub = job->add_subcommand(verb, std::string(verb) + " a job");
    sub->add_option("id", id)->required();
    sub->callback([&, verb = std::string(verb)] {
      action = [&, verb] {
        auto client = open(o);
        const json status = verb == "follow" ? follow(*client, id, o.json_output)
                                             : client->call("job." + verb, {{"job", id}});
        emit(o, status, print_job);
        return verb == "follow" && status["state"] != "succeeded" ? 4 : 0;
      };
    });
  }
  job->add_subcommand("list", "every job")->callback([&] {
    action = [&] {
      emit(o, open(o)->call("job.list"), [](const json& r) {
        for (const json& j : r["jobs"]) print_job(j);
      });
      return 0;
    };
  });
  auto* results = job->add_subcommand("results", "every attempt record as JSON lines");
  results->add_option("id", id)->required();
  results->add_option("--out", out, "write to this file instead of standard output");
  results->callback([&] {
    action = [&] {
      auto client = open(o);
      std::ofstream file;
      if (!out.empty()) file.open(out);
      std::ostream& sink = out.empty() ? std::cout : file;
      std::size_t written = 0;
      for (json offset = 0; !offset.is_null();) {
        const json page =
            client->call("job.results", {{"job", id}, {"offset", offset}, {"limit", 1000}});
        for (const json& r : page["records"]) sink << r.dump() << '\n', ++written;
        offset = page["next_offset"];
      }
      if (!out.empty()) std::fprintf(stderr, "%zu records written to %s\n", written, out.c_str());
      return 0;
    };
  });

  add_experiment_command(app, o, action);
  add_model_commands(app, o, action);

  try {
    app.parse(argc, argv);
    return action ? action() : 0;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is not an error
  } catch (const RpcCallError& e) {
    std::fprintf(stderr, "graspctl: server error %d: %s\n", e.code(), e.what());
    return 1;
  } catch (const ConnectionError& e) {
    std::fprintf(stderr, "graspctl: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspctl: %s\n", e.what());
    return 2;
  }
}
