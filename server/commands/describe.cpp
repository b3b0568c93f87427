// describe.cpp — `graspd describe`: descriptors (DCH or a baseline) for points of a cloud.
//
// Reads the cloud, gets normals, builds one query per (point, angle), computes in parallel and
// writes CSV/JSON/NPY to --out or stdout, with a summary on stderr. --summary prints only the
// summary (the quick-start job). Errors go to stderr with exit code 1.
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>

#include "core/features/compute_descriptors.h"
#include "core/features/dch_fields.h"
#include "core/geometry/angles.h"
#include "core/io/descriptor_writer.h"
#include "core/search/neighbour_counts.h"
#include "server/commands/cloud_preparation.h"
#include "server/commands/commands.h"
#include "server/commands/number_validators.h"
#include "server/commands/param_flags.h"
#include "server/commands/progress_bar.h"
#include "server/experiment/descriptor_parameters.h"

namespace graspd::commands {
namespace {

struct DescribeOptions {
  CloudPreparation cloud;
  std::string method = "dch";
  std::string preset = "schulz2017-grasp";
  ParamFlags dch;  // one flag per DCH field (core/features/dch_fields.h)
  std::vector<float> effector_z;
  std::vector<long long> indices;
  std::vector<double> angles_deg;
  std::string format;  // empty: --out's extension, else csv
  std::string out;
  bool summary_only = false;
};

DescriptorParams build_params(const DescribeOptions& o) {
  DescriptorParams params;
  const auto method = parse_descriptor_method(o.method);
  if (!method) throw std::invalid_argument("unknown method '" + o.method + "'");
  params.method = *method;
  DchParams& d = params.dch;
  d = dch_preset(o.preset);
  o.dch.apply(dch_fields(), d);
  if (d.frame.kind == FrameKind::effector && o.effector_z.empty())
    throw std::invalid_argument("--frame effector needs --effector-z X,Y,Z (the gripper's Z axis)");
  params.baseline.radius_m = d.radius_m;
  if (params.method == DescriptorMethod::dch) validate(d);
  return params;
}

// Running totals over the written descriptors, for the closing summary.
struct Summary {
  Eigen::VectorXd sum;
  std::size_t valid = 0;
  std::size_t by_status[kDescriptorStatusCount] = {};
  explicit Summary(int dim) : sum(Eigen::VectorXd::Zero(dim)) {}
  void add(const DescriptorSet& set) {
    for (Eigen::Index q = 0; q < set.values.cols(); ++q) {
      const DescriptorStatus s = set.status[static_cast<std::size_t>(q)];
      ++by_status[static_cast<int>(s)];
      if (s != DescriptorStatus::ok) continue;
      sum += set.values.col(q).cast<double>();
      ++valid;
    }
  }
};

// The per-band average of all valid descriptors, as a small table: what the cloud looks like.
void print_summary(std::ostream& s, const Summary& summary, const DescriptorParams& params) {
  if (summary.valid == 0) return;
  const Eigen::VectorXd mean = summary.sum / static_cast<double>(summary.valid);
  const auto dim = mean.size();
  if (params.method != DescriptorMethod::dch) {
    s << "mean descriptor (" << dim << " values): first 8 =";
    for (Eigen::Index d = 0; d < std::min<Eigen::Index>(8, dim); ++d) s << ' ' << mean[d];
    s << '\n';
    return;
  }
  const DchParams& d = params.dch;
  const int per_band = static_cast<int>(dim) / d.band_count;
  const bool histogram = d.statistic == DchStatistic::histogram;
  s << (histogram ? "mean histogram per band (columns: bin lower edge in degrees)\n"
                  : "mean of the per-distance-bin mean angle in radians, by distance bin lower "
                    "edge (empty bins count as their marker value)\n");
  char line[64];
  s << "band";
  for (int b = 0; b < per_band; ++b) {
    const double edge = histogram ? (d.angle_min_rad + b * d.bin_width_rad) / kRadiansPerDegree
                                  : d.radius_m * b / d.distance_bins * 1000.0;
    std::snprintf(line, sizeof line, histogram ? " %6.0f" : " %5.1fmm", edge);
    s << line;
  }
  s << '\n';
  for (int j = 0; j < d.band_count; ++j) {
    std::snprintf(line, sizeof line, "%4d", j);
    s << line;
    for (int b = 0; b < per_band; ++b) {
      std::snprintf(line, sizeof line, histogram ? " %6.3f" : " %7.3f", mean[j * per_band + b]);
      s << line;
    }
    s << '\n';
  }
}

std::vector<DescriptorQuery> build_queries(const DescribeOptions& o,
                                           const PreparedCloud& prepared) {
  std::vector<float> angles_rad;
  for (const double a : (o.angles_deg.empty() ? std::vector<double>{0.0} : o.angles_deg)) {
    if (!std::isfinite(a)) throw std::invalid_argument("--angle-deg must be finite");
    angles_rad.push_back(static_cast<float>(a * kRadiansPerDegree));
  }
  const PointCloud& cloud = prepared.cloud;
  if (o.indices.empty()) return queries_for_all_points(cloud.size(), angles_rad);
  std::vector<DescriptorQuery> queries;
  for (const long long index : o.indices) {
    if (index < 0 || index > std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("--index " + std::to_string(index) + " is out of range");
    const auto point = find_by_original_index(cloud, static_cast<std::uint32_t>(index));
    if (!point && static_cast<std::size_t>(index) >= prepared.load.points_in_file)
      throw std::invalid_argument("--index " + std::to_string(index) +
                                  " is beyond the file, whose points are numbered 0 to " +
                                  std::to_string(prepared.load.points_in_file - 1));
    if (!point)
      throw std::invalid_argument("--index " + std::to_string(index) +
                                  " is not a valid point of the file: its position is NaN or "
                                  "infinite (a pixel without depth), so it was dropped");
    for (const float a : angles_rad) {
      DescriptorQuery q;
      q.point = static_cast<std::uint32_t>(*point);
      q.angle_rad = a;
      queries.push_back(q);
    }
  }
  return queries;
}

// A one-shot command frees large buffers (the file's bytes, the grid's sort buffers) before it
// allocates others (the queries, the output chunk). glibc would hand them back to the system
// and the next allocation would fault fresh pages in again, about 8 µs each on a virtual
// machine (a frame's describe touched 10,500 of them); kept, they are reused.
void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest: allocations up to this from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);   // the heap's free top is kept, up to 1 GiB
#endif
}

// DCH is computed and written in chunks of this many queries, through one reused buffer: a
// full Kinect frame's 70 MB of descriptors never exists in memory at once.
constexpr std::size_t kChunk = 32768;

// The output format: --out's extension unless --format names it; the two must agree.
DescriptorFormat output_format(const DescribeOptions& o) {
  const bool to_file = !o.out.empty() && o.out != "-";
  const std::optional<DescriptorFormat> named =
      to_file ? descriptor_format_of_path(o.out) : std::nullopt;
  if (o.format.empty()) return named.value_or(DescriptorFormat::csv);
  const std::optional<DescriptorFormat> given = parse_descriptor_format(o.format);
  if (!given) throw std::invalid_argument("unknown format '" + o.format + "'");
  if (named.value_or(*given) != *given)
    throw std::invalid_argument("--format " + o.format + ", but --out '" + o.out + "' ends in " +
                                o.out.substr(o.out.rfind('.')) +
                                ": drop one of them, or make them agree");
  return *given;
}

// A radius that does not fit the cloud's scale (a file in millimetres) still gives `ok`
// descriptors, so the neighbour counts are always shown and a misfit is said plainly.
// DCH's counts use its engine's grid, which is then not built twice.
void report_neighbours(const PointCloud& cloud, const DescriptorParams& params,
                       const DchEngine* engine, int threads) {
  const auto radius_m = static_cast<float>(
      params.method == DescriptorMethod::dch ? params.dch.radius_m : params.baseline.radius_m);
  const NeighbourCounts neighbours =
      engine ? count_neighbours(cloud, engine->grid(), radius_m, 2000, threads)
             : count_neighbours(cloud, radius_m, 2000, threads);
  std::cerr << to_string(neighbours) << '\n';
  if (const std::string warning = radius_scale_warning(cloud, neighbours); !warning.empty())
    std::cerr << "warning: " << warning << '\n';
}

// Where the descriptors came from, for the output's parameters record.
nlohmann::json source_json(const DescribeOptions& o, const PreparedCloud& prepared) {
  nlohmann::json source = {{"cloud", o.cloud.path},
                           {"normals", prepared.normals_estimated ? "estimated" : "file"}};
  if (prepared.normals_estimated) {
    if (o.cloud.normals.radius_m > 0.0f)
      source["normal_radius_m"] = o.cloud.normals.radius_m;
    else
      source["normal_k"] = o.cloud.normals.k_neighbours;
  }
  if (o.cloud.smooth)
    source["smoothing"] = {{"sigma_m", o.cloud.smoothing.sigma_m},
                           {"radius_m", o.cloud.smoothing.radius_m}};
  return source;
}

// Computes the descriptors of `queries` and hands each computed part to `emit`: DCH in chunks
// through `engine` (given for DCH), the PCL baselines in one call (their estimators rebuild
// their state per call). Returns the seconds spent computing.
double compute_in_parts(
    const PointCloud& cloud, const DchEngine* engine, const std::vector<DescriptorQuery>& queries,
    const DescriptorParams& params, int threads,
    const std::function<void(std::span<const DescriptorQuery>, const DescriptorSet&)>& emit) {
  ComputeOptions compute;
  compute.threads = threads;
  std::unique_ptr<ProgressBar> progress;
  std::size_t done_before = 0;
  if (isatty(STDERR_FILENO) && queries.size() > 20000) {
    progress = std::make_unique<ProgressBar>("describing", std::cerr);
    compute.progress = [&](std::size_t done, std::size_t) {
      progress->update(done_before + done, queries.size());
    };
  }
  double compute_seconds = 0.0;
  DescriptorSet set;
  if (engine) {
    for (std::size_t first = 0; first < queries.size(); first += kChunk) {
      const std::span<const DescriptorQuery> part(queries.data() + first,
                                                  std::min(kChunk, queries.size() - first));
      const auto chunk_start = std::chrono::steady_clock::now();
      engine->compute(part, set, compute);
      compute_seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - chunk_start).count();
      emit(part, set);
      done_before += part.size();
    }
  } else {
    const auto start = std::chrono::steady_clock::now();
    set = compute_descriptors(cloud, queries, params, compute);
    compute_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    emit(queries, set);
  }
  if (progress) progress->finish();
  return compute_seconds;
}

