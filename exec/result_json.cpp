// execution.json: the verdict and what was measured (docs/robustness.md, docs/plan-format.md).
#include "exec/executor.hpp"

#include <algorithm>

namespace tangle::exec {

nlohmann::json ExecutionResult::toJson() const {
  using nlohmann::json;
  json j;
  j["format"] = "tangle-execution";
  j["version"] = 1;
  j["plan"] = plan;
  j["model"] = model;
  j["problem"] = problem;
  j["passed"] = passed;
  j["reasons"] = reasons;
  j["grasp_mode"] = graspMode;
  j["final_ring"] = {{"pose", finalRing.toArray7()},
                     {"goal", goalRing.toArray7()},
                     {"position_error_m", finalPositionError},
                     {"angle_error_rad", finalAngleError},
                     {"tilt_rad", finalTiltTwist.tilt},
                     {"twist_rad", finalTiltTwist.twist},
                     {"max_position_error_m", options.maxFinalPosition},
                     {"max_angle_error_rad", options.maxFinalAngle},
                     {"max_rest_twist_rad", options.maxRestTwist},
                     {"speed_m_s", finalSpeed},
                     {"spin_rad_s", finalSpin},
                     {"max_speed_m_s", options.maxFinalSpeed},
                     {"settle_s", options.settleTime}};
  const auto support = [](const SupportRecord& s) {
    return json{{"planned", s.planned}, {"fixture", s.fixture}, {"touching", s.touching}};
  };
  j["support"] = {{"start", support(startSupport)}, {"goal", support(goalSupport)}};
  json hj = json::array();
  double worst = 0, worstAngle = 0;
  for (const HoldRecord& h : holds) {
    hj.push_back({{"arm", h.arm},
                  {"grasp", h.grasp},
                  {"t_grasp", h.tGrasp},
                  {"grip_wait_s", h.gripSeconds},
                  {"grip_stood", h.gripStood},
                  {"t_release", h.tRelease},
                  {"max_slip_m", h.maxSlip},
                  {"max_slip_rad", h.maxSlipAngle},
                  {"imposed_slip_m", h.imposedSlip},
                  {"imposed_slip_rad", h.imposedSlipAngle},
                  {"imposed_grip_depth_m", h.imposedGripDepth},
                  {"grip_depth_m", h.gripDepth}});
    worst = std::max(worst, h.maxSlip);
    worstAngle = std::max(worstAngle, h.maxSlipAngle);
  }
  j["holds"] = hj;
  j["max_slip_m"] = worst;
  j["max_slip_rad"] = worstAngle;
  j["max_slip_allowed"] = {{"m", options.maxSlip}, {"rad", options.maxSlipAngle}};
  j["grip_wait_s"] = gripWait;
  j["grasp_failures"] = graspFailures;
  json byCat = json::object();
  for (const auto& [k, v] : penetrationByCategory) byCat[k] = v;
  j["penetration"] = {{"max_depth_m", maxPenetration},
                      {"max_allowed_m", options.maxPenetration},
                      {"time_s", penetrationTime},
                      {"pair", penetrationPair},
                      {"by_category_m", byCat},
                      {"grip_m", gripPenetration},
                      {"grip_max_allowed_m", options.maxGripPenetration},
                      {"grip_time_s", gripPenetrationTime},
                      {"grip_pair", gripPenetrationPair}};
  json tr = json::object();
  for (const GroupTracking& g : tracking)
    tr[g.group] = {{"max_rad", g.maxError}, {"rms_rad", g.rmsError}, {"worst_joint", g.worstJoint},
                   {"time_s", g.worstTime}};
  j["tracking"] = tr;
  json pj = json::object();
  for (const auto& [k, v] : jointMaxError) pj[k] = v;
  j["tracking_per_joint_max_rad"] = pj;
  j["ring_deviation"] = {{"max_position_m", ringDeviation},
                         {"position_sample", ringDeviationSample},
                         {"max_angle_rad", ringDeviationAngle},
                         {"angle_sample", ringDeviationAngleSample},
                         {"max_allowed_position_m", options.maxRingDeviation},
                         {"max_allowed_angle_rad", options.maxRingDeviationAngle}};
  j["samples"] = samples;
  j["events"] = events;
  j["grasps"] = grasps;
  j["releases"] = releases;
  j["frames"] = frames;
  j["steps"] = steps;
  j["timestep_s"] = timestep;
  j["sim_time_s"] = simTime;
  j["wall_time_s"] = wallTime;
  j["realtime_factor"] = wallTime > 0 ? simTime / wallTime : 0.0;
  j["cpu_time_s"] = cpuTime;
  j["sim_per_cpu_s"] = cpuTime > 0 ? simTime / cpuTime : 0.0;
  json rp = json::array();
  for (const ReplanRecord& x : replans)
    rp.push_back({{"t", x.t}, {"reason", x.reason}, {"seconds", x.seconds}, {"success", x.success}, {"failure", x.failure}});
  j["replans"] = rp;
  j["replan_count"] = replans.size();
  json dj = json::array();
  for (const AppliedDisturbance& x : disturbancesApplied)
    dj.push_back({{"t", x.t}, {"target", x.target}, {"kind", x.kind}, {"asked_m", x.asked}, {"applied_m", x.applied},
                  {"stopped_by", x.stoppedBy}, {"text", x.text}});
  j["disturbances"] = dj;
  j["options"] = {{"grasp", graspModeName(options.grasp)},
                  {"pad_tolerance_m", options.grip.padTolerance},
                  {"grip_max_wait_s", options.grip.maxWait},
                  {"gravity_compensation", options.gravityCompensation},
                  {"velocity_feedforward", options.velocityFeedforward},
                  {"settle_time_s", options.settleTime},
                  {"frame_rate", options.frameRate}};
  return j;
}

}  // namespace tangle::exec
