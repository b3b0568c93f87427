// bench_search.cpp — fixed-radius neighbour search on the Kinect scene: the structures a DCH
// engine could use, each finding the neighbours of every point, single thread.
//
//   bench_search [--cloud FILE] [--radius R] [--repeats N]
//
// Compared: PCL's KdTreeFLANN::radiusSearch, nanoflann's radiusSearch, RadiusGrid::radius_search
// (one query at a time), and the blocked grid walk the DCH engine uses (queries grouped by cell,
// one gathered 3×3×3 block per cell, vectorised distance test and compaction). Prints queries
// per second (median) and the mean neighbour count, which must agree. Not a test.
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nanoflann.hpp>
#include <vector>

#include "core/features/dch_kernel.h"
#include "core/io/cloud_io.h"
#include "core/search/radius_grid.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Result {
  double per_second;
  double mean_neighbours;
};

template <class F>
Result run(std::size_t queries, int repeats, F search_all) {
  std::vector<double> rates;
  std::size_t total = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    total = search_all();
    rates.push_back(static_cast<double>(queries) /
                    std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(rates.begin(), rates.end());
  return {rates[rates.size() / 2], static_cast<double>(total) / static_cast<double>(queries)};
}

struct MatrixAdaptor {
  const Eigen::Matrix3Xf& p;
  std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(p.cols()); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const {
    return p(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(i));
  }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fixed-radius neighbour search benchmark"};
  std::string path = GRASPD_DATA_DIR "/clouds/milk_cartoon_all_small_clorox.pcd";
  float radius = 0.01f;
  int repeats = 3;
  app.add_option("--cloud", path);
  app.add_option("--radius", radius);
  app.add_option("--repeats", repeats);
  CLI11_PARSE(app, argc, argv);
  graspd::PointCloud cloud = graspd::read_point_cloud(path);
  cloud.normals = Eigen::Matrix3Xf::Zero(3, cloud.points.cols());  // only the layout matters
  const std::size_t n = cloud.size();
  const float r2 = radius * radius;
  std::printf("%zu points, radius %.3f m, 1 thread\n\n%-34s %14s %12s\n", n, radius, "structure",
              "queries/s", "neighbours");
  auto report = [](const char* name, const Result& r) {
    std::printf("%-34s %14.0f %12.1f\n", name, r.per_second, r.mean_neighbours);
    std::fflush(stdout);
  };

  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (std::size_t i = 0; i < n; ++i) {
    pcl::PointXYZ p;
    p.getVector3fMap() = cloud.points.col(static_cast<Eigen::Index>(i));
    pcl_cloud->push_back(p);
  }
  report("PCL KdTreeFLANN (build + search)", run(n, repeats, [&] {
           pcl::KdTreeFLANN<pcl::PointXYZ> tree;
           tree.setInputCloud(pcl_cloud);
           std::vector<int> idx;
           std::vector<float> d2;
           std::size_t total = 0;
           for (std::size_t i = 0; i < n; ++i)
             total +=
                 static_cast<std::size_t>(tree.radiusSearch(static_cast<int>(i), radius, idx, d2));
           return total;
         }));

  report("nanoflann (build + search)", run(n, repeats, [&] {
           MatrixAdaptor adaptor{cloud.points};
           nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, MatrixAdaptor>,
                                               MatrixAdaptor, 3, std::uint32_t>
               tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
           std::vector<std::pair<std::uint32_t, float>> found;
           nanoflann::SearchParams params;
           params.sorted = false;
           std::size_t total = 0;
           for (std::size_t i = 0; i < n; ++i)
             total += tree.radiusSearch(cloud.points.col(static_cast<Eigen::Index>(i)).data(), r2,
                                        found, params);
           return total;
         }));

  report("RadiusGrid, one query at a time", run(n, repeats, [&] {
           const graspd::RadiusGrid grid(cloud.points, radius);
           std::vector<std::uint32_t> found;
           std::size_t total = 0;
           for (std::size_t i = 0; i < n; ++i) {
             found.clear();
             grid.radius_search(cloud.points, cloud.points.col(static_cast<Eigen::Index>(i)),
                                radius, found);
             total += found.size();
           }
           return total;
         }));

  report("RadiusGrid, blocked (DCH engine)", run(n, repeats, [&] {
           const graspd::RadiusGrid grid(cloud.points, radius);
           graspd::dch_kernel::Block block;
           graspd::dch_kernel::Neighbourhood nb;
           std::size_t total = 0;
           for (std::uint32_t c = 0; c < grid.cells().size(); ++c) {
             graspd::dch_kernel::gather_block(grid, cloud, c, block);
             const auto& cell = grid.cells()[c];
             for (std::uint32_t k = cell.begin; k < cell.end; ++k) {
               graspd::dch_kernel::collect_neighbours(
                   block, cloud.points.col(grid.point_order()[k]), r2, nb);
               total += nb.size;
             }
           }
           return total;
         }));
  return 0;
}