// What was computed and how fast, and the invalid descriptors by status.
void report_computation(const DescribeOptions& o, const DescriptorParams& params,
                        std::size_t queries, int dim, const Summary& summary,
                        double compute_seconds, std::optional<double> write_seconds) {
  std::cerr << "descriptors: " << queries << " × " << dim << " (" << to_string(params.method)
            << (params.method == DescriptorMethod::dch ? ", preset " + o.preset : std::string())
            << ", radius " << params.baseline.radius_m << " m) computed in " << compute_seconds
            << " s = "
            << static_cast<long long>(static_cast<double>(queries) /
                                      std::max(compute_seconds, 1e-9))
            << " per second";
  if (write_seconds) std::cerr << "; written in " << *write_seconds << " s";
  std::cerr << '\n';
  if (const std::size_t invalid = queries - summary.valid; invalid > 0) {
    std::cerr << "invalid: " << invalid << " of " << queries;
    for (int s = 1; s < kDescriptorStatusCount; ++s)
      if (const std::size_t c = summary.by_status[s])
        std::cerr << ", " << c << ' ' << to_string(static_cast<DescriptorStatus>(s));
    std::cerr << " (written as NaN / null)\n";
  }
}

int run_describe(const DescribeOptions& o) {
  keep_freed_memory();
  const DescriptorFormat format = output_format(o);
  const DescriptorParams params = build_params(o);
  PreparedCloud prepared = load_cloud(o.cloud);
  std::vector<DescriptorQuery> queries = build_queries(o, prepared);
  // Indices were checked against the loaded cloud; now the (possibly slow) normals. Smoothing
  // moves points but keeps their order, so the queries stay valid.
  complete_normals(o.cloud, prepared);
  const PointCloud& cloud = prepared.cloud;
  std::cerr << describe_preparation(prepared);
  std::unique_ptr<const DchEngine> engine;
  if (params.method == DescriptorMethod::dch)
    engine = std::make_unique<const DchEngine>(cloud, params.dch);
  report_neighbours(cloud, params, engine.get(), o.cloud.threads);
  if (params.method == DescriptorMethod::dch && params.dch.frame.kind == FrameKind::effector)
    for (auto& q : queries)
      q.effector_axis = Eigen::Vector3f(o.effector_z[0], o.effector_z[1], o.effector_z[2]);

  std::ofstream file;
  std::ostream* out = &std::cout;
  const bool file_output = !o.summary_only && !o.out.empty() && o.out != "-";
  if (file_output) {
    file.open(o.out, std::ios::binary | std::ios::trunc);
    if (!file) throw std::runtime_error("cannot open '" + o.out + "' for writing");
    out = &file;
  }
  const int dim = descriptor_length(params);
  std::optional<DescriptorStreamWriter> writer;
  if (!o.summary_only)
    writer.emplace(*out, format, to_string(params.method), dim, queries.size(),
                   descriptor_parameters_json(params, o.preset, source_json(o, prepared)).dump());

  Summary summary(dim);
  std::vector<std::uint32_t> row_index;
  std::vector<float> row_angle;
  const auto start = std::chrono::steady_clock::now();
  const double compute_seconds =
      compute_in_parts(cloud, engine.get(), queries, params, o.cloud.threads,
                       [&](std::span<const DescriptorQuery> part, const DescriptorSet& set) {
                         summary.add(set);
                         if (!writer) return;
                         row_index.resize(part.size());
                         row_angle.resize(part.size());
                         for (std::size_t q = 0; q < part.size(); ++q) {
                           row_index[q] = cloud.original_index(part[q].point);
                           row_angle[q] = static_cast<float>(part[q].angle_rad / kRadiansPerDegree);
                         }
                         writer->write(set, {row_index, row_angle});
                       });
  if (writer) writer->finish();
  if (file.is_open()) {
    file.close();
    if (!file) throw std::runtime_error("writing '" + o.out + "' failed");
  }
  // .csv and .npy cannot hold the parameters (nor .npy the rows' points): they go beside.
  std::string sidecar;
  if (file_output && (format == DescriptorFormat::csv || format == DescriptorFormat::npy)) {
    sidecar = sidecar_path(o.out);
    std::ofstream side(sidecar, std::ios::binary | std::ios::trunc);
    if (!side) throw std::runtime_error("cannot open '" + sidecar + "' for writing");
    try {
      writer->write_sidecar_json(side, std::filesystem::path(o.out).filename().string());
    } catch (const std::runtime_error&) {
      throw std::runtime_error("writing '" + sidecar + "' failed");
    }
    side.close();
    if (!side) throw std::runtime_error("writing '" + sidecar + "' failed");
  }
  const double total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report_computation(o, params, queries.size(), dim, summary, compute_seconds,
                     writer ? std::optional(total_seconds - compute_seconds) : std::nullopt);
  if (o.summary_only)
    print_summary(std::cout, summary, params);
  else if (file_output)
    std::cerr << "wrote " << o.out
              << (sidecar.empty()
                      ? ""
                      : " and " + sidecar + " (each row's point, angle and status; the parameters)")
              << '\n';
  return 0;
}

