/// \file Plot2D.hpp
/// \brief Minimal line plots rendered to an RGB image (PNG via host/io/Png.hpp):
///        axes with ticks and labels (linear or logarithmic), several series with a
///        legend, a built-in 5x7 pixel font. For convergence histories and load curves.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "host/io/Png.hpp"

namespace grainlab {
namespace viz {

/// \brief One curve: points (x[i], y[i]); non-finite points (and non-positive ones on a
///        log axis) break the line.
struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  std::array<uint8_t, 3> color{31, 119, 180};
  bool markers = false;  ///< draw a small square at every point
};

/// \brief Figure options.
struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  bool log_y = false;
  int width = 800;
  int height = 560;
};

/// \brief Render the series; throws if no series has a plottable point.
io::RgbImage plot_lines(const std::vector<PlotSeries>& series, const PlotOptions& options);

/// \brief Render and write a PNG (atomically).
void write_line_plot(const std::string& path, const std::vector<PlotSeries>& series,
                     const PlotOptions& options);

/// \brief A distinct colour for series i (tab10 palette).
std::array<uint8_t, 3> plot_color(int i);

}  // namespace viz
}  // namespace grainlab
