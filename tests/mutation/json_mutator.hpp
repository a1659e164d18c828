#pragma once
// A deterministic JSON mutator for the mutation sweep (mutation_test.cpp) and the fuzzing corpus
// (make_corpus.cpp): from a seed and a base text (a model or a program) it makes one variant with one to
// three mutations at random places of the parsed tree, plus a short description for failure messages.
//
// Reproducible on every platform: its own PRNG (splitmix64) and integer arithmetic only for the random
// choices (no std::*_distribution, whose output differs between standard libraries).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rds::mutation {

// splitmix64 (Steele, Lea & Flood 2014), written out here: the whole state is one 64-bit counter.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next();
  // Uniform in [0, n) (n > 0), by multiply-shift: no modulo bias worth speaking of for small n.
  uint64_t below(uint64_t n);
  // True with probability percent / 100.
  bool chance(unsigned percent) { return below(100) < percent; }
  template <typename T>
  const T& pick(const std::vector<T>& v) {
    return v[below(v.size())];
  }

 private:
  uint64_t state_;
};

// Mixes two numbers into one seed (a test's seed and a variant's index).
uint64_t mix_seed(uint64_t a, uint64_t b);

// What the base text is: programs get the program-specific mutations too.
enum class BaseKind { Model, Program };

enum class MutationKind {
  // numbers
  NumberSpecial,   // 0, -0.0, -1, 1e-308, 5e-324, 1e300, 4294967303, 9007199254740993, 1.5 for integers, ...
  NumberScale,     // the same value x1e6 or x1e-6
  NumberRawToken,  // 1e999, -1e999, NaN, Infinity, 0x10, ... (no longer JSON)
  // types and keys
  TypeChange,    // a node becomes a string, number, array, object, null or bool
  KeyDelete,     // an object loses a key
  KeyUnknown,    // an object gains a key nobody asked for
  KeyDuplicate,  // a key written twice with different values (textually; the last one wins in nlohmann)
  KeyControl,    // a key gets "\n", "\r", "\t", "\u0000", "\u001b[31m" or a forged "\nerror: ..." line
  KeyHuge,       // a key of 100 000 characters
  // arrays
  ArrayDelete,     // one element removed
  ArrayDuplicate,  // one element doubled
  ArrayEmpty,      // []
  ArrayHuge,       // ~10 000 elements (fewer when the elements are big; files stay < 2 MB)
  // strings
  StringHuge,     // 100 000 characters
  StringControl,  // control characters and forged error lines in a string value
  // structure (whole text)
  Truncate,     // the text cut at a random byte
  DeepNesting,  // 100 000 '[' (balanced or not) or deeply nested objects at a node
  EmptyFile,    // nothing at all
  ByteFlip,     // a few random bytes changed
  // gentle: the file most likely stays valid, so the run goes deep (plan, simulate, the contract's rules 4,
  // 5)
  NumberNudge,  // a number x0.5, x0.9, x0.99, x1.01, x1.1 or x2
  // models
  JointCount,  // joints copied or removed to n = 1, 7, 64, 65, 200 (home_deg and poses resized to match)
  // programs
  MotionFlood,        // one motion repeated until there are many (2000)
  WaitHuge,           // a WAIT with a huge, tiny or negative s
  SpeedTiny,          // a speed, acceleration or jerk key of 1e-308 ... 1e-6
  OverrideTiny,       // settings.override_pct / acc_override_pct tiny
  IpoExtreme,         // settings.ipo_cycle_s 5e-324 ... 1e300
  StatusTurnExtreme,  // pose.status / pose.turn extreme integers
  Unreachable,        // a target or via point 1e4 ... 1e7 m away
  // programs, gentle
  MotionReorder,  // two motions swapped, one moved, removed or doubled
  TargetNudge,    // a target, via or start moved by 1 mm ... 0.1 m or 0.01 ... 45 deg
  ApproxEdge,     // a fly-by criterion at its edges (0, tiny, larger than the motion) or removed
  PlannerSwitch,  // planner smooth/ramp or ori var/constant/joint, on the defaults or one motion
  SpeedEdge,      // a speed, acceleration, jerk or override at a plausible or boundary value
};
inline constexpr int kMutationKindCount = static_cast<int>(MutationKind::SpeedEdge) + 1;

const char* mutation_kind_name(MutationKind k);

struct Variant {
  std::string text;
  std::string description;  // "number-special /joints/1/link/mass_kg: 17.4 -> 5e-324; truncate at byte 812"
  std::vector<MutationKind> kinds;
};

// One variant of `base` (valid JSON), fully determined by (seed, base, kind). About a third of the variants
// (more for programs) get only gentle mutations, so that many runs get past the parser.
Variant mutate(uint64_t seed, std::string_view base, BaseKind kind);

// One mutation of a given kind (for tests of the mutator itself and for targeted corpora).
Variant mutate_with(uint64_t seed, std::string_view base, BaseKind kind, MutationKind what);

}  // namespace rds::mutation
