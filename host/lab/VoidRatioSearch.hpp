/// \file VoidRatioSearch.hpp
/// \brief The friction search of a consolidation to a target void ratio
///        (ConsolidateStage::target_void_ratio, docs/lab.md "Target void ratio"): a
///        bracketing secant (regula falsi, Illinois variant) on the inter-particle friction
///        of the consolidation, fed with the void ratio each trial consolidation reached.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "host/lab/LabStages.hpp"

namespace grainlab {
namespace lab {

/// \brief One trial consolidation: its friction, the void ratio after it, whether it
///        met its equilibrium criteria, and the engine steps it took.
struct VoidRatioTrial {
  double friction = 0;
  double void_ratio = 0;
  bool equilibrium = false;
  int64_t steps = 0;
};

/// \brief Proposes the frictions to try. The first two trials are the ends of the
///        bracket; when the target lies between their void ratios, each further trial is
///        the secant root of the current bracket, with the Illinois halving of the end
///        kept twice in a row (superlinear, and never slower than bisection for long).
///        Done when a trial is within the tolerance, the target lies outside the
///        bracket's void ratios (the closest end is the best trial), or max_trials ran.
class VoidRatioSearch {
 public:
  /// \brief Search on [friction_lo, friction_hi] for `target` within `tolerance`.
  VoidRatioSearch(double target, double tolerance, double friction_lo, double friction_hi, int max_trials);
  /// \brief Whether no further trial is wanted.
  bool done() const { return done_; }
  /// \brief Friction of the next trial (only while !done()).
  double next() const;
  /// \brief Record the outcome of the trial at next().
  void add(const VoidRatioTrial& trial);
  /// \brief The trial closest to the target (equilibrium met preferred at equal distance).
  const VoidRatioTrial& best() const;
  /// \brief Whether the best trial is within the tolerance.
  bool reached() const;
  /// \brief Trials in the order run.
  const std::vector<VoidRatioTrial>& trials() const { return trials_; }
  /// \brief "mu=0 -> e=0.61, mu=1 -> e=0.74, ..." and, when the target is outside the
  ///        bracket, which end limits it.
  std::string describe() const;

 private:
  double target_, tol_, lo_, hi_;
  int max_;
  std::vector<VoidRatioTrial> trials_;
  bool done_ = false;
  // Bracket (friction, void ratio - target) with opposite signs, and the Illinois side memory.
  double a_ = 0, fa_ = 0, b_ = 0, fb_ = 0;
  int side_ = 0;
  std::string note_;
};

/// \brief One trial consolidation of a search, run by the boundary's code (wall box:
///        LabSession, periodic cell: PeriodicRunConsolidate.hpp): consolidate at
///        consolidation friction `friction`, restore the material's friction, hold to
///        equilibrium again, and return the outcome. `index` counts the trials from 0; trial
///        0 runs on the stage's start state as it is, every later one must first go back
///        to that start state exactly.
using VoidRatioTrialRunner = std::function<VoidRatioTrial(double friction, int index)>;

/// \brief The friction search of a consolidation stage with `stage.target_void_ratio` > 0
///        (the loop shared by wall-bounded and periodic runs): the bracket
///        `stage.friction_range` (an upper end < 0: `material_mu`; an empty bracket is
///        refused naming the stage `name`), trials by `run` until the search is done.
///        Returns the finished search (best(), reached(), describe()).
VoidRatioSearch search_consolidation_friction(const ConsolidateStage& stage, double material_mu,
                                              const std::string& name, const VoidRatioTrialRunner& run);

/// \brief Whether void ratio `e` is within the stage's void_ratio_tolerance of its target.
bool void_ratio_reached(const ConsolidateStage& stage, double e);

/// \brief The void ratio part of a stage summary, the same for both boundaries:
///        "void ratio E (requested T +- tol: reached | NOT reached) with consolidation
///        friction MU, then friction M restored; search (N trials, S steps): <describe()>".
///        `e`: the void ratio of the stage's final state.
std::string void_ratio_search_summary(const ConsolidateStage& stage, const VoidRatioSearch& search, double e,
                                      double material_mu);

}  // namespace lab
}  // namespace grainlab
