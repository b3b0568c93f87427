// stock_objects.h — where the graspd binary finds its stock models (the `data/objects` tree:
// the table, the paper's objects, the Gazebo meshes) when --objects-dir is not given.
#pragma once

#include <string>

namespace graspd::commands {

// The installed copy beside the binary (PREFIX/share/graspd/data/objects for PREFIX/bin/graspd,
// what `cmake --install` lays out and the container image holds) when it exists, else the
// source tree's data/objects this binary was built from.
std::string stock_objects_dir();

}  // namespace graspd::commands
