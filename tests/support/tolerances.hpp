#pragma once
// Tolerances that recur across the test folders (issue 19 item 4). Each test
// file keeps its own figures (discretization errors, acceptance bounds) as
// named constants in its anonymous namespace; only the round-off levels that
// several files share live here. docs/verification.md lists the checks.
namespace fiberdem::test {

// Relative round-off of an O(1) ratio of two evaluations of the same closed
// form (tens to a few hundred flops, each ~1e-16): 1e-12 leaves ~100x for
// cancellation and catches any change of formula.
inline constexpr double kRelRoundOff = 1e-12;

// Absolute round-off of an O(1) quantity computed in a handful of flops (a
// few ulps of 1, 2.2e-16 each).
inline constexpr double kAbsRoundOff = 1e-15;

}  // namespace fiberdem::test
