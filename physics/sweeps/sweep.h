// sweep.h — grasp sweeps: objects × poses × grasp points × roll angles, every attempt run in
// parallel (paper Section 6.1).
//
// Planning is deterministic: each start pose is settled on the support, the scene is sensed
// with the depth camera, normals are estimated (core), and grasp points are sampled on the
// object's part of the cloud, either by the authors' label clustering (label_grasp_points.h:
// the number of points is emergent) or by k-means with a given count per pose (grasp_point_
// sampling.h). Running then spreads the attempts over the
// threads (one fresh Bullet world per attempt); records come back in plan order, identical for
// any thread count, while on_record sees each one as it finishes. Cancellation takes effect
// between attempts.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/features/normals.h"
#include "core/filters/gaussian_smoothing.h"
#include "core/sampling/grasp_point_sampling.h"
#include "core/sampling/label_grasp_points.h"
#include "physics/objects/triangle_mesh.h"
#include "physics/sensing/depth_camera.h"
#include "physics/sensing/resting_capture.h"
#include "physics/simulation/grasp_attempt.h"

namespace graspd {

struct SweepObject {
  std::shared_ptr<const SimulatedObject> object;
  TriangleMesh mesh;  // cleaned collision mesh in the model frame (for sensing)
  std::vector<Eigen::Matrix3f> start_orientations;  // each rests on the support before settling
  std::vector<int> points_per_pose;                 // k-means: grasp points on each pose's view
  std::vector<std::string> pose_names;              // optional, recorded ("upright", …)
};

enum class GraspSampler { kmeans, labels };
const char* to_string(GraspSampler sampler);

struct SweepConfig {
  std::vector<SweepObject> objects;
  std::vector<double> angles_deg{0.0, 45.0, 90.0, 135.0};
  double support_height_m = 1.015;                       // the Gazebo table's top
  Eigen::Vector3f camera_offset = kDefaultCameraOffset;  // from the object's centre
  DepthCameraParams camera;
  NormalParams normals;
  // Smooth the sensed object points before their normals are estimated (paper Section 5: a
  // remedy for sensor noise); none by default.
  std::optional<SmoothingParams> smoothing;
  GraspSampler sampler = GraspSampler::kmeans;
  float normal_weight_m = 0.05f;  // k-means sampling: see GraspPointParams
  LabelGraspPointParams labels;   // label sampling (its seed is derived from `seed`)
  std::uint64_t seed = 1;
  std::string object_set = "custom";  // recorded: schulz2017, gazebo or custom
  PhysicsParams physics;
};

struct PlannedPose {
  std::string object;
  int pose_index = 0;
  std::string pose_name;
  RigidPose settled;
  std::size_t cloud_points = 0;  // object points seen by the camera
  std::size_t grasp_points = 0;
  Coverage coverage;                        // of those points by the grasp points
  std::shared_ptr<const PointCloud> cloud;  // the sensed object points, with normals
};

struct SweepPlan {
  std::vector<PlannedPose> poses;
  std::vector<GraspInput> attempts;       // in plan order: object, pose, point, angle
  std::vector<std::size_t> attempt_pose;  // index into poses for each attempt
  PhysicsParams physics;
};

// Throws std::invalid_argument on an empty configuration or mismatched pose/point lists.
SweepPlan plan_sweep(const SweepConfig& config, int threads = 0);

// plan_sweep in pieces, for callers that spread planning over their own workers: the poses of a
// configuration in plan order, each planned on its own (its sampling seed depends on its slot
// only), then assembled. assemble_plan(config, {plan_pose(config, slots, i) for every i}) equals
// plan_sweep(config) exactly.
struct PoseSlot {
  std::size_t object = 0;  // index into config.objects
  std::size_t pose = 0;    // index into its start orientations
};
struct PosePlan {
  PlannedPose pose;
  std::vector<GraspInput> attempts;  // point × roll, in plan order
};
std::vector<PoseSlot> pose_slots(const SweepConfig& config);  // validates like plan_sweep
PosePlan plan_pose(const SweepConfig& config, const std::vector<PoseSlot>& slots, std::size_t slot,
                   int threads = 0);
SweepPlan assemble_plan(const SweepConfig& config, std::vector<PosePlan> poses);

// The same poses and grasp points with another roll set: what plan_sweep gives for the
// configuration with only its angles changed (planning does not depend on the angles), without
// sensing and sampling again. Throws std::invalid_argument on an empty or non-finite set.
SweepPlan with_angles(const SweepPlan& plan, const std::vector<double>& angles_deg);

struct SweepCallbacks {
  std::function<void(std::size_t attempt, const GraspRecord&)> on_record;  // serialised
  std::function<void(std::size_t done, std::size_t total)> progress;       // serialised
  const std::atomic<bool>* cancel = nullptr;
  // Runs only the attempts this accepts (a shard's: sweep_shard.h); null runs every one.
  // progress's total counts the accepted ones.
  std::function<bool(std::size_t attempt)> selected;
};

// One entry per planned attempt; empty where cancellation or `selected` skipped it.
std::vector<std::optional<GraspRecord>> run_sweep(const SweepPlan& plan, int threads = 0,
                                                  const SweepCallbacks& callbacks = {});

std::vector<double> angle_set(int count);  // 4 → {0,45,90,135}, 5 → {0,36,72,108,144}

// The roll sets a sweep runs: the paper's 4 and 5 angles (Section 6.1), or a list of one's own.
// Their names ("4", "5", "custom"), from this one table, are what records, shard manifests,
// results and model files call them.
enum class AngleSet { four, five, custom };
const char* to_string(AngleSet set);
std::optional<AngleSet> parse_angle_set(std::string_view name);

// The body a sweep simulates: `mesh` (cleaned, model frame) decomposed, cached in cache_dir
// ("" for none), or the `convex_parts` its file supplies (then nothing is decomposed), with
// `mass_kg` (0.7 kg when absent or not positive), `friction`, and the file's centre of mass and
// inertia per kg when it gives them.
std::shared_ptr<SimulatedObject> simulated_object(
    const std::string& name, const TriangleMesh& mesh, std::optional<double> mass_kg,
    double friction, const std::string& cache_dir,
    const std::vector<Eigen::Matrix3Xf>& convex_parts = {},
    const std::optional<MassProperties>& mass_properties = std::nullopt);

// A stock or user object ready for sweeps: loaded, cleaned, decomposed (cached in cache_dir).
SweepObject sweep_object(const std::string& name_or_path, const std::string& objects_dir,
                         const std::string& cache_dir, std::vector<Eigen::Matrix3f> orientations,
                         std::vector<int> points_per_pose);

}  // namespace graspd
