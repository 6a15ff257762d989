#include "exec/executor.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "exec/constraints.hpp"
#include "exec/disturbance.hpp"
#include "exec/measurements.hpp"
#include "exec/replanning.hpp"
#include "exec/scene.hpp"
#include "exec/servos.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

namespace tangle::exec {
namespace {

// The playback thread's CPU time: the simulation's speed on a shared machine.
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void checkOptions(const ExecOptions& o) {
  if (!(o.frameRate > 0) || !std::isfinite(o.frameRate))
    throw InputError("execute", "frame rate", "must be a positive number");
  if (!(o.settleTime >= 0) || !std::isfinite(o.settleTime))
    throw InputError("execute", "settle time", "must be a non-negative number");
}

// The plan (its step bounds are the planner's business, not playback's) and the options.
const plan::Plan& checked(const plan::Plan& p, const ExecOptions& o) {
  plan::CheckOptions check;
  check.checkSteps = false;
  validatePlan(p, p.path.empty() ? std::string("plan") : p.path, check);
  checkOptions(o);
  return p;
}

std::unique_ptr<RingConstraints> makeConstraints(const ExecOptions& o, mjModel* m, const ExecScene& scene,
                                                 const std::string& where) {
  if (o.constraints) return o.constraints(m, scene, where);
  if (o.grasp == GraspMode::Weld) return std::make_unique<WeldConstraints>(m, scene, where, o.grip);
  return std::make_unique<FrictionConstraints>(m, scene, where, o.grip);
}

// One playback: the executor's own model and data, the plan as it is played (replans splice
// into it), and the parts that act at every step.
class Playback {
 public:
  Playback(const plan::Plan& original, const std::string& sceneXml, const ExecOptions& o, FrameSink* sink)
      : o_(o),
        sink_(sink),
        plan_(checked(original, o)),
        model_(sim::loadModel(sceneXml)),
        m_(model_.get()),
        data_(sim::makeData(m_)),
        d_(data_.get()),
        scene_(m_, sceneXml),
        servos_(m_, plan_.joints, o.velocityFeedforward, sceneXml),
        constraints_(makeConstraints(o, m_, scene_, sceneXml)),
        disturbances_(o.disturbances, original.duration(), o.disturbanceClearance),
        replanning_(o.replanner, o.replanning),
        measurements_(servos_.all().size()),
        dt_(m_->opt.timestep) {
    r_.plan = plan_.path;
    r_.model = sceneXml;
    r_.problem = plan_.problem;
    r_.options = o;
    r_.options.constraints = nullptr;
    r_.options.disturbance = nullptr;
    r_.options.replanner = nullptr;
    r_.timestep = dt_;
    r_.graspMode = graspModeName(constraints_->mode());
    startState();
    planEnd();
  }

  ExecutionResult run() {
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = threadCpuSeconds();
    for (long step = 0; step <= nSteps_; ++step) {
      const double t = static_cast<double>(step) * dt_;
      d_->time = t;
      if (!grip_.waiting) playEventsDue(replanning_.referenceTime(t));
      const size_t disturbed = disturbances_.applied().size();
      disturbances_.applyDue(t, {m_, d_, scene_, *constraints_, servos_}, hold_.holder, plan_, nextSample_,
                             [&](std::string why) { replanning_.request(t, std::move(why)); });
      if (disturbances_.applied().size() != disturbed) {
        mj_kinematics(m_, d_);
        measurements_.rebaseHolds(d_, scene_, o_.imposedRelax);
        for (size_t k = disturbed; k < disturbances_.applied().size(); ++k)
          if (!disturbances_.applied()[k].failure.empty()) measurements_.graspFailed(disturbances_.applied()[k].failure);
      }
      if (replanning_.due(t, d_, scene_)) replanNow(t);
      const bool still = replanning_.pending() || grip_.waiting;
      servos_.follow(plan_, grip_.waiting ? grip_.tEvent : replanning_.referenceTime(t), still);
      servos_.command(d_);
      constraints_->command(d_);
      mj_step1(m_, d_);  // positions, velocities, contacts, qfrc_bias at time t
      if (grip_.waiting) awaitGrip(t);
      measurements_.step(t, m_, d_, servos_, scene_, *constraints_, hold_.holder);
      checkSamplesDue(t);
      frameDue(t);
      if (step == nSteps_) break;  // the last state is measured, not advanced
      if (o_.gravityCompensation) servos_.compensateGravity(d_);
      if (o_.disturbance) o_.disturbance(m_, d_, t);
      mj_step2(m_, d_);
      ++r_.steps;
    }
    if (sink_) sink_->finish();
    r_.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    r_.cpuTime = threadCpuSeconds() - cpu0;
    return finish();
  }

