// grasp_outcome_names.cpp — the names of a grasp's outcome, its reason and the approach's stop
// (grasp_attempt.h), as records and reports spell them: renaming one changes the records'
// format (server/experiment/grasp_record_json.cpp reads them back by these names).
#include "physics/simulation/grasp_attempt.h"

namespace graspd {

const char* to_string(GraspOutcome outcome) {
  switch (outcome) {
    case GraspOutcome::success:
      return "success";
    case GraspOutcome::failed:
      return "failed";
    case GraspOutcome::unfeasible:
      return "unfeasible";
  }
  return "unknown";
}

const char* to_string(GraspReason reason) {
  switch (reason) {
    case GraspReason::none:
      return "none";
    case GraspReason::nothing_grasped:
      return "nothing_grasped";
    case GraspReason::slipped_on_lift:
      return "slipped_on_lift";
    case GraspReason::dropped_on_reorient:
      return "dropped_on_reorient";
    case GraspReason::dropped_on_shake:
      return "dropped_on_shake";
    case GraspReason::pre_grasp_in_collision:
      return "pre_grasp_in_collision";
    case GraspReason::approach_from_below:
      return "approach_from_below";
    case GraspReason::out_of_reach:
      return "out_of_reach";
    case GraspReason::simulation_diverged:
      return "simulation_diverged";
  }
  return "unknown";
}

const char* to_string(ApproachStop stop) {
  switch (stop) {
    case ApproachStop::full_depth:
      return "full_depth";
    case ApproachStop::palm_contact:
      return "palm_contact";
    case ApproachStop::finger_blocked:
      return "finger_blocked";
    case ApproachStop::support_contact:
      return "support_contact";
  }
  return "unknown";
}

}  // namespace graspd
