#include "wbl/plot/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

namespace wbl::plot {
namespace {

/// Pixel coordinate with one decimal (what printf("%.1f") gives, without its cost: plots have ~10^5 numbers).
std::string num(double v) {
  if (!std::isfinite(v) || std::abs(v) > 1e12) return "0";
  long long t = std::llround(v * 10.0);
  char b[32];
  int n = 0;
  const bool neg = t < 0;
  if (neg) t = -t;
  b[n++] = char('0' + t % 10);
  b[n++] = '.';
  t /= 10;
  do {
    b[n++] = char('0' + t % 10);
    t /= 10;
  } while (t > 0);
  if (neg) b[n++] = '-';
  return std::string(std::make_reverse_iterator(b + n), std::make_reverse_iterator(b));
}

std::string tick_label(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0.0;
  int dec = 0;
  if (step < 1.0) dec = std::min(6, int(std::ceil(-std::log10(step) - 1e-9)));
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", dec, v);
  return b;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  bool valid() const { return lo <= hi; }
};


void draw_marker(std::ostringstream& o, double px, double py, const Marker& m) {
  const std::string fill = m.filled ? m.color : "white";
  const double r = m.size;
  switch (m.shape) {
    case 's':
      o << "<rect x=\"" << num(px - r) << "\" y=\"" << num(py - r) << "\" width=\"" << num(2 * r) << "\" height=\""
        << num(2 * r) << "\" fill=\"" << fill << "\" stroke=\"" << m.color << "\" stroke-width=\"2\"/>\n";
      break;
    case 'x':
      o << "<path d=\"M" << num(px - r) << "," << num(py - r) << "L" << num(px + r) << "," << num(py + r) << "M"
        << num(px - r) << "," << num(py + r) << "L" << num(px + r) << "," << num(py - r) << "\" stroke=\"" << m.color
        << "\" stroke-width=\"2.2\"/>\n";
      break;
    case '^':
      o << "<path d=\"M" << num(px) << "," << num(py - r) << "L" << num(px + r) << "," << num(py + r) << "L"
        << num(px - r) << "," << num(py + r) << "Z\" fill=\"" << fill << "\" stroke=\"" << m.color
        << "\" stroke-width=\"2\"/>\n";
      break;
    default:
      o << "<circle cx=\"" << num(px) << "\" cy=\"" << num(py) << "\" r=\"" << num(r) << "\" fill=\"" << fill
        << "\" fill-opacity=\"" << (m.filled ? "1" : "0.6") << "\" stroke=\"" << m.color
        << "\" stroke-width=\"2.2\"/>\n";
  }
}

void render_axes(std::ostringstream& o, const Axes& ax, double ox, double oy, double w, double h, int max_pts,
                 int cid) {
  const double ml = 62, mr = 14, mt = 26, mb = 42;
  const double pw = w - ml - mr, ph = h - mt - mb;
  Range rx, ry;
  if (ax.fixed_limits) {
    rx.lo = ax.xmin, rx.hi = ax.xmax, ry.lo = ax.ymin, ry.hi = ax.ymax;
  } else {
    for (const auto& s : ax.series) {
      for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
        if (std::isfinite(s.y[i])) {
          rx.add(s.x[i]);
          ry.add(s.y[i]);
        }
      }
    }
    for (const auto& m : ax.markers) rx.add(m.x), ry.add(m.y);
    for (const auto& r : ax.rects) rx.add(r.x0), rx.add(r.x1), ry.add(r.y0), ry.add(r.y1);
    for (const auto& p : ax.polygons) {
      for (double v : p.x) rx.add(v);
      for (double v : p.y) ry.add(v);
    }
    if (!rx.valid()) rx.lo = 0, rx.hi = 1;
    if (!ry.valid()) ry.lo = 0, ry.hi = 1;
    const double yspan = ry.hi - ry.lo;
    const double pad = yspan > 0 ? 0.06 * yspan : std::max(0.05, 0.05 * std::abs(ry.lo));
    ry.lo -= pad;
    ry.hi += pad;
    if (rx.hi - rx.lo <= 0) rx.lo -= 0.5, rx.hi += 0.5;
    if (ax.equal_aspect) {
      const double xpad = 0.04 * (rx.hi - rx.lo);
      rx.lo -= xpad, rx.hi += xpad;
      const double sx = (rx.hi - rx.lo) / pw, sy = (ry.hi - ry.lo) / ph;
      if (sx > sy) {
        const double c = 0.5 * (ry.lo + ry.hi), half = 0.5 * sx * ph;
        ry.lo = c - half, ry.hi = c + half;
      } else {
        const double c = 0.5 * (rx.lo + rx.hi), half = 0.5 * sy * pw;
        rx.lo = c - half, rx.hi = c + half;
      }
    }
  }
  auto X = [&](double v) { return ox + ml + (v - rx.lo) / (rx.hi - rx.lo) * pw; };
  auto Y = [&](double v) { return oy + mt + (ry.hi - v) / (ry.hi - ry.lo) * ph; };

