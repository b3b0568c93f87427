// paper_sweeps.h — the paper's data set as sweep configurations (Section 6.1, Tables 1 and 2),
// and a scaled version of it for experiments that need narrower confidence intervals.
//
// `--paper`: the can in 2 poses, the drill in 3, the hammer in 2 (paper_objects.h says which),
// each swept once with the 4-angle and once with the 5-angle roll set; grasp points come from
// the authors' label clustering, so their number (and the attempt count) is emergent; the
// camera sits where the PR2's head Kinect did (about 1.08 m from the object, 41° above the
// horizontal); success is judged as the authors judged it: the grasp-fix model (their Gazebo
// plug-in), then the reorientation check, no shake. `scaled`: every listed pose and a finer
// label clustering, for at least 10× the attempts. Units: metres, degrees.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "physics/simulation/resting_poses.h"
#include "physics/sweeps/paper_objects.h"
#include "physics/sweeps/sweep.h"

namespace graspd {

// The paper's data set as it ran (`paper`) or scaled for narrower intervals (`scaled`); the
// names, from this one table, are what results, reports and report folders call them.
enum class PaperConfiguration { paper, scaled };
const char* to_string(PaperConfiguration configuration);
inline PaperConfiguration paper_configuration(bool scaled) {
  return scaled ? PaperConfiguration::scaled : PaperConfiguration::paper;
}

struct PaperSweep {
  AngleSet angle_set = AngleSet::custom;
  SweepConfig config;
};

struct PaperSweepOptions {
  ObjectSet object_set = ObjectSet::schulz2017;
  bool scaled = false;
  std::string objects_dir;
  std::string cache_dir;  // convex decompositions ("" for none)
  // Objects by name or path instead of the set's can, drill and hammer; an object set (a folder
  // of model folders) stands for its members (expand_object_set). "can", "drill" and "hammer"
  // keep their listed poses; any other object is swept in its resting poses (resting_poses.h,
  // found once for both angle sets, with the default physics and `resting`).
  std::vector<std::string> objects;
  RestingPoseParams resting;
  // Non-empty (canonical): every object must lie in this folder, its meshes too.
  std::filesystem::path confine_to;
};

// The PR2 head Kinect relative to the object's centre: 0.82 m back (the robot stands on −X),
// 0.71 m up: 40.9° above the horizontal.
inline const Eigen::Vector3f kPr2HeadCameraOffset{-0.82f, 0.0f, 0.71f};

// One configuration per angle set, in the order 4, 5. Throws what loading the objects throws,
// and std::invalid_argument when two objects have the same name. `notes` (optional) receives a
// line per object that was loaded differently than its file says (load_object's warnings) and
// per resting-pose survey.
std::vector<PaperSweep> paper_sweeps(const PaperSweepOptions& options,
                                     std::vector<std::string>* notes = nullptr);

// The paper's Table 2: (success, failed, unfeasible) per (object, angle set).
using OutcomeCounts = std::array<int, 3>;
const std::map<std::pair<std::string, std::string>, OutcomeCounts>& paper_table2();

// The label clustering of the scaled configuration (finer than the authors').
LabelGraspPointParams scaled_label_sampling();

}  // namespace graspd
