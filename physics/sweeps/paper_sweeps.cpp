// paper_sweeps.cpp — see paper_sweeps.h.
#include "physics/sweeps/paper_sweeps.h"

#include "core/geometry/rotations.h"
#include "physics/sweeps/paper_objects.h"

namespace graspd {

const std::map<std::pair<std::string, std::string>, OutcomeCounts>& paper_table2() {
  static const std::map<std::pair<std::string, std::string>, OutcomeCounts> table = {
      {{"can", "4"}, {5, 14, 1}},     {{"can", "5"}, {4, 15, 6}},
      {{"drill", "4"}, {8, 5, 31}},   {{"drill", "5"}, {9, 13, 48}},
      {{"hammer", "4"}, {20, 10, 2}}, {{"hammer", "5"}, {18, 17, 5}}};
  return table;
}

LabelGraspPointParams scaled_label_sampling() {
  LabelGraspPointParams params;
  // 17 classes: seeds 1–3 each plan at least 10× the paper's 231 attempts (16 gave 2286 on
  // seed 3).
  params.label_classes = 17;
  params.min_class_fraction = 0.02;
  params.min_cluster_fraction = 0.05;
  params.dbscan_min_points = 20;
  return params;
}

std::vector<PaperSweep> paper_sweeps(const PaperSweepOptions& options) {
  const std::vector<PaperObject> objects =
      paper_objects(options.object_set, options.objects_dir, options.cache_dir);
  std::vector<PaperSweep> out;
  for (const int set : {4, 5}) {
    PaperSweep sweep{std::to_string(set), {}};
    SweepConfig& config = sweep.config;
    config.angles_deg = angle_set(set);
    config.sampler = GraspSampler::labels;
    if (options.scaled) config.labels = scaled_label_sampling();
    config.camera_offset = kPr2HeadCameraOffset;
    // The authors' labels came from Gazebo's grasp-fix plug-in (the object welded to the palm
    // once both fingers press on it from opposite sides), then the turn upwards and the check
    // that it is still held: that is the grasp_fix model. `hold` (fingers alone) stays one
    // override away.
    config.physics.success_model = SuccessModel::grasp_fix;
    config.object_set = to_string(options.object_set);
    if (options.object_set == ObjectSet::schulz2017) config.support_height_m = kLowTableTop_m;
    for (const PaperObject& object : objects) {
      SweepObject entry{object.body, object.mesh, {}, {}, {}};
      for (const NamedPose& pose : object.poses) {
        if (!pose.in_paper && !options.scaled) continue;
        entry.start_orientations.push_back(rpy_rotation(pose.roll, pose.pitch, pose.yaw));
        entry.points_per_pose.push_back(0);  // unused by the label sampler
        entry.pose_names.push_back(pose.name);
      }
      config.objects.push_back(std::move(entry));
    }
    out.push_back(std::move(sweep));
  }
  return out;
}

}  // namespace graspd