  o << "<g>\n";
  o << "<rect x=\"" << num(ox + ml) << "\" y=\"" << num(oy + mt) << "\" width=\"" << num(pw) << "\" height=\""
    << num(ph) << "\" fill=\"white\" stroke=\"#444\" stroke-width=\"1\"/>\n";
  // Grid and ticks.
  const auto xt = nice_ticks(rx.lo, rx.hi, 7), yt = nice_ticks(ry.lo, ry.hi, 5);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double t : xt) {
    if (t < rx.lo - 1e-12 || t > rx.hi + 1e-12) continue;
    o << "<line x1=\"" << num(X(t)) << "\" y1=\"" << num(oy + mt) << "\" x2=\"" << num(X(t)) << "\" y2=\""
      << num(oy + mt + ph) << "\" stroke=\"#e4e4e4\" stroke-width=\"1\"/>\n";
    o << "<text x=\"" << num(X(t)) << "\" y=\"" << num(oy + mt + ph + 15) << "\" font-size=\"11\" "
      << "text-anchor=\"middle\" fill=\"#333\">" << tick_label(t, xstep) << "</text>\n";
  }
  for (double t : yt) {
    if (t < ry.lo - 1e-12 || t > ry.hi + 1e-12) continue;
    o << "<line x1=\"" << num(ox + ml) << "\" y1=\"" << num(Y(t)) << "\" x2=\"" << num(ox + ml + pw) << "\" y2=\""
      << num(Y(t)) << "\" stroke=\"#e4e4e4\" stroke-width=\"1\"/>\n";
    o << "<text x=\"" << num(ox + ml - 6) << "\" y=\"" << num(Y(t) + 4) << "\" font-size=\"11\" "
      << "text-anchor=\"end\" fill=\"#333\">" << tick_label(t, ystep) << "</text>\n";
  }
  // Clip the data to the plot area.
  o << "<clipPath id=\"c" << cid << "\"><rect x=\"" << num(ox + ml) << "\" y=\"" << num(oy + mt) << "\" width=\""
    << num(pw) << "\" height=\"" << num(ph) << "\"/></clipPath>\n<g clip-path=\"url(#c" << cid << ")\">\n";
  for (const auto& r : ax.rects) {
    const double x0 = X(std::min(r.x0, r.x1)), x1 = X(std::max(r.x0, r.x1));
    const double y0 = Y(std::max(r.y0, r.y1)), y1 = Y(std::min(r.y0, r.y1));
    o << "<rect x=\"" << num(x0) << "\" y=\"" << num(y0) << "\" width=\"" << num(x1 - x0) << "\" height=\""
      << num(y1 - y0) << "\" fill=\"" << r.fill << "\" stroke=\"" << r.stroke << "\"/>\n";
    if (!r.label.empty()) {
      o << "<text x=\"" << num(0.5 * (x0 + x1)) << "\" y=\"" << num(y0 + 14) << "\" font-size=\"11\" "
        << "text-anchor=\"middle\" fill=\"#555\">" << xml_escape(r.label) << "</text>\n";
    }
  }
  for (const auto& p : ax.polygons) {
    o << "<path d=\"";
    for (size_t i = 0; i < std::min(p.x.size(), p.y.size()); ++i) o << (i ? "L" : "M") << num(X(p.x[i])) << "," << num(Y(p.y[i]));
    o << "Z\" fill=\"" << p.fill << "\" stroke=\"" << p.stroke << "\" stroke-width=\"1\" opacity=\"" << p.opacity
      << "\"/>\n";
  }
  for (const auto& v : ax.vlines) {
    o << "<line x1=\"" << num(X(v.x)) << "\" y1=\"" << num(oy + mt) << "\" x2=\"" << num(X(v.x)) << "\" y2=\""
      << num(oy + mt + ph) << "\" stroke=\"" << v.color << "\" stroke-width=\"1.2\" stroke-dasharray=\"2,3\"/>\n";
  }
  std::vector<double> dx, dy;
  for (const auto& s : ax.series) {
    decimate(s.x, s.y, max_pts, dx, dy);
    std::ostringstream d;
    bool pen = false;
    for (size_t i = 0; i < dx.size(); ++i) {
      if (!std::isfinite(dy[i]) || !std::isfinite(dx[i])) {
        pen = false;
        continue;
      }
      d << (pen ? "L" : "M") << num(X(dx[i])) << "," << num(Y(dy[i]));
      pen = true;
    }
    o << "<path d=\"" << d.str() << "\" fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"" << s.width
      << "\" stroke-linejoin=\"round\"" << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n";
  }
  for (const auto& m : ax.markers) draw_marker(o, X(m.x), Y(m.y), m);
  o << "</g>\n";
  for (const auto& v : ax.vlines) {
    if (!v.text.empty() && v.x >= rx.lo && v.x <= rx.hi) {
      o << "<text x=\"" << num(X(v.x) + 3) << "\" y=\"" << num(oy + mt + 11) << "\" font-size=\"10\" fill=\""
        << v.color << "\">" << xml_escape(v.text) << "</text>\n";
    }
  }
  // Titles and labels.
  o << "<text x=\"" << num(ox + ml + pw / 2) << "\" y=\"" << num(oy + 17) << "\" font-size=\"13\" "
    << "font-weight=\"bold\" text-anchor=\"middle\" fill=\"#222\">" << xml_escape(ax.title) << "</text>\n";
  o << "<text x=\"" << num(ox + ml + pw / 2) << "\" y=\"" << num(oy + h - 8) << "\" font-size=\"12\" "
    << "text-anchor=\"middle\" fill=\"#222\">" << xml_escape(ax.xlabel) << "</text>\n";
  o << "<text transform=\"translate(" << num(ox + 14) << "," << num(oy + mt + ph / 2) << ") rotate(-90)\" "
    << "font-size=\"12\" text-anchor=\"middle\" fill=\"#222\">" << xml_escape(ax.ylabel) << "</text>\n";
  // Legend.
  struct Entry {
    std::string label, color;
    bool dashed;
    const Marker* marker;
  };
  std::vector<Entry> entries;
  for (const auto& s : ax.series) {
    if (!s.label.empty()) entries.push_back({s.label, s.color, s.dashed, nullptr});
  }
  for (const auto& m : ax.markers) {
    if (m.label.empty()) continue;
    bool seen = false;
    for (const auto& e : entries) seen = seen || (e.marker != nullptr && e.label == m.label);
    if (!seen) entries.push_back({m.label, m.color, false, &m});
  }
  if (!entries.empty() && ax.legend_pos != "none") {
    size_t maxlen = 0;
    for (const auto& e : entries) maxlen = std::max(maxlen, e.label.size());
    const double lw = 34 + 6.3 * double(maxlen), lh = 15.0 * double(entries.size()) + 6;
    std::string pos = ax.legend_pos;
    if (pos == "best") {
      // Corner with the fewest data points under it.
      const char* cand[4] = {"tr", "tl", "br", "bl"};
      size_t best = std::numeric_limits<size_t>::max();
      for (const char* cnd : cand) {
        const std::string cs(cnd);
        const double x0 = cs[1] == 'l' ? ox + ml : ox + ml + pw - lw, y0 = cs[0] == 't' ? oy + mt : oy + mt + ph - lh;
        size_t cnt = 0;
        for (const auto& s : ax.series) {
          const size_t n = std::min(s.x.size(), s.y.size()), stride = std::max<size_t>(1, n / 400);
          for (size_t i = 0; i < n; i += stride) {
            const double px = X(s.x[i]), py = Y(s.y[i]);
            if (px >= x0 && px <= x0 + lw && py >= y0 && py <= y0 + lh) ++cnt;
          }
        }
        if (cnt < best) best = cnt, pos = cs;
      }
    }
    const double lx = pos[1] == 'l' ? ox + ml + 4 : ox + ml + pw - lw - 4;
    const double ly = pos[0] == 't' ? oy + mt + 4 : oy + mt + ph - lh - 4;
    o << "<rect x=\"" << num(lx) << "\" y=\"" << num(ly) << "\" width=\"" << num(lw) << "\" height=\"" << num(lh)
      << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#bbb\"/>\n";
    for (size_t i = 0; i < entries.size(); ++i) {
      const double ey = ly + 12 + 15.0 * double(i);
      const auto& e = entries[i];
      if (e.marker != nullptr) {
        Marker m = *e.marker;
        m.size = std::min(m.size, 4.5);
        draw_marker(o, lx + 14, ey - 4, m);
      } else {
        o << "<line x1=\"" << num(lx + 4) << "\" y1=\"" << num(ey - 4) << "\" x2=\"" << num(lx + 24) << "\" y2=\""
          << num(ey - 4) << "\" stroke=\"" << e.color << "\" stroke-width=\"2\""
          << (e.dashed ? " stroke-dasharray=\"5,3\"" : "") << "/>\n";
      }
      o << "<text x=\"" << num(lx + 29) << "\" y=\"" << num(ey) << "\" font-size=\"11\" fill=\"#222\">"
        << xml_escape(e.label) << "</text>\n";
    }
  }
  o << "</g>\n";
}

}  // namespace

