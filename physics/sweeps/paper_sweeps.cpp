// paper_sweeps.cpp — see paper_sweeps.h.
#include "physics/sweeps/paper_sweeps.h"

#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>

#include "core/geometry/rotations.h"
#include "physics/objects/object_library.h"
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

namespace {

// A paper object with the poses of its configuration.
SweepObject paper_entry(const PaperObject& object, bool scaled) {
  SweepObject entry{object.body, object.mesh, {}, {}, {}};
  for (const NamedPose& pose : object.poses) {
    if (!pose.in_paper && !scaled) continue;
    entry.start_orientations.push_back(rpy_rotation(pose.roll, pose.pitch, pose.yaw));
    entry.points_per_pose.push_back(0);  // unused by the label sampler
    entry.pose_names.push_back(pose.name);
  }
  return entry;
}

std::string percent(double fraction) {
  return std::to_string(static_cast<int>(std::lround(100.0 * fraction))) + "%";
}

// Any other object in its resting poses, most frequent first ("rest1", …).
SweepObject resting_entry(const std::string& spec, const PaperSweepOptions& options,
                          double support_height_m, std::vector<std::string>* notes) {
  const LoadedObject loaded = load_object(spec, options.objects_dir, options.confine_to);
  if (notes)
    for (const std::string& warning : loaded.warnings) notes->push_back(warning);
  SweepObject entry{
      simulated_object(loaded.name, loaded.mesh, loaded.model.mass_kg,
                       loaded.model.collisions.empty() ? 1.0 : loaded.model.collisions[0].mu,
                       options.cache_dir, loaded.convex_parts, loaded.mass_properties),
      loaded.mesh,
      {},
      {},
      {}};
  const RestingPoseSurvey survey =
      find_resting_poses(*entry.object, entry.mesh, support_height_m, options.resting);
  if (survey.poses.empty())
    throw std::runtime_error("object '" + loaded.name + "' came to rest in none of " +
                             std::to_string(survey.drops) + " drops (" +
                             std::to_string(survey.never_settled) + " never settled, " +
                             std::to_string(survey.rolled_off) + " rolled away)");
  std::string line = loaded.name + ": " + std::to_string(survey.settled) + " of " +
                     std::to_string(survey.drops) + " drops at rest (" +
                     std::to_string(survey.never_settled) + " never settled, " +
                     std::to_string(survey.rolled_off) + " rolled away), " +
                     std::to_string(survey.distinct) + " distinct poses; swept:";
  for (std::size_t i = 0; i < survey.poses.size(); ++i) {
    entry.start_orientations.push_back(survey.poses[i].rotation);
    entry.points_per_pose.push_back(0);
    entry.pose_names.push_back("rest" + std::to_string(i + 1));
    line += " rest" + std::to_string(i + 1) + " " + percent(survey.poses[i].frequency);
  }
  if (notes) notes->push_back(line);
  return entry;
}

}  // namespace

const char* to_string(PaperConfiguration configuration) {
  return configuration == PaperConfiguration::scaled ? "scaled" : "paper";
}

std::vector<PaperSweep> paper_sweeps(const PaperSweepOptions& options,
                                     std::vector<std::string>* notes) {
  const double support_height_m =
      options.object_set == ObjectSet::schulz2017 ? kLowTableTop_m : SweepConfig{}.support_height_m;
  std::vector<SweepObject> entries;
  if (options.objects.empty()) {
    for (const PaperObject& object :
         paper_objects(options.object_set, options.objects_dir, options.cache_dir))
      entries.push_back(paper_entry(object, options.scaled));
  } else {
    std::optional<std::vector<PaperObject>> paper;
    std::set<std::string> names;
    for (const std::string& set_spec : options.objects)
      for (const std::string& spec : expand_object_set(set_spec, options.objects_dir)) {
        if (is_paper_object_name(spec)) {
          if (!paper)
            paper = paper_objects(options.object_set, options.objects_dir, options.cache_dir);
          for (const PaperObject& object : *paper)
            if (object.name == spec) entries.push_back(paper_entry(object, options.scaled));
        } else {
          entries.push_back(resting_entry(spec, options, support_height_m, notes));
        }
        if (!names.insert(entries.back().object->name).second)
          throw std::invalid_argument("two objects are named '" + entries.back().object->name +
                                      "' (" + spec + ")");
      }
  }
  std::vector<PaperSweep> out;
  for (const int set : {4, 5}) {
    PaperSweep sweep{set == 4 ? AngleSet::four : AngleSet::five, {}};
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
    config.object_set = options.objects.empty() ? to_string(options.object_set) : "custom";
    config.support_height_m = support_height_m;
    config.objects = entries;
    out.push_back(std::move(sweep));
  }
  return out;
}

}  // namespace graspd
