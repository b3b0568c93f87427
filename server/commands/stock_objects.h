// stock_objects.h — where the graspd binary finds its stock models (the `data/objects` tree:
// the table, the paper's objects, the Gazebo meshes) when --objects-dir is not given.
#pragma once

#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace graspd::commands {

// The installed copy beside the binary (PREFIX/share/graspd/data/objects for PREFIX/bin/graspd,
// what `cmake --install` lays out and the container image holds) when it exists, else the
// source tree's data/objects this binary was built from.
std::string stock_objects_dir();

// The two flags of every command that loads objects for Bullet: --objects-dir (where names are
// looked up) and --cache-dir (convex decompositions; "" for none).
void add_object_folder_options(CLI::App& command, std::string& objects_dir, std::string& cache_dir);

}  // namespace graspd::commands
