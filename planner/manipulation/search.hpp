#pragma once
// Level 2's search (paper, section III-B): along the level-1 ring path, the grasp that holds
// longest is taken first; at the end of its hold the ring is handed to the other arm; a dead end
// backtracks to the next candidate. search.cpp is the search, moves.cpp the arm moves it strings
// together (approach, hand-off, retreat, release) into a Track.
#include <ompl/base/PlannerTerminationCondition.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "plan/report.hpp"
#include "planner/motion/arm_planner.hpp"
#include "planner/motion/follower.hpp"
#include "planner/world/manip_world.hpp"
#include "planner/manipulation/track.hpp"
#include "planner/manipulation/two_level.hpp"

namespace tangle::planner {

// TANGLE_DEBUG=1 prints the grasp search as it goes (stderr).
bool searchDebug();

// Why a search found no track.
struct SearchFailure {
  std::string why;
  plan::FailedPhase phase = plan::FailedPhase::None;
};

class Search {
 public:
  // `stats`: the report whose counts and phase times the search adds to.
  // `supports`: the path's lift / set-down, where the ring may touch its supports.
  Search(const ManipWorld& w, std::vector<sim::Pose> path, const SolveOptions& o,
         ompl::base::PlannerTerminationCondition ptc, plan::SolveReport& stats, SupportSegments supports = {});

  // Track from the ring on its fixture at path[0] to the goal.
  std::optional<Track> run(SearchFailure& failure);
  // Replanning: the track from `st` (the ring at path[0]) to the goal.
  std::optional<Track> resume(const ResumeState& st, SearchFailure& failure);
  // Does a grasp of either arm, from its rest pose, reach the ring at path[k] (IK and the follow
  // check)? A route whose end no grasp reaches cannot end with a release there.
  bool graspable(int k);

 private:
  // A grasp the free arm could take at a path step, and how far it would carry the ring.
  struct Candidate {
    Arm arm;
    const Grasp* grasp;
    std::vector<double> state;     // at the switch index, both arms at their grasp configurations
    FollowResult follow;           // from the switch index, other arm at rest
    std::optional<Track> handoff;  // eager: motions planned before ranking
  };

  // search.cpp: the search.
  std::optional<Track> firstGrasp(const std::vector<double>& state, SearchFailure& failure);
  std::optional<Track> resumeHolding(const ResumeState& st, Arm arm, std::vector<double> state, Track t,
                                     SearchFailure& failure);
  std::optional<Track> continueFrom(int i, Arm arm, const Grasp& g, const std::vector<double>& state,
                                    const FollowResult& follow, int depth, bool handoffAtStart = false);
  std::optional<Track> tryHandoffs(int i, int k, Arm arm, const Grasp& g, const std::vector<double>& state,
                                   const FollowResult& follow, int depth);
  std::vector<Candidate> candidates(int k, const std::vector<double>& state, std::optional<Arm> holder);
  std::vector<Candidate> planEager(std::vector<Candidate> ranked, const std::vector<double>& state,
                                   std::optional<Arm> holder);
  std::optional<Candidate> evaluate(Arm s, const Grasp& g, int k, int end, const std::vector<double>& state,
                                    std::optional<Arm> holder, mjData* d) const;
  std::vector<ArmQ> seeds(Arm s, const std::vector<double>& state, std::optional<Arm> holder) const;
  SearchFailure searchFailure() const;  // after the candidates ran out (or the time)
  // Both arms at rest, fingers open, the ring at `ring`: where a search starts.
  std::vector<double> restState(const sim::Pose& ring) const;

  // moves.cpp: the moves a track is made of.
  bool approach(Track& t, Arm s, const Grasp& g, const std::vector<double>& from, const std::vector<double>& graspState,
                plan::Holder holder);
  // A grasp let go of (or taken): how far the fingers open, and the straight tool line off the
  // grasp with them that open (from the grasp; an approach runs it backwards).
  struct GripLine {
    double opening = 0;
    std::vector<ArmQ> line;  // empty: none
  };
  // The widest opening of arm s's fingers from `closed` (in `state`, at the grasp) whose sweep is
  // clear (fingersClear), with a back-off line: fully open where there is room, less next to the
  // card, where opening fully swings the finger tips into it.
  GripLine looseGrip(Arm s, const std::vector<double>& state, double closed);
  GripLine approachLine(Arm s, const Grasp& g, const std::vector<double>& graspState);
  bool approachAlong(Track& t, Arm s, const Grasp& g, const std::vector<double>& from, const GripLine& line,
                     plan::Holder holder);
  bool handoff(Track& t, Arm holder, const Candidate& c, const std::vector<double>& atK);
  std::vector<ArmQ> backOff(Arm s, const std::vector<double>& state, mjData* d) const;
  ArmPlan planRetreat(Arm s, const std::vector<double>& state, const std::vector<ArmQ>& back,
                      const ompl::base::PlannerTerminationCondition& ptc, std::uint64_t seed) const;
  bool appendRetreat(Track& t, Arm s, std::vector<double> state, plan::Holder holder, const std::vector<ArmQ>& back,
                     const ArmPlan& p, std::uint64_t seed);
  bool retreat(Track& t, Arm s, const std::vector<double>& state, plan::Holder holder);
  bool finalRelease(Track& t, Arm s, const Grasp& g);
  void appendFollow(Track& t, Arm arm, int i, const FollowResult& f, std::vector<double> state) const;
  // Are the finger states fingers() would step through (both ends and the midpoints included)
  // clear (ManipWorld::checkFingers) of everything but the ring? Fingers open and close next to the card.
  bool fingersClear(const std::vector<double>& state, Arm s, double from, double to) const;
  void fingers(Track& t, std::vector<double>& state, Arm s, double from, double to, plan::Holder holder,
               plan::Phase phase) const;
  void push(Track& t, std::vector<double>& state, Arm s, const ArmQ& q, plan::Holder holder, plan::Phase phase) const;
  std::uint64_t nextArmSeed();
  bool fail(std::string why, plan::FailedPhase phase);

  const ArmQ& rest(Arm s) const { return rest_[static_cast<std::size_t>(plan::index(s))]; }
  int workers() const { return std::max(1, o_.threads); }

  const ManipWorld& w_;
  std::vector<sim::Pose> path_;
  SupportSegments supports_;
  const SolveOptions& o_;
  ompl::base::PlannerTerminationCondition ptc_;
  plan::SolveReport& st_;
  sim::DataPtr d_;
  std::vector<sim::DataPtr> workerData_;
  std::array<ArmQ, 2> rest_{}, tucked_{};
  std::string lastFailure_;
  plan::FailedPhase lastPhase_ = plan::FailedPhase::None;
  // (path step, arm, grasp id) from which continuing was searched in full and failed. The rest
  // of the search depends on these almost alone (the released arm is back at rest), so a dead
  // end is not searched again from another branch: without this, backtracking re-explores the
  // same failing subtrees and CenterHook replans ran into their time limit.
  std::set<std::tuple<int, int, int>> deadEnds_;
  std::uint64_t armPlans_ = 0;
};

}  // namespace tangle::planner
