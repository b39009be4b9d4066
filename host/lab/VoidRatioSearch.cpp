/// \file VoidRatioSearch.cpp
/// \brief Friction search of a consolidation to a target void ratio (see VoidRatioSearch.hpp).
#include "host/lab/VoidRatioSearch.hpp"

#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace lab {

VoidRatioSearch::VoidRatioSearch(double target, double tolerance, double friction_lo, double friction_hi,
                                 int max_trials)
    : target_(target), tol_(tolerance), lo_(friction_lo), hi_(friction_hi), max_(max_trials) {
  require(target > 0 && tolerance > 0, "VoidRatioSearch: target and tolerance must be > 0");
  require(friction_lo >= 0 && friction_hi > friction_lo, "VoidRatioSearch: friction bracket [", friction_lo,
          ", ", friction_hi, "] must satisfy 0 <= lo < hi");
  require(max_trials >= 2, "VoidRatioSearch: max_trials must be >= 2, got ", max_trials);
}

double VoidRatioSearch::next() const {
  require(!done_, "VoidRatioSearch::next: the search is done");
  if (trials_.empty()) return lo_;
  if (trials_.size() == 1) return hi_;
  return a_ - fa_ * (b_ - a_) / (fb_ - fa_);  // secant root of the bracket (fa, fb of opposite signs)
}

void VoidRatioSearch::add(const VoidRatioTrial& t) {
  require(!done_, "VoidRatioSearch::add: the search is done");
  trials_.push_back(t);
  const double f = t.void_ratio - target_;
  if (std::fabs(f) <= tol_ || static_cast<int>(trials_.size()) >= max_) {
    done_ = true;
    return;
  }
  if (trials_.size() == 1) {
    a_ = t.friction;
    fa_ = f;
    return;
  }
  if (trials_.size() == 2) {
    b_ = t.friction;
    fb_ = f;
    if (fa_ * fb_ > 0) {  // both ends on one side: the target is out of reach of the bracket
      note_ = cat("target ", target_, " outside the void ratios ", trials_[0].void_ratio, " .. ",
                  trials_[1].void_ratio, " of the friction bracket [", lo_, ", ", hi_, "]");
      done_ = true;
    }
    return;
  }
  // Replace the bracket end on the trial's side; Illinois: halve the other end's residual
  // when the same end is replaced twice in a row.
  if (f * fa_ > 0) {
    a_ = t.friction;
    fa_ = f;
    if (side_ == -1) fb_ *= 0.5;
    side_ = -1;
  } else {
    b_ = t.friction;
    fb_ = f;
    if (side_ == 1) fa_ *= 0.5;
    side_ = 1;
  }
}

const VoidRatioTrial& VoidRatioSearch::best() const {
  require(!trials_.empty(), "VoidRatioSearch::best: no trial yet");
  size_t k = 0;
  for (size_t i = 1; i < trials_.size(); ++i) {
    const double di = std::fabs(trials_[i].void_ratio - target_),
                 dk = std::fabs(trials_[k].void_ratio - target_);
    if (di < dk || (di == dk && trials_[i].equilibrium && !trials_[k].equilibrium)) k = i;
  }
  return trials_[k];
}

bool VoidRatioSearch::reached() const {
  return !trials_.empty() && std::fabs(best().void_ratio - target_) <= tol_;
}

std::string VoidRatioSearch::describe() const {
  std::string s;
  for (const VoidRatioTrial& t : trials_)
    s += cat(s.empty() ? "" : ", ", "mu=", t.friction, " -> e=", t.void_ratio,
             t.equilibrium ? "" : " (no equilibrium)");
  if (!note_.empty()) s += "; " + note_;
  return s;
}

VoidRatioSearch search_consolidation_friction(const ConsolidateStage& s, double material_mu,
                                              const std::string& name, const VoidRatioTrialRunner& run) {
  const double hi = s.friction_range[1] < 0 ? material_mu : s.friction_range[1];
  require(hi > s.friction_range[0], "lab stage '", name, "' (consolidate): friction_range = [",
          s.friction_range[0], ", ", s.friction_range[1], "] gives the empty bracket [", s.friction_range[0],
          ", ", hi, "] (the material's mu is ", material_mu, "); give friction_range[1] > friction_range[0]");
  VoidRatioSearch search(s.target_void_ratio, s.void_ratio_tolerance, s.friction_range[0], hi, s.max_trials);
  while (!search.done()) {
    const double mu = search.next();
    search.add(run(mu, static_cast<int>(search.trials().size())));
  }
  return search;
}

bool void_ratio_reached(const ConsolidateStage& s, double e) {
  return std::fabs(e - s.target_void_ratio) <= s.void_ratio_tolerance;
}

std::string void_ratio_search_summary(const ConsolidateStage& s, const VoidRatioSearch& search, double e,
                                      double material_mu) {
  int64_t steps = 0;
  for (const VoidRatioTrial& t : search.trials()) steps += t.steps;
  return cat("void ratio ", e, " (requested ", s.target_void_ratio, " +- ", s.void_ratio_tolerance, ": ",
             void_ratio_reached(s, e) ? "reached" : "NOT reached", ") with consolidation friction ",
             search.best().friction, ", then friction ", material_mu, " restored; search (",
             search.trials().size(), " trials, ", steps, " steps): ", search.describe());
}

}  // namespace lab
}  // namespace grainlab