// The flags that only DCH reads; --help lists them under this heading.
constexpr const char* kDchGroup = "DCH parameters (the baselines take only --radius-m)";

// The baselines take only a radius: a DCH flag given with them would be silently ignored, so
// it is a usage error (exit 2). Several roll angles are allowed (a table laid out like DCH's),
// but their rows are identical, which is said.
void check_baseline_flags(const CLI::App& cmd, const DescribeOptions& o) {
  const auto method = parse_descriptor_method(o.method);
  if (!method || *method == DescriptorMethod::dch) return;
  for (const CLI::Option* option : cmd.get_options())
    if (option->get_group() == kDchGroup && option->count() > 0)
      throw CLI::ValidationError(option->get_name(),
                                 std::string("is a DCH parameter, and --method ") + o.method +
                                     " would ignore it: SHOT, Spin Images and FPFH are "
                                     "rotation invariant and take only --radius-m");
  std::vector<double> angles = o.angles_deg;
  std::sort(angles.begin(), angles.end());
  const auto distinct = std::unique(angles.begin(), angles.end()) - angles.begin();
  if (distinct > 1)
    std::cerr << "note: " << o.method << " is rotation invariant, so the " << distinct
              << " roll angles give identical rows\n";
}

// One flag per DCH field, with the names and plain flags this command had before the table
// (--radius, --bands, --strict-range, …) kept as aliases. The radius is not DCH-only.
void add_dch_flags(CLI::App& cmd, ParamFlags& flags) {
  const DchParams grasp = dch_preset("schulz2017-grasp");
  const std::map<std::string, std::string> aliases = {{"radius_m", "--radius"},
                                                      {"band_count", "--bands"},
                                                      {"band_half_width_m", "--band-half-width"}};
  for (const DchField& f : dch_fields()) {
    const auto alias = aliases.find(f.name);
    flags.add(cmd, f, "the preset's", f.name == "radius_m" ? "" : kDchGroup,
              alias == aliases.end() ? "" : alias->second,
              " (schulz2017-grasp: " + ParamFlags::text(f, grasp) + ")");
  }
  flags.add_switch(cmd, "--strict-range", "truncate_toward_zero", "false",
                   "--truncate-toward-zero false: angles below the range are not counted",
                   kDchGroup);
  flags.add_switch(cmd, "--no-normalize", "normalize_bands", "false",
                   "--normalize-bands false: histogram counts instead of fractions", kDchGroup);
  flags.add_switch(cmd, "--lrf-weighted", "lrf_distance_weighted", "true",
                   "--lrf-distance-weighted true", kDchGroup);
}

}  // namespace

