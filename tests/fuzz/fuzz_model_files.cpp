// fuzz_model_files.cpp — libFuzzer target: a URDF or Gazebo SDF file as object.submit's model
// `source` names one (the first byte picks which), written to a private temporary folder since
// the readers take paths. Only the files themselves are parsed (read_urdf, read_gazebo_model):
// the meshes they name are not opened. They may only throw std::runtime_error, and what they
// return has finite poses, positive sizes and a mesh path for every mesh.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "fuzz_support.h"

#include "physics/objects/gazebo_model.h"
#include "physics/objects/urdf_model.h"

namespace {

void check(const graspd::GazeboModel& model) {
  for (const graspd::CollisionGeometry& c : model.collisions) {
    if (!c.pose.rotation.allFinite() || !c.pose.translation.allFinite())
      graspd::fuzz::fail("a collision pose is not finite");
    if (c.kind == graspd::GeometryKind::mesh && c.mesh_path.empty())
      graspd::fuzz::fail("a mesh collision without a path");
  }
  if (!model.is_static && model.mass_kg && !(std::isfinite(*model.mass_kg) && *model.mass_kg > 0.0))
    graspd::fuzz::fail("a dynamic body whose mass is not a positive number");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool urdf = data[0] % 2 == 0;
  const std::string path =
      graspd::fuzz::scratch_dir("graspd_fuzz_model") + (urdf ? "/object.urdf" : "/model.sdf");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    if (urdf)
      check(graspd::read_urdf(path).model);
    else
      check(graspd::read_gazebo_model(path));
  } catch (const std::runtime_error&) {  // a malformed file: the documented answer
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a runtime_error: %s\n", e.what());
    std::abort();
  }
  std::remove(path.c_str());
  return 0;
}