 private:
  // The home keyframe for unlisted joints, the plan's first sample, the start ring on its support.
  void startState() {
    const int home = mj_name2id(m_, mjOBJ_KEY, "home");
    if (home >= 0) mj_resetDataKeyframe(m_, d_, home);
    else mj_resetData(m_, d_);
    servos_.place(d_, plan_.samples.front());
    const int adr = scene_.puzzle.ringQposAdr;
    plan_.startRing.toMujoco(d_->qpos + adr, d_->qpos + adr + 3);
    mju_zero(d_->qvel, m_->nv);
    mj_forward(m_, d_);
    constraints_->start(d_, plan_.startSupport);
    r_.startSupport.planned = plan::nameString(plan_.startSupport);
    r_.startSupport.fixture = plan_.startSupport == plan::Support::Fixture;
    r_.startSupport.touching = ringTouches(m_, d_, scene_);
  }

  // The run lasts the plan and the settle time (again after a replan moved the plan's end).
  void planEnd() {
    tEnd_ = plan_.duration() + o_.settleTime;
    nSteps_ = static_cast<long>(std::ceil(tEnd_ / dt_ - 1e-9));
    frameCount_ = static_cast<int>(std::floor(tEnd_ * o_.frameRate + 1e-9)) + 1;
  }

  // Events due at plan time tRef act from this step on (fresh kinematics for the anchors).
  void playEventsDue(double tRef) {
    const auto due = [&] { return nextEvent_ < plan_.events.size() && plan_.events[nextEvent_].t <= tRef + 1e-9; };
    if (!due()) return;
    mj_kinematics(m_, d_);
    while (due()) {
      const plan::Event& e = plan_.events[nextEvent_++];
      hold_.apply(e.type, e.arm, e.grasp);
      if (e.type == plan::EventType::Grasp) {
        const std::string failure = constraints_->grasp(d_, e.arm);
        if (!failure.empty()) measurements_.graspFailed(failure);
        ++r_.grasps;
        if (constraints_->awaitsGrip()) {
          // The clock stands from here until the grip stands; later events wait with it.
          grip_ = {true, e.arm, e.grasp, e.t, d_->time, -1};
          return;
        }
        measurements_.holdStarted(e.arm, e.grasp, d_->time, 0, failure.empty(), d_, scene_);
      } else {
        measurements_.holdEnded(e.arm, d_->time);
        const bool last = hold_.holder == plan::Holder::None && nextEvent_ == plan_.events.size();
        constraints_->release(d_, e.arm, last, plan_.goalSupport);
        ++r_.releases;
      }
    }
  }

  // While the plan clock stands for a grip (contacts of time t current): both pads on the tube
  // and the fingers still for GripOptions::stillFor, or the longest wait. Then the support lets
  // go and the rest of the plan is delayed by the wait.
  void awaitGrip(double t) {
    const GripOptions& g = o_.grip;
    if (constraints_->gripStands(m_, d_, grip_.arm)) {
      if (grip_.standsSince < 0) grip_.standsSince = t;
    } else {
      grip_.standsSince = -1;
    }
    const bool stood = grip_.standsSince >= 0 && t - grip_.standsSince >= g.stillFor - 1e-9;
    if (!stood && t - grip_.tStart < g.maxWait - 1e-9) return;
    grip_.waiting = false;
    const double delay = t - grip_.tStart;
    if (!stood)
      measurements_.graspFailed("grip of the " + plan::nameString(grip_.arm) + " gripper (grasp " +
                                std::to_string(grip_.grasp) + ") did not stand within " + fmt("%.2f", g.maxWait) +
                                " s of t = " + fmt("%.3f", grip_.tStart) + " s (both pads on the tube, fingers still)");
    constraints_->gripStood(d_, grip_.arm);
    measurements_.holdStarted(grip_.arm, grip_.grasp, grip_.tStart, delay, stood, d_, scene_);
    r_.gripWait += delay;
    for (size_t j = servos_.segment() + 1; j < plan_.samples.size(); ++j) plan_.samples[j].t += delay;
    for (size_t j = nextEvent_; j < plan_.events.size(); ++j) plan_.events[j].t += delay;
    planEnd();
  }

  // The state now, a new plan from it, spliced in at t; the run's end moves either way.
  void replanNow(double t) {
    replanning_.replan(t, m_, d_, scene_, hold_, plan_, servos_.segment(), nextEvent_);
    planEnd();
    nextSample_ = servos_.segment() + 1;
  }

  // The ring against the plan's samples due by t. Off the plan (a disturbance): replan from here
  // once the ring has settled; what the disturbance did until then is not held against the run.
  // After a resting goal's drop (its last release) the ring is physics' to put down: it leaves the
  // plan's ring, which stays at the drop pose, by design, and a replan would grasp it again. It is
  // judged by where it comes to rest (the settled goal), not against that static ring.
  void checkSamplesDue(double t) {
    const bool dropped = plan_.goalSupport == plan::Support::Resting && hold_.holder == plan::Holder::None &&
                         nextEvent_ == plan_.events.size() && r_.releases > 0;
    while (nextSample_ < plan_.samples.size() && plan_.samples[nextSample_].t <= t + 1e-9) {
      const sim::Pose ring = bodyPose(d_, scene_.puzzle.ringBody);
      const plan::Sample& s = plan_.samples[nextSample_];
      const double dp = (ring.p - s.ring.p).norm(), da = sim::angleBetween(ring.q, s.ring.q);
      if (!dropped && (dp > o_.replanPosition || da > o_.replanAngle))
        replanning_.request(t, "ring " + fmt("%.1f", dp * 1e3) + " mm / " + fmt("%.3f", da) +
                                   " rad off the plan at sample " + std::to_string(nextSample_));
      if (!replanning_.pending() && !dropped) measurements_.ringAtSample(ring, s, static_cast<int>(nextSample_));
      ++nextSample_;
    }
  }

