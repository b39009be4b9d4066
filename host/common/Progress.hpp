/// \file Progress.hpp
/// \brief Progress line for long runs: step, simulated time, rate, ETA. On a terminal
///        the line is redrawn in place; otherwise a plain line is printed every few seconds.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace grainlab {

/// \brief Reports progress of a loop of `total` steps (0 = unknown) to stderr.
class Progress {
 public:
  /// \param label what runs ("pluviation", "grains generate"); \param total steps (0 = unknown)
  Progress(std::string label, int64_t total, double min_interval_s = 0.5);
  /// \brief What a step is called in the line ("steps", "specimen-steps").
  void set_unit(std::string unit) { unit_ = std::move(unit); }
  /// \brief `done` steps were complete before this process started (a resumed run): the
  ///        rate and the ETA count only the steps done since.
  void set_done_before(int64_t done) { done_before_ = done; }
  /// \brief Report that `done` steps are complete at simulated time `sim_time` (< 0: none);
  ///        `extra` is appended (e.g. "q/p=0.71"). Cheap when called every step.
  void update(int64_t done, double sim_time = -1.0, const std::string& extra = "");
  /// \brief Final line with the total wall time.
  void finish(const std::string& extra = "");
  /// \brief Wall seconds since construction.
  double elapsed() const;

 private:
  void print(int64_t done, double sim_time, const std::string& extra, bool final_line);
  std::string label_;
  int64_t total_;
  int64_t done_before_ = 0;
  std::string unit_ = "steps";
  double min_interval_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

/// \brief "1h02m", "3m05s", "12.3s".
std::string format_duration(double seconds);

}  // namespace grainlab
