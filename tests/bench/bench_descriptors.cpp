// bench_descriptors.cpp — descriptor throughput: DCH against PCL's SHOT, Spin Images and FPFH
// on the same cloud, same normals, same radius and thread count, in one run.
//
//   bench_descriptors [--cloud FILE] [--radius R] [--threads-list 1,2] [--repeats N]
//                     [--baseline-points N] [--graspd PATH [--graspd-before PATH]]
//
// Prints descriptors per second (median of --repeats runs; the slow baselines run once) per
// method and thread count, for DCH both one-shot (compute_descriptors into one full matrix, as
// the baselines do) and chunked (DchEngine, as `graspd describe` runs it); the DCH/baseline
// ratios; the speed-up from the first to the last thread count; and (with --graspd) the
// whole-process rate of `graspd describe --normals file` on the same cloud, with --format npy
// output to a file and with --summary (no output). With --graspd-before (another build, say
// the one before a change) the two binaries' processes alternate, run for run, and the ratio of
// their medians is printed. Not a test: it asserts nothing.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "core/features/compute_descriptors.h"
#include "core/features/normals.h"
#include "core/io/cloud_io.h"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Median descriptors/s of `repeats` runs of one method over `queries`.
double measure(const graspd::PointCloud& cloud, const std::vector<graspd::DescriptorQuery>& queries,
               const graspd::DescriptorParams& params, int threads, int repeats,
               std::size_t* invalid) {
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    graspd::ComputeOptions options;
    options.threads = threads;
    const auto start = Clock::now();
    const auto set = graspd::compute_descriptors(cloud, queries, params, options);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    rates.push_back(static_cast<double>(queries.size()) / seconds);
    if (invalid) *invalid = set.invalid_count();
  }
  return median(rates);
}

