// normals.cpp — `graspd normals`: estimate (optionally after smoothing) and store normals, so
// later runs can use `describe --normals file` without re-estimating them.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "server/commands/cloud_preparation.h"
#include "server/commands/commands.h"
#include "server/commands/number_validators.h"

namespace graspd::commands {

void add_normals_command(CLI::App& app, int& exit_code) {
  struct Options {
    CloudPreparation cloud;
    std::string out;
  };
  auto options = std::make_shared<Options>();
  options->cloud.normals_source = "estimate";
  CLI::App* cmd =
      app.add_subcommand("normals", "estimate normals and write the cloud with them as PCD");
  cmd->add_option("cloud", options->cloud.path, "point cloud (.pcd or .ply)")->required();
  cmd->add_option(
         "--out", options->out,
         "output .pcd: the input's points, organisation (rows × columns) and other fields (rgb…), "
         "with the normals")
      ->required();
  cmd->add_option("--threads", options->cloud.threads, "worker threads (0 = all cores)")
      ->check(thread_count());
  add_cloud_options(*cmd, options->cloud);
  cmd->callback([options, &exit_code] {
    run_guarded("normals", exit_code, [&] {
      PreparedCloud prepared = load_cloud(options->cloud);
      complete_normals(options->cloud, prepared);
      std::cerr << describe_preparation(prepared);
      // The file's shape and other fields stay, so an index means the same point in both
      // files; PCL's curvature belongs to the old normals.
      CloudFileLayout layout = prepared.load.layout;
      if (prepared.normals_estimated) remove_field(layout, "curvature");
      write_point_cloud_pcd(options->out, prepared.cloud, layout);
      std::cerr << "wrote " << options->out << " (" << prepared.cloud.size() << " points";
      if (layout.height > 1)
        std::cerr << " in a " << layout.width << " × " << layout.height << " frame";
      std::cerr << ")\n";
      return 0;
    });
  });
}

}  // namespace graspd::commands