void add_describe_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<DescribeOptions>();
  DescribeOptions& o = *options;
  CLI::App* cmd = app.add_subcommand("describe", "compute local descriptors on a point cloud");
  cmd->add_option("cloud", o.cloud.path, "point cloud (.pcd or .ply)")->required();
  cmd->add_option("--method", o.method, "dch, shot, spin or fpfh")
      ->check(CLI::IsMember({"dch", "shot", "spin", "spin_image", "fpfh"}));
  cmd->add_option("--preset", o.preset,
                  "DCH preset: schulz2017-grasp (72) or schulz2017-label (32)")
      ->check(CLI::IsMember(dch_preset_names()))
      ->group(kDchGroup);
  add_dch_flags(*cmd, o.dch);
  cmd->add_option("--effector-z", o.effector_z, "effector frame: the gripper's Z axis X,Y,Z")
      ->expected(3)
      ->delimiter(',')
      ->default_str("none")
      ->group(kDchGroup);
  cmd->add_option("--index", o.indices, "point indices in the file I,J,… (repeatable)")
      ->delimiter(',')
      ->default_str("all");
  cmd->add_option("--angle-deg", o.angles_deg, "roll angles in degrees A,B,… (repeatable)")
      ->delimiter(',')
      ->default_str("0");
  cmd->add_option("--threads", o.cloud.threads, "worker threads (0 = all cores)")
      ->check(thread_count());
  cmd->add_option("--format", o.format,
                  "csv, json, npy or npz (from --out's extension when it is one of those, else "
                  "csv); csv and npy get a sidecar FILE.json with the parameters")
      ->check(CLI::IsMember({"csv", "json", "npy", "npz"}))
      ->default_str("from --out");
  CLI::Option* out = cmd->add_option("--out", o.out, "output file")->default_str("stdout");
  cmd->add_flag("--summary", o.summary_only,
                "print a summary table on stdout instead of writing the descriptors")
      ->excludes(out);
  add_cloud_options(*cmd, o.cloud);
  cmd->callback([options, cmd, &exit_code] {
    check_baseline_flags(*cmd, *options);
    run_guarded("describe", exit_code, [&] { return run_describe(*options); });
  });
}

}  // namespace graspd::commands
