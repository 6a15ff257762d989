#pragma once
// The words of plan.json and report.json (docs/plan-format.md) as enums, and the one place each
// meets its strings. The solver, the plan and report files, the executor, the replanner and the
// benchmark all speak these types; a string becomes one of them only through fromName (which
// says when it is none of them) or parseName (which throws the reader's InputError).
#include <optional>
#include <string>
#include <string_view>

namespace tangle::plan {

// Which gripper holds the ring. None: the scenario's support (fixture or resting) carries it.
enum class Holder { None, Right, Left, Both };
enum class Arm { Right, Left };
// What a plan sample is doing (docs/plan-format.md, "phase").
enum class Phase { Approach, Grasp, Ring, Handoff, Release, Retreat, Rest };
enum class EventType { Grasp, Release };
// How the ring is held when no gripper holds it: welded to its fixture, or resting by contact.
enum class Support { Fixture, Resting };
// Which half-turn makes a grasp "flipped" (the paper's Fig. 6 says only "rotated 180 degrees on
// an axis"). Paper: about the approach axis (the other wrist roll; the PR2's wrist roll is endless,
// so it reaches what the regular grasp reaches). Faces: for aligned grasps about the tube, from the
// ring's other face, the way to a ring lying against the card on one face (docs/physics.md);
// sideways grasps as in Paper (turned about the tube the palm would sit inside the ring).
enum class GraspSet { Paper, Faces };

// Level 2's order of work: plan arms only for the chosen grasp (lazy) or for every feasible
// candidate before ranking (eager, the paper's).
enum class Strategy { Lazy, Eager };
// Where a solve stopped without a plan (report.json "failed_phase"; None: it did not fail).
// Resume happens only when replanning from an execution state, never in `tangle solve`.
enum class FailedPhase {
  None, Input, RingPlanning, FirstGrasp, GraspSearch, Handoff, Retreat, FinalRelease, TimeLimit, Resume
};

// The file's word for a value ("none", "right", "handoff", "ring_planning", ...; FailedPhase::None
// is "", as report.json writes it).
std::string_view name(Holder v);
std::string_view name(Arm v);
std::string_view name(Phase v);
std::string_view name(EventType v);
std::string_view name(Support v);
std::string_view name(Strategy v);
std::string_view name(GraspSet v);
std::string_view name(FailedPhase v);
template <class E>
std::string nameString(E v) {
  return std::string(name(v));
}

// The value a word names, or nullopt: an unknown word never turns into a default.
template <class E>
std::optional<E> fromName(std::string_view word);
// The same for a reader: an unknown word is InputError(where, field, "unknown <kind> '<word>'
// (<every word>)").
template <class E>
E parseName(std::string_view word, const std::string& where, const std::string& field);
// "none, right, left, both": every word of E, for messages.
template <class E>
std::string allNames();

}  // namespace tangle::plan
