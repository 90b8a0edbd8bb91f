#pragma once
/// @file svg_plot.hpp
/// A small dependency-free SVG plotting library for the run reports: a Figure is a grid of line-plot panels (time
/// series, x-y paths) with grid, 1-2-5 ticks, legend, markers, vertical event lines and filled rectangles
/// (tables, footprints). Host-side only (std::vector/std::string).
#include <string>
#include <vector>

namespace wbl::plot {

/// Colour-blind-safe palette (Okabe-Ito) plus neutral grey.
namespace color {
inline constexpr const char* kBlue = "#0072B2";
inline constexpr const char* kOrange = "#E69F00";
inline constexpr const char* kGreen = "#009E73";
inline constexpr const char* kVermillion = "#D55E00";
inline constexpr const char* kPurple = "#CC79A7";
inline constexpr const char* kSky = "#56B4E9";
inline constexpr const char* kYellow = "#F0E442";
inline constexpr const char* kBlack = "#000000";
inline constexpr const char* kGrey = "#888888";
}  // namespace color

struct Series {
  std::string label;          ///< legend text ("" = not in the legend)
  std::vector<double> x, y;   ///< same length; NaN breaks the line
  std::string color = color::kBlue;
  double width = 1.6;         ///< [px]
  bool dashed = false;
};

struct Marker {
  double x = 0.0, y = 0.0;
  std::string color = color::kVermillion;
  std::string label;          ///< legend text ("" = none); the same label is listed once
  char shape = 'o';           ///< 'o' circle, 's' square, 'x' cross, '^' triangle
  double size = 5.0;          ///< [px] radius
  bool filled = false;
};

struct VLine {
  double x = 0.0;
  std::string color = color::kGrey;
  std::string text;           ///< short annotation at the top
};

struct Rect {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  std::string fill = "#dddddd";
  std::string stroke = "#999999";
  std::string label;          ///< written inside
};

/// A (possibly rotated) polygon, e.g. the base footprint drawn at a few instants.
struct Polygon {
  std::vector<double> x, y;
  std::string stroke = color::kGrey;
  std::string fill = "none";
  double opacity = 1.0;
};

struct Axes {
  std::string title;
  std::string xlabel, ylabel;
  std::vector<Series> series;
  std::vector<Marker> markers;
  std::vector<VLine> vlines;
  std::vector<Rect> rects;
  std::vector<Polygon> polygons;
  bool equal_aspect = false;  ///< same scale on both axes (top-down views)
  bool fixed_limits = false;  ///< use the limits below instead of the data range
  double xmin = 0.0, xmax = 1.0, ymin = 0.0, ymax = 1.0;
  std::string legend_pos = "best";  ///< "best", "tl", "tr", "bl", "br", "none"
};

struct Figure {
  std::string title;
  std::string subtitle;
  int columns = 3;
  double panel_width = 440.0;   ///< [px]
  double panel_height = 270.0;  ///< [px]
  std::vector<Axes> panels;
  int max_points_per_series = 2000;  ///< longer series are decimated (shape-preserving min/max buckets)
};

/// Renders the figure as a standalone SVG 1.1 document.
[[nodiscard]] std::string render_svg(const Figure& fig);
/// Renders and writes; returns false (and sets *error) on I/O failure.
[[nodiscard]] bool write_svg(const Figure& fig, const std::string& path, std::string* error = nullptr);

/// "Nice" tick positions (1-2-5 steps) covering [lo, hi] with about `target` ticks.
/// The series as render_svg draws it: at most `max_points` points (first/last and each bucket's min and max in
/// time order, so a line keeps its envelope); shorter series unchanged. Decimating a decimated series again with
/// the same bound changes nothing, so a caller may thin a long series before building the figure.
void decimate(const std::vector<double>& x, const std::vector<double>& y, int max_points, std::vector<double>& out_x,
              std::vector<double>& out_y);

[[nodiscard]] std::vector<double> nice_ticks(double lo, double hi, int target = 6);
/// XML-escapes text for element content and attributes.
[[nodiscard]] std::string xml_escape(const std::string& s);

}  // namespace wbl::plot
