#include "plan/vocabulary.hpp"

#include <array>
#include <utility>

#include "sim/error.hpp"

namespace tangle::plan {
namespace {

// One table per enum: its kind (for messages) and every value with its word, in enum order.
template <class E, std::size_t N>
struct Words {
  std::string_view kind;
  std::array<std::pair<E, std::string_view>, N> table;
};

constexpr Words<Holder, 4> kHolder{
    "holder", {{{Holder::None, "none"}, {Holder::Right, "right"}, {Holder::Left, "left"}, {Holder::Both, "both"}}}};
constexpr Words<Arm, 2> kArm{"arm", {{{Arm::Right, "right"}, {Arm::Left, "left"}}}};
constexpr Words<Phase, 7> kPhase{"phase",
                                 {{{Phase::Approach, "approach"}, {Phase::Grasp, "grasp"}, {Phase::Ring, "ring"},
                                   {Phase::Handoff, "handoff"}, {Phase::Release, "release"}, {Phase::Retreat, "retreat"},
                                   {Phase::Rest, "rest"}}}};
constexpr Words<EventType, 2> kEventType{"event type", {{{EventType::Grasp, "grasp"}, {EventType::Release, "release"}}}};
constexpr Words<Support, 2> kSupport{"support", {{{Support::Fixture, "fixture"}, {Support::Resting, "resting"}}}};
constexpr Words<GraspSet, 2> kGraspSet{"grasp set", {{{GraspSet::Paper, "paper"}, {GraspSet::Faces, "faces"}}}};
constexpr Words<Strategy, 2> kStrategy{"strategy", {{{Strategy::Lazy, "lazy"}, {Strategy::Eager, "eager"}}}};
constexpr Words<FailedPhase, 10> kFailedPhase{
    "failed phase",
    {{{FailedPhase::None, ""}, {FailedPhase::Input, "input"}, {FailedPhase::RingPlanning, "ring_planning"},
      {FailedPhase::FirstGrasp, "first_grasp"}, {FailedPhase::GraspSearch, "grasp_search"},
      {FailedPhase::Handoff, "handoff"}, {FailedPhase::Retreat, "retreat"}, {FailedPhase::FinalRelease, "final_release"},
      {FailedPhase::TimeLimit, "time_limit"}, {FailedPhase::Resume, "resume"}}}};

constexpr const auto& wordsOf(Holder) { return kHolder; }
constexpr const auto& wordsOf(Arm) { return kArm; }
constexpr const auto& wordsOf(Phase) { return kPhase; }
constexpr const auto& wordsOf(EventType) { return kEventType; }
constexpr const auto& wordsOf(Support) { return kSupport; }
constexpr const auto& wordsOf(Strategy) { return kStrategy; }
constexpr const auto& wordsOf(GraspSet) { return kGraspSet; }
constexpr const auto& wordsOf(FailedPhase) { return kFailedPhase; }

template <class E>
std::string_view wordOf(E v) {
  for (const auto& [value, word] : wordsOf(v).table)
    if (value == v) return word;
  return "?";  // only a value cast from outside the enum
}

}  // namespace

std::string_view name(Holder v) { return wordOf(v); }
std::string_view name(Arm v) { return wordOf(v); }
std::string_view name(Phase v) { return wordOf(v); }
std::string_view name(EventType v) { return wordOf(v); }
std::string_view name(Support v) { return wordOf(v); }
std::string_view name(Strategy v) { return wordOf(v); }
std::string_view name(GraspSet v) { return wordOf(v); }
std::string_view name(FailedPhase v) { return wordOf(v); }

template <class E>
std::optional<E> fromName(std::string_view word) {
  for (const auto& [value, w] : wordsOf(E{}).table)
    if (w == word) return value;
  return std::nullopt;
}

template <class E>
std::string allNames() {
  std::string s;
  for (const auto& [value, word] : wordsOf(E{}).table) {
    if (word.empty()) continue;
    if (!s.empty()) s += ", ";
    s += word;
  }
  return s;
}

template <class E>
E parseName(std::string_view word, const std::string& where, const std::string& field) {
  if (const auto v = fromName<E>(word)) return *v;
  throw InputError(where, field,
                   "unknown " + std::string(wordsOf(E{}).kind) + " '" + std::string(word) + "' (" + allNames<E>() + ")");
}

#define TANGLE_PLAN_WORDS(E)                                                       \
  template std::optional<E> fromName<E>(std::string_view);                         \
  template E parseName<E>(std::string_view, const std::string&, const std::string&); \
  template std::string allNames<E>();
TANGLE_PLAN_WORDS(Holder)
TANGLE_PLAN_WORDS(Arm)
TANGLE_PLAN_WORDS(Phase)
TANGLE_PLAN_WORDS(EventType)
TANGLE_PLAN_WORDS(Support)
TANGLE_PLAN_WORDS(Strategy)
TANGLE_PLAN_WORDS(GraspSet)
TANGLE_PLAN_WORDS(FailedPhase)
#undef TANGLE_PLAN_WORDS

}  // namespace tangle::plan