// Median descriptors/s of DCH computed as `graspd describe` does it: one DchEngine (grid built
// once, included in the time), queries in chunks of 32768 through one reused output buffer.
double measure_dch_chunked(const graspd::PointCloud& cloud,
                           const std::vector<graspd::DescriptorQuery>& queries,
                           const graspd::DchParams& params, int threads, int repeats) {
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    graspd::ComputeOptions options;
    options.threads = threads;
    const auto start = Clock::now();
    const graspd::DchEngine engine(cloud, params);
    graspd::DescriptorSet chunk;
    for (std::size_t first = 0; first < queries.size(); first += 32768) {
      const std::size_t n = std::min<std::size_t>(32768, queries.size() - first);
      engine.compute(std::span(queries.data() + first, n), chunk, options);
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    rates.push_back(static_cast<double>(queries.size()) / seconds);
  }
  return median(rates);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DCH vs PCL baselines throughput benchmark"};
  std::string cloud_path = GRASPD_DATA_DIR "/clouds/milk_cartoon_all_small_clorox.pcd";
  double radius = 0.01;
  std::vector<int> thread_counts{1, 2};
  int repeats = 3;
  std::size_t baseline_points = 0;
  std::string graspd_binary;
  app.add_option("--cloud", cloud_path, "cloud (>= 100k points)");
  app.add_option("--radius", radius, "support radius (m)");
  app.add_option("--threads-list", thread_counts, "thread counts")->delimiter(',');
  app.add_option("--repeats", repeats, "runs per measurement (median reported)");
  app.add_option("--baseline-points", baseline_points,
                 "time the baselines on every k-th point so that about N points are used "
                 "(0: all points; rates are per descriptor either way)");
  app.add_option("--graspd", graspd_binary, "graspd binary for the whole-process measurement");
  std::string before_binary;
  app.add_option("--graspd-before", before_binary,
                 "a second graspd binary (an earlier build) timed alternately with --graspd")
      ->needs("--graspd");
  CLI11_PARSE(app, argc, argv);

  graspd::CloudLoadReport report;
  graspd::PointCloud cloud = graspd::read_point_cloud(cloud_path, &report);
  graspd::NormalParams normal_params;  // 10 nearest neighbours, toward the sensor
  graspd::estimate_normals(cloud, normal_params, 0);
  std::printf("cloud %s: %zu points (%zu NaN dropped), normals from 10 nearest, radius %.3f m\n",
              cloud_path.c_str(), cloud.size(), report.dropped_non_finite, radius);

  const auto all_queries = graspd::queries_for_all_points(cloud.size());
  std::vector<graspd::DescriptorQuery> baseline_queries = all_queries;
  if (baseline_points > 0 && baseline_points < cloud.size()) {
    const std::size_t stride = cloud.size() / baseline_points;
    baseline_queries.clear();
    for (std::size_t i = 0; i < cloud.size(); i += stride)
      baseline_queries.push_back(all_queries[i]);
  }

  struct Method {
    std::string name;
    graspd::DescriptorParams params;
    const std::vector<graspd::DescriptorQuery>* queries;
  };
  std::vector<Method> methods;
  graspd::DescriptorParams dch;
  dch.dch = graspd::dch_preset("schulz2017-grasp");
  dch.dch.radius_m = radius;
  methods.push_back({"dch (schulz2017-grasp)", dch, &all_queries});
  for (auto m : {graspd::DescriptorMethod::spin_image, graspd::DescriptorMethod::shot,
                 graspd::DescriptorMethod::fpfh}) {
    graspd::DescriptorParams p;
    p.method = m;
    p.baseline.radius_m = radius;
    methods.push_back({std::string(graspd::to_string(m)), p, &baseline_queries});
  }

  std::map<std::pair<std::string, int>, double> rate;
  std::printf("\n%-24s %8s %12s %16s %9s\n", "method", "threads", "descriptors", "per second",
              "invalid");
  const std::string chunked = "dch, chunked (CLI path)";
  for (const int threads : thread_counts) {
    rate[{chunked, threads}] = measure_dch_chunked(cloud, all_queries, dch.dch, threads, repeats);
    std::printf("%-24s %8d %12zu %16.0f %9s\n", chunked.c_str(), threads, all_queries.size(),
                rate[{chunked, threads}], "-");
    for (const auto& m : methods) {
      std::size_t invalid = 0;
      const double r =
          measure(cloud, *m.queries, m.params, threads,
                  m.params.method == graspd::DescriptorMethod::dch ? repeats : 1, &invalid);
      rate[{m.name, threads}] = r;
      std::printf("%-24s %8d %12zu %16.0f %9zu\n", m.name.c_str(), threads, m.queries->size(), r,
                  invalid);
      std::fflush(stdout);
    }
  }

  std::printf("\nratios (DCH rate / baseline rate, same thread count; one-shot | chunked)\n");
  for (const int threads : thread_counts)
    for (std::size_t i = 1; i < methods.size(); ++i)
      std::printf("  %d thread(s): dch / %-6s = %6.1fx | %6.1fx\n", threads,
                  methods[i].name.c_str(),
                  rate[{methods[0].name, threads}] / rate[{methods[i].name, threads}],
                  rate[{chunked, threads}] / rate[{methods[i].name, threads}]);
  if (thread_counts.size() >= 2) {
    const int t0 = thread_counts.front(), t1 = thread_counts.back();
    std::printf("\nspeed-up %d -> %d threads\n", t0, t1);
    std::printf("  %-24s %5.2fx\n", chunked.c_str(), rate[{chunked, t1}] / rate[{chunked, t0}]);
    for (const auto& m : methods)
      std::printf("  %-24s %5.2fx\n", m.name.c_str(), rate[{m.name, t1}] / rate[{m.name, t0}]);
  }

  if (!graspd_binary.empty()) {
    const std::string stored = "/tmp/graspd_bench_normals.pcd";
    graspd::write_point_cloud_pcd(stored, cloud);
    // Seconds of one `graspd describe` process; false when it fails.
    const auto run = [&](const std::string& binary, const std::string& output, int threads,
                         double& seconds) {
      const std::string command = binary + " describe " + stored + " --normals file --radius " +
                                  std::to_string(radius) + " " + output + " --threads " +
                                  std::to_string(threads) + " >/dev/null 2>&1";
      const auto start = Clock::now();
      if (std::system(command.c_str()) != 0) {
        std::fprintf(stderr, "graspd describe failed: %s\n", command.c_str());
        return false;
      }
      seconds = std::chrono::duration<double>(Clock::now() - start).count();
      return true;
    };
    for (const std::string output : {"--format npy --out /tmp/graspd_bench_out.npy", "--summary"})
      for (const int threads : thread_counts) {
        if (threads == thread_counts.front())
          std::printf("\nwhole process: graspd describe %s --normals file --radius %.3f %s\n",
                      stored.c_str(), radius, output.c_str());
        std::vector<double> rates, before_rates;
        const std::string before_output =
            output == "--summary" ? output : "--format npy --out /tmp/graspd_before.npy";
        for (int r = 0; r < repeats; ++r) {
          // The two binaries take turns going first, so neither always runs on a warm cache.
          for (const bool before : {r % 2 == 0, r % 2 != 0}) {
            if (before && before_binary.empty()) continue;
            double seconds = 0.0;
            if (!run(before ? before_binary : graspd_binary, before ? before_output : output,
                     threads, seconds))
              return 1;
            (before ? before_rates : rates).push_back(static_cast<double>(cloud.size()) / seconds);
          }
        }
        const double r = median(rates);
        std::printf(
            "  %d thread(s): %.0f descriptors/s (whole process, median of %d); "
            "vs in-process spin %.1fx, shot %.1fx\n",
            threads, r, repeats, r / rate[{methods[1].name, threads}],
            r / rate[{methods[2].name, threads}]);
        if (!before_rates.empty())
          std::printf("  %d thread(s): --graspd-before %.0f descriptors/s; --graspd %.2fx it\n",
                      threads, median(before_rates), r / median(before_rates));
      }
  }
  return 0;
}