void decimate(const std::vector<double>& x, const std::vector<double>& y, int max_pts, std::vector<double>& ox,
              std::vector<double>& oy) {
  const size_t n = std::min(x.size(), y.size());
  if (n <= size_t(max_pts) || max_pts < 8) {
    ox.assign(x.begin(), x.begin() + long(n));
    oy.assign(y.begin(), y.begin() + long(n));
    return;
  }
  const size_t buckets = size_t(max_pts / 2);
  const double per = double(n) / double(buckets);
  ox.clear();
  oy.clear();
  for (size_t b = 0; b < buckets; ++b) {
    const size_t i0 = size_t(double(b) * per), i1 = std::min(n, size_t(double(b + 1) * per));
    if (i0 >= i1) continue;
    size_t imin = i0, imax = i0;
    bool has_nan = false;
    for (size_t i = i0; i < i1; ++i) {
      if (!std::isfinite(y[i])) {
        has_nan = true;
        continue;
      }
      if (!std::isfinite(y[imin]) || y[i] < y[imin]) imin = i;
      if (!std::isfinite(y[imax]) || y[i] > y[imax]) imax = i;
    }
    const size_t a = std::min(imin, imax), c = std::max(imin, imax);
    ox.push_back(x[a]);
    oy.push_back(y[a]);
    if (c != a) {
      ox.push_back(x[c]);
      oy.push_back(y[c]);
    }
    if (has_nan) {
      ox.push_back(x[i1 - 1]);
      oy.push_back(std::numeric_limits<double>::quiet_NaN());
    }
  }
  ox.push_back(x[n - 1]);
  oy.push_back(y[n - 1]);
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!(std::isfinite(lo) && std::isfinite(hi)) || hi <= lo || target < 2) return t;
  const double raw = (hi - lo) / double(target - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(v);
  return t;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string render_svg(const Figure& fig) {
  const int cols = std::max(1, fig.columns);
  const int rows = (int(fig.panels.size()) + cols - 1) / cols;
  const double head = fig.subtitle.empty() ? 36.0 : 54.0;
  const double W = fig.panel_width * cols, H = head + fig.panel_height * std::max(1, rows);
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(W) << "\" height=\"" << num(H)
    << "\" viewBox=\"0 0 " << num(W) << " " << num(H) << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"#fafafa\"/>\n";
  o << "<text x=\"" << num(W / 2) << "\" y=\"24\" font-size=\"17\" font-weight=\"bold\" text-anchor=\"middle\" "
    << "fill=\"#111\">" << xml_escape(fig.title) << "</text>\n";
  if (!fig.subtitle.empty()) {
    o << "<text x=\"" << num(W / 2) << "\" y=\"44\" font-size=\"12\" text-anchor=\"middle\" fill=\"#444\">"
      << xml_escape(fig.subtitle) << "</text>\n";
  }
  for (size_t i = 0; i < fig.panels.size(); ++i) {
    const double ox = fig.panel_width * double(int(i) % cols), oy = head + fig.panel_height * double(int(i) / cols);
    render_axes(o, fig.panels[i], ox, oy, fig.panel_width, fig.panel_height, fig.max_points_per_series, int(i));
  }
  o << "</svg>\n";
  return o.str();
}

bool write_svg(const Figure& fig, const std::string& path, std::string* error) {
  std::ofstream f(path, std::ios::binary);
  if (!f) {
    if (error) *error = path + ": cannot open for writing";
    return false;
  }
  const std::string s = render_svg(fig);
  f.write(s.data(), std::streamsize(s.size()));
  if (!f) {
    if (error) *error = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace wbl::plot
