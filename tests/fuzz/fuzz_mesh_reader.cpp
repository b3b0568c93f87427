// fuzz_mesh_reader.cpp — libFuzzer target: a mesh file as object.submit's model `path` reads
// it. The first byte picks the extension (.stl, .obj, .ply, .dae: assimp chooses its importer by
// it), the rest is the file, written to a private temporary file because assimp reads paths.
// load_mesh may only throw std::runtime_error; what it returns has finite vertices and triangle
// indices inside the vertex list, and mesh cleaning must take any such mesh.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "fuzz_support.h"

#include "physics/objects/mesh_cleaning.h"
#include "physics/objects/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".stl", ".obj", ".ply", ".dae"};
  const std::string path =
      graspd::fuzz::scratch_dir("graspd_fuzz_mesh") + "/mesh" + kExtensions[data[0] % 4];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const graspd::TriangleMesh mesh = graspd::load_mesh(path);
    if (!mesh.vertices.allFinite()) graspd::fuzz::fail("a non-finite vertex came through");
    if (mesh.triangles.size() > 0 && mesh.triangles.maxCoeff() >= mesh.vertices.cols())
      graspd::fuzz::fail("a triangle indexes past the vertex list");
    (void)graspd::clean_mesh(mesh);
  } catch (const std::runtime_error&) {  // a malformed or empty file: the documented answer
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a runtime_error: %s\n", e.what());
    std::abort();
  }
  std::remove(path.c_str());
  return 0;
}