  void frameDue(double t) {
    if (!sink_ || nextFrame_ >= frameCount_ || t < nextFrame_ / o_.frameRate - 1e-9) return;
    FrameInfo fi;
    fi.m = m_;
    fi.d = d_;
    fi.problem = plan_.problem;
    fi.time = t;
    fi.duration = tEnd_;
    fi.phase = plan::nameString(plan_.samples[servos_.segment()].phase);
    fi.holder = hold_.holder;
    fi.graspCount = r_.grasps;
    fi.frameIndex = nextFrame_;
    fi.frameCount = frameCount_;
    sink_->frame(fi);
    ++nextFrame_;
  }

  ExecutionResult finish() {
    r_.samples = static_cast<int>(plan_.samples.size());
    r_.events = static_cast<int>(plan_.events.size());
    r_.goalRing = plan_.restingGoal();  // a resting goal: where physics settled it at planning time
    r_.simTime = static_cast<double>(r_.steps) * dt_;
    r_.frames = nextFrame_;
    mj_forward(m_, d_);
    r_.finalRing = bodyPose(d_, scene_.puzzle.ringBody);
    r_.finalPositionError = (r_.finalRing.p - r_.goalRing.p).norm();
    r_.finalAngleError = sim::angleBetween(r_.finalRing.q, r_.goalRing.q);
    r_.finalTiltTwist = sim::tiltAndTwist(r_.goalRing.q, r_.finalRing.q, Eigen::Vector3d::UnitZ());
    r_.finalSpeed = Eigen::Vector3d(d_->qvel + scene_.ringDof).norm();
    r_.finalSpin = Eigen::Vector3d(d_->qvel + scene_.ringDof + 3).norm();
    static_cast<Measured&>(r_) = measurements_.finish(servos_, plan_);
    r_.goalSupport.planned = plan::nameString(plan_.goalSupport);
    r_.goalSupport.fixture = m_->eq_active[mj_name2id(m_, mjOBJ_EQUALITY, "ring_fixture")] != 0;
    r_.goalSupport.touching = ringTouches(m_, d_, scene_);
    const FinalRingError final{r_.finalPositionError, r_.finalAngleError, r_.finalTiltTwist,
                               plan_.goalSupport == plan::Support::Resting, r_.finalSpeed};
    r_.reasons = verdict(r_, final, o_, m_, d_);
    if (plan_.goalSupport == plan::Support::Resting) {  // at rest on what carries it: not the robot, not the floor
      const auto& touch = r_.goalSupport.touching;
      const bool carried = std::any_of(touch.begin(), touch.end(), [](const std::string& c) { return c != "robot" && c != "world"; });
      std::string list;
      for (const auto& c : touch) list += (list.empty() ? "" : ", ") + c;
      if (!carried || std::find(touch.begin(), touch.end(), "robot") != touch.end())
        r_.reasons.push_back("the ring does not rest on its support at the end (it touches: " + (list.empty() ? "nothing" : list) + ")");
    }
    r_.passed = r_.reasons.empty();
    r_.replans = replanning_.records();
    r_.disturbancesApplied = disturbances_.applied();
    r_.executed = std::move(plan_);
    return std::move(r_);
  }

  const ExecOptions& o_;
  FrameSink* sink_;
  plan::Plan plan_;
  sim::ModelPtr model_;
  mjModel* m_;
  sim::DataPtr data_;
  mjData* d_;
  ExecScene scene_;
  Servos servos_;
  std::unique_ptr<RingConstraints> constraints_;
  Disturbances disturbances_;
  Replanning replanning_;
  Measurements measurements_;
  plan::Hold hold_;
  struct GripWait {
    bool waiting = false;
    plan::Arm arm = plan::Arm::Right;
    int grasp = -1;
    double tEvent = 0, tStart = 0;  // the event's plan time; the physics time the wait began
    double standsSince = -1;
  } grip_;
  ExecutionResult r_;
  double dt_, tEnd_ = 0;
  long nSteps_ = 0;
  int frameCount_ = 0, nextFrame_ = 0;
  size_t nextEvent_ = 0, nextSample_ = 0;
};

}  // namespace

ExecutionResult execute(const plan::Plan& plan, const std::string& sceneXml, const ExecOptions& options,
                        FrameSink* sink) {
  return Playback(plan, sceneXml, options, sink).run();
}

}  // namespace tangle::exec
