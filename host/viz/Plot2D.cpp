#include "host/viz/Plot2D.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "host/common/Error.hpp"

namespace grainlab {
namespace viz {
namespace {

// 5x7 glyphs, 7 rows of 5 columns ('#' = ink). Lower case renders as upper case.
const std::map<char, const char*>& font() {
  static const std::map<char, const char*> f = {
      {'0', ".###.#...##..###.#.###..##...#.###."}, {'1', "..#...##....#....#....#....#...###."},
      {'2', ".###.#...#....#...#...#...#...#####"}, {'3', "#####...#...#.....#.....##...#.###."},
      {'4', "...#...##..#.#.#..#.#####...#....#."}, {'5', "######....####.....#....##...#.###."},
      {'6', "..##..#...#....####.#...##...#.###."}, {'7', "#####....#...#...#...#....#....#..."},
      {'8', ".###.#...##...#.###.#...##...#.###."}, {'9', ".###.#...##...#.####....#...#..##.."},
      {'A', ".###.#...##...#######...##...##...#"}, {'B', "####.#...##...#####.#...##...#####."},
      {'C', ".###.#...##....#....#....#...#.###."}, {'D', "###..#..#.#...##...##...##..#.###.."},
      {'E', "######....#....####.#....#....#####"}, {'F', "######....#....####.#....#....#...."},
      {'G', ".###.#...##....#.####...##...#.####"}, {'H', "#...##...##...#######...##...##...#"},
      {'I', ".###...#....#....#....#....#...###."}, {'J', "..###...#....#....#....#.#..#..##.."},
      {'K', "#...##..#.#.#..##...#.#..#..#.#...#"}, {'L', "#....#....#....#....#....#....#####"},
      {'M', "#...###.###.#.##.#.##...##...##...#"}, {'N', "#...##...###..##.#.##..###...##...#"},
      {'O', ".###.#...##...##...##...##...#.###."}, {'P', "####.#...##...#####.#....#....#...."},
      {'Q', ".###.#...##...##...##.#.##..#..##.#"}, {'R', "####.#...##...#####.#.#..#..#.#...#"},
      {'S', ".#####....#.....###.....#....#####."}, {'T', "#####..#....#....#....#....#....#.."},
      {'U', "#...##...##...##...##...##...#.###."}, {'V', "#...##...##...##...##...#.#.#...#.."},
      {'W', "#...##...##...##.#.##.#.##.#.#.#.#."}, {'X', "#...##...#.#.#...#...#.#.#...##...#"},
      {'Y', "#...##...#.#.#...#....#....#....#.."}, {'Z', "#####....#...#...#...#...#....#####"},
      {' ', "..................................."}, {'.', "..........................##...##.."},
      {',', ".....................##....#...#..."}, {'-', "...............#####..............."},
      {'+', ".......#....#..#####..#....#......."}, {'(', "...#...#...#....#....#.....#.....#."},
      {')', ".#.....#.....#....#....#...#...#..."}, {'/', ".........#...#...#...#...#........."},
      {':', "......##...##........##...##......."}, {'=', "..........#####.....#####.........."},
      {'_', "..............................#####"}, {'*', ".......#..#.#.#.###.#.#.#..#......."},
      {'[', ".###..#....#....#....#....#....###."}, {']', ".###....#....#....#....#....#..###."},
      {'|', "..#....#....#....#....#....#....#.."}, {'%', "##...##..#...#...#...#...#..##...##"},
      {'^', "..#...#.#.#...#...................."}, {'\'', "..#....#...#......................."},
      {'<', "...#...#...#...#.....#.....#.....#."}, {'>', ".#.....#.....#.....#...#...#...#..."},
  };
  return f;
}

void put(io::RgbImage& img, int x, int y, const std::array<uint8_t, 3>& c) { img.set(x, y, c[0], c[1], c[2]); }

void draw_text(io::RgbImage& img, int x, int y, const std::string& s, int scale,
               const std::array<uint8_t, 3>& c) {
  for (char ch : s) {
    char u = (ch >= 'a' && ch <= 'z') ? static_cast<char>(ch - 'a' + 'A') : ch;
    auto it = font().find(u);
    const char* g = it != font().end() ? it->second : nullptr;
    for (int r = 0; r < 7; ++r)
      for (int col = 0; col < 5; ++col) {
        const bool ink = g ? g[r * 5 + col] == '#' : (r == 0 || r == 6 || col == 0 || col == 4);
        if (!ink) continue;
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) put(img, x + col * scale + dx, y + r * scale + dy, c);
      }
    x += 6 * scale;
  }
}

int text_width(const std::string& s, int scale) { return static_cast<int>(s.size()) * 6 * scale; }

void draw_line(io::RgbImage& img, int x0, int y0, int x1, int y1, const std::array<uint8_t, 3>& c, int thick) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (int guard = 0; guard < 100000; ++guard) {
    for (int a = 0; a < thick; ++a)
      for (int b = 0; b < thick; ++b) put(img, x0 + a - thick / 2, y0 + b - thick / 2, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

std::string tick_label(double v) {
  char buf[32];
  if (v == 0) return "0";
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// Tick values in axis coordinates (log10 of the value on log axes).
std::vector<double> ticks(double lo, double hi, bool log) {
  std::vector<double> t;
  if (log) {
    const int a = static_cast<int>(std::ceil(lo - 1e-9)), b = static_cast<int>(std::floor(hi + 1e-9));
    if (b - a >= 1) {
      const int stride = std::max(1, (b - a) / 6 + 1);
      for (int k = a; k <= b; k += stride) t.push_back(k);
      return t;
    }
    for (int k = a - 1; k <= b + 1; ++k)
      for (double m : {1.0, 2.0, 5.0}) {
        const double v = k + std::log10(m);
        if (v >= lo - 1e-9 && v <= hi + 1e-9) t.push_back(v);
      }
    return t;
  }
  const double raw = (hi - lo) / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

}  // namespace

std::array<uint8_t, 3> plot_color(int i) {
  static const std::array<uint8_t, 3> tab10[10] = {
      {31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
      {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
  return tab10[((i % 10) + 10) % 10];
}

io::RgbImage plot_lines(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  require(o.width >= 200 && o.height >= 150, "plot: image must be at least 200 x 150 pixels");
  auto tx = [&](double v) { return o.log_x ? (v > 0 ? std::log10(v) : NAN) : v; };
  auto ty = [&](double v) { return o.log_y ? (v > 0 ? std::log10(v) : NAN) : v; };
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : series) {
    require(s.x.size() == s.y.size(), "plot: series '", s.label, "' has ", s.x.size(), " x and ", s.y.size(),
            " y values");
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double a = tx(s.x[i]), b = ty(s.y[i]);
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      x0 = std::min(x0, a);
      x1 = std::max(x1, a);
      y0 = std::min(y0, b);
      y1 = std::max(y1, b);
    }
  }
  require(std::isfinite(x0) && std::isfinite(y0), "plot '", o.title, "': no plottable point");
  auto widen = [](double& a, double& b, bool log) {
    if (b - a <= 1e-300 * std::max(1.0, std::abs(a))) {
      const double d = log ? 0.5 : (a == 0 ? 1.0 : 0.1 * std::abs(a));
      a -= d;
      b += d;
    } else if (!log) {
      const double d = 0.05 * (b - a);
      a -= d;
      b += d;
    }
  };
  widen(x0, x1, o.log_x);
  widen(y0, y1, o.log_y);
  const std::array<uint8_t, 3> black{0, 0, 0}, grid{225, 225, 225};
  io::RgbImage img(o.width, o.height);
  const int L = 80, R = o.width - 20, T = 44, B = o.height - 50;
  auto px = [&](double a) { return L + static_cast<int>(std::lround((a - x0) / (x1 - x0) * (R - L))); };
  auto py = [&](double b) { return B - static_cast<int>(std::lround((b - y0) / (y1 - y0) * (B - T))); };
  for (double t : ticks(x0, x1, o.log_x)) {
    const int X = px(t);
    draw_line(img, X, T, X, B, grid, 1);
    draw_line(img, X, B, X, B + 5, black, 1);
    const std::string s = o.log_x ? tick_label(std::pow(10.0, t)) : tick_label(t);
    draw_text(img, X - text_width(s, 1) / 2, B + 9, s, 1, black);
  }
  for (double t : ticks(y0, y1, o.log_y)) {
    const int Y = py(t);
    draw_line(img, L, Y, R, Y, grid, 1);
    draw_line(img, L - 5, Y, L, Y, black, 1);
    const std::string s = o.log_y ? tick_label(std::pow(10.0, t)) : tick_label(t);
    draw_text(img, L - 8 - text_width(s, 1), Y - 3, s, 1, black);
  }
  draw_line(img, L, T, R, T, black, 1);
  draw_line(img, L, B, R, B, black, 1);
  draw_line(img, L, T, L, B, black, 1);
  draw_line(img, R, T, R, B, black, 1);
  for (const auto& s : series) {
    bool have = false;
    int lx = 0, ly = 0;
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double a = tx(s.x[i]), b = ty(s.y[i]);
      if (!std::isfinite(a) || !std::isfinite(b)) {
        have = false;
        continue;
      }
      const int X = px(a), Y = py(b);
      if (have) draw_line(img, lx, ly, X, Y, s.color, 2);
      if (s.markers)
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) put(img, X + dx, Y + dy, s.color);
      have = true;
      lx = X;
      ly = Y;
    }
  }
  draw_text(img, (o.width - text_width(o.title, 2)) / 2, 10, o.title, 2, black);
  draw_text(img, (L + R - text_width(o.x_label, 1)) / 2, B + 26, o.x_label, 1, black);
  draw_text(img, 8, T - 14, o.y_label, 1, black);
  int ly = T + 8;
  for (const auto& s : series) {
    if (s.label.empty()) continue;
    const int w = text_width(s.label, 1);
    draw_line(img, R - w - 36, ly + 3, R - w - 16, ly + 3, s.color, 2);
    draw_text(img, R - w - 10, ly, s.label, 1, black);
    ly += 12;
  }
  return img;
}

void write_line_plot(const std::string& path, const std::vector<PlotSeries>& series,
                     const PlotOptions& options) {
  io::write_png(path, plot_lines(series, options));
}

}  // namespace viz
}  // namespace grainlab
