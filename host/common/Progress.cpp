#include "host/common/Progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace grainlab {

std::string format_duration(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
  return buf;
}

Progress::Progress(std::string label, int64_t total, double min_interval_s)
    : label_(std::move(label)),
      total_(total),
      min_interval_(min_interval_s),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  if (!tty_) min_interval_ = std::max(min_interval_, 5.0);
}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(int64_t done, double sim_time, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < min_interval_) return;
  last_ = now;
  print(done, sim_time, extra, false);
}

void Progress::finish(const std::string& extra) { print(total_ > 0 ? total_ : -1, -1.0, extra, true); }

void Progress::print(int64_t done, double sim_time, const std::string& extra, bool final_line) {
  const double t = elapsed();
  std::string line = "[" + label_ + "] ";
  char buf[160];
  if (final_line) {
    std::snprintf(buf, sizeof buf, "done in %s", format_duration(t).c_str());
    line += buf;
  } else {
    const double rate = t > 0 ? std::max<int64_t>(0, done - done_before_) / t : 0.0;
    if (total_ > 0) {
      const double eta = rate > 0 ? (total_ - done) / rate : -1.0;
      std::snprintf(buf, sizeof buf, "%s %lld/%lld (%.1f%%)  %.3g %s/s  ETA %s", unit_ == "steps" ? "step" : unit_.c_str(),
                    static_cast<long long>(done), static_cast<long long>(total_), 100.0 * done / total_, rate,
                    unit_.c_str(), format_duration(eta).c_str());
    } else {
      std::snprintf(buf, sizeof buf, "%s %lld  %.3g %s/s", unit_ == "steps" ? "step" : unit_.c_str(),
                    static_cast<long long>(done), rate, unit_.c_str());
    }
    line += buf;
    if (sim_time >= 0) {
      std::snprintf(buf, sizeof buf, "  t=%.4g s", sim_time);
      line += buf;
    }
  }
  if (!extra.empty()) line += "  " + extra;
  if (tty_)
    std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final_line ? "\n" : "");
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

}  // namespace grainlab
