#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>

#include "wbl/demos/demo.hpp"
#include "wbl/io/file_io.hpp"
#include "wbl/model/plausibility.hpp"

namespace wbl::demos {
namespace {

namespace lim = demo_limits;
namespace pl = model::plausible;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    cells.push_back(trim(line.substr(from, comma == std::string::npos ? std::string::npos : comma - from)));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  return cells;
}

/// Splits text into lines at LF, CRLF or a lone CR (files from any platform); a leading UTF-8 BOM is dropped.
std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  std::string cur;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      lines.push_back(cur);
      cur.clear();
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void set_error(std::string* error, const std::string& msg) {
  if (error) *error = msg;
}

/// "<file>:<line>: <msg>"; returns false.
bool fail(std::string* error, const std::string& file, int line, const std::string& msg) {
  set_error(error, file + ":" + std::to_string(line) + ": " + msg);
  return false;
}

/// A guess at the unit of a time step that is too large for seconds, or "".
std::string time_unit_hint(double step) {
  struct Unit {
    double scale;
    const char* name;
    const char* symbol;
  };
  for (const Unit u : {Unit{1e3, "milliseconds", "ms"}, Unit{1e6, "microseconds", "us"}, Unit{1e9, "nanoseconds", "ns"}}) {
    if (step / u.scale <= lim::kMaxMedianStep) {
      return std::string(": the timestamps look like ") + u.name + " (" + num(step) + " " + u.symbol + " = " +
             num(1.0 / (step / u.scale)) + " Hz); write t in seconds";
    }
  }
  return "";
}

}  // namespace

bool write_demo_csv(const std::string& path, const Demo& demo, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    set_error(error, path + ": cannot write the demonstration CSV: " + std::strerror(errno));
    return false;
  }
  std::fprintf(f, "# wbl demonstration csv v1\n");
  std::fprintf(f, "# name: %s\n", demo.name.c_str());
  std::fprintf(f, "# frame: W (world; z up; origin at the start; x toward the table)\n");
  std::fprintf(f, "# units: t [s]; wrist_* [m]; wrist_v* [m/s] (time derivative of wrist_*); pelvis_x/y [m]; "
                  "pelvis_yaw [rad] (unwrapped)\n");
  for (const auto& c : demo.comments) std::fprintf(f, "# %s\n", c.c_str());
  if (demo.truth.valid) {
    const auto& tr = demo.truth;
    std::fprintf(f, "# truth.t_pick: %.3f\n", tr.t_pick);
    std::fprintf(f, "# truth.t_place: %.3f\n", tr.t_place);
    std::fprintf(f, "# truth.contact_velocity: %.6f %.6f %.6f\n", tr.contact_velocity(0), tr.contact_velocity(1),
                 tr.contact_velocity(2));
    std::fprintf(f, "# truth.base_at_pick: %.6f %.6f %.6f\n", tr.base_at_pick(0), tr.base_at_pick(1),
                 tr.base_at_pick(2));
  }
  for (int i = 0; i < 10; ++i) std::fprintf(f, "%s%s", kColumnNames[i], i == 9 ? "\n" : ",");
  for (const auto& s : demo.samples) {
    std::fprintf(f, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", s.t, s.wrist_position(0),
                 s.wrist_position(1), s.wrist_position(2), s.wrist_velocity(0), s.wrist_velocity(1),
                 s.wrist_velocity(2), s.pelvis_x, s.pelvis_y, s.pelvis_yaw);
  }
  bool ok = std::fflush(f) == 0 && !std::ferror(f);
  const int err = ok ? 0 : errno;
  ok = std::fclose(f) == 0 && ok;
  if (!ok) set_error(error, path + ": cannot write the demonstration CSV: " + std::strerror(err != 0 ? err : errno));
  return ok;
}

bool parse_demo_csv(const std::string& text, const std::string& file, Demo& demo, std::string* error) {
  Demo out;
  out.source = file;
  out.name = std::filesystem::path(file).stem().string();
  const std::vector<std::string> lines = split_lines(text);
  int col[10];
  std::fill(std::begin(col), std::end(col), -1);
  bool have_header = false;
  std::size_t n_cols = 0;
  std::vector<int> sample_line;  // source line of each sample
  int line_no = 0;
  for (const std::string& raw : lines) {
    ++line_no;
    const std::string t = trim(raw);
    if (t.empty()) continue;
    if (t[0] == '#') {
      const std::string c = trim(t.substr(1));
      if (c.rfind("name:", 0) == 0) out.name = trim(c.substr(5));
      continue;
    }
    const auto cells = split_csv(t);
    if (!have_header) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty()) continue;
        for (std::size_t j = 0; j < i; ++j) {
          if (cells[j] == cells[i]) {
            return fail(error, file, line_no, "column '" + cells[i] + "' appears twice (columns " +
                                                  std::to_string(j + 1) + " and " + std::to_string(i + 1) + ")");
          }
        }
        for (int k = 0; k < 10; ++k) {
          if (cells[i] == kColumnNames[k]) col[k] = static_cast<int>(i);
        }
      }
      for (int k : {0, 1, 2, 3, 7, 8, 9}) {
        if (col[k] < 0) return fail(error, file, line_no, std::string("missing required column '") + kColumnNames[k] + "'");
      }
      const bool any_v = col[4] >= 0 || col[5] >= 0 || col[6] >= 0;
      const bool all_v = col[4] >= 0 && col[5] >= 0 && col[6] >= 0;
      if (any_v && !all_v) {
        return fail(error, file, line_no, "wrist velocity needs all of wrist_vx, wrist_vy, wrist_vz (or none)");
      }
      n_cols = cells.size();
      have_header = true;
      continue;
    }
    if (cells.size() < n_cols) {
      return fail(error, file, line_no,
                  "expected " + std::to_string(n_cols) + " cells, found " + std::to_string(cells.size()));
    }
    double v[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (int k = 0; k < 10; ++k) {
      if (col[k] < 0) continue;
      const std::string& cell = cells[static_cast<std::size_t>(col[k])];
      char* end = nullptr;
      v[k] = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v[k])) {
        return fail(error, file, line_no,
                    std::string("column '") + kColumnNames[k] + "': not a finite number: '" + cell + "'");
      }
    }
    if (!out.samples.empty() && !(v[0] > out.samples.back().t)) {
      return fail(error, file, line_no, "column 't': time not strictly increasing (" + num(v[0]) + " after " +
                                            num(out.samples.back().t) + ")");
    }
    // Ranges, with a guess at the unit where one fits.
    for (int k : {1, 2, 3}) {
      const double lo = k == 3 ? pl::kEeMinZ : -pl::kWorkspaceHalfExtent;
      const double hi = k == 3 ? pl::kEeMaxZ : pl::kWorkspaceHalfExtent;
      if (!pl::in_range(v[k], lo, hi)) {
        return fail(error, file, line_no, std::string("column '") + kColumnNames[k] + "': " + num(v[k]) +
                                              " m is outside the workspace [" + num(lo) + ", " + num(hi) + "] m" +
                                              (std::fabs(v[k]) > pl::kWorkspaceHalfExtent &&
                                                       pl::in_range(v[k] / 1000.0, lo, hi)
                                                   ? " (millimetres?)" : ""));
      }
    }
    for (int k : {7, 8}) {
      if (!pl::in_range(v[k], -pl::kWorkspaceHalfExtent, pl::kWorkspaceHalfExtent)) {
        return fail(error, file, line_no, std::string("column '") + kColumnNames[k] + "': " + num(v[k]) +
                                              " m is outside the workspace [" + num(-pl::kWorkspaceHalfExtent) +
                                              ", " + num(pl::kWorkspaceHalfExtent) + "] m" +
                                              (std::fabs(v[k]) / 1000.0 <= pl::kWorkspaceHalfExtent
                                                   ? " (millimetres?)"
                                                   : ""));
      }
    }
    if (!pl::yaw_plausible(v[9])) {
      return fail(error, file, line_no, "column 'pelvis_yaw': " + num(v[9]) + " rad is beyond +-" + num(pl::kMaxYaw) +
                                            " rad (degrees?)");
    }
    if (col[4] >= 0) {
      const double speed = Vec3(v[4], v[5], v[6]).norm();
      if (!(speed <= lim::kMaxSpeed)) {
        return fail(error, file, line_no, "columns 'wrist_vx..vz': speed " + num(speed) + " m/s is above " +
                                              num(lim::kMaxSpeed) + " m/s" +
                                              (speed / 1000.0 <= lim::kMaxSpeed ? " (mm/s?)" : ""));
      }
    }
    DemoSample smp;
    smp.t = v[0];
    smp.wrist_position = Vec3(v[1], v[2], v[3]);
    smp.wrist_velocity = Vec3(v[4], v[5], v[6]);
    smp.pelvis_x = v[7];
    smp.pelvis_y = v[8];
    smp.pelvis_yaw = v[9];
    out.samples.push_back(smp);
    sample_line.push_back(line_no);
  }
  const int last_line = line_no > 0 ? line_no : 1;
  if (!have_header) return fail(error, file, last_line, "no column header line (only comments and blank lines)");
  auto& ss = out.samples;
  const std::size_t n = ss.size();
  if (n < lim::kMinSamples) {
    return fail(error, file, last_line, "only " + std::to_string(n) + " samples (at least " +
                                            std::to_string(lim::kMinSamples) + ")");
  }
  // Time: seconds (median step), starting at 0, within the span a model holds.
  std::vector<double> steps(n - 1);
  for (std::size_t i = 1; i < n; ++i) steps[i - 1] = ss[i].t - ss[i - 1].t;
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  const double median = steps[steps.size() / 2];
  if (median > lim::kMaxMedianStep) {
    return fail(error, file, sample_line[1], "column 't': median time step " + num(median) + " is not in seconds" +
                                                 time_unit_hint(median));
  }
  if (median < lim::kMinMedianStep) {
    return fail(error, file, sample_line[1], "column 't': median time step " + num(median) + " s is below " +
                                                 num(lim::kMinMedianStep) + " s (" +
                                                 num(1.0 / lim::kMinMedianStep) + " Hz)");
  }
  if (ss.front().t != 0.0) {
    return fail(error, file, sample_line[0], "column 't': the first time must be 0 s, found " + num(ss.front().t) +
                                                 " s (subtract the start time)");
  }
  if (ss.back().t > pl::kMaxTimeSpan) {
    return fail(error, file, sample_line[n - 1], "column 't': t = " + num(ss.back().t) + " s is past " +
                                                     num(pl::kMaxTimeSpan) + " s, the longest span a model holds");
  }
  // Steps between samples: no faster than a person (glitches, marker swaps, units).
  for (std::size_t i = 1; i < n; ++i) {
    const double dt = ss[i].t - ss[i - 1].t;
    const double wrist = (ss[i].wrist_position - ss[i - 1].wrist_position).norm();
    const double pelvis = std::hypot(ss[i].pelvis_x - ss[i - 1].pelvis_x, ss[i].pelvis_y - ss[i - 1].pelvis_y);
    const double turn = std::fabs(std::remainder(ss[i].pelvis_yaw - ss[i - 1].pelvis_yaw, 2.0 * std::numbers::pi));
    const auto step = [&](const char* cols, double dist, double max, const char* unit) {
      return fail(error, file, sample_line[i], std::string("columns '") + cols + "': moves " + num(dist) + " " +
                                                   unit + " in " + num(dt) + " s (" + num(dist / dt) + " " + unit +
                                                   "/s, above " + num(max) + " " + unit + "/s)");
    };
    if (wrist > lim::kMaxSpeed * dt) return step("wrist_x..z", wrist, lim::kMaxSpeed, "m");
    if (pelvis > lim::kMaxSpeed * dt) return step("pelvis_x..y", pelvis, lim::kMaxSpeed, "m");
    if (turn > lim::kMaxYawRate * dt) return step("pelvis_yaw", turn, lim::kMaxYawRate, "rad");
  }
  if (col[4] < 0) {
    // No velocity columns: central differences (one-sided at the ends) of the recorded position.
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
      ss[i].wrist_velocity = (ss[b].wrist_position - ss[a].wrist_position) / (ss[b].t - ss[a].t);
    }
  }
  demo = std::move(out);
  return true;
}

bool read_demo_csv(const std::string& path, Demo& demo, std::string* error) {
  std::string text;
  if (!io::read_file(path, lim::kMaxFileBytes, text, error, "demonstration CSV")) return false;
  return parse_demo_csv(text, path, demo, error);
}

bool read_demo_dir(const std::string& dir, std::vector<Demo>& demos, std::string* error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> files;
  // Every step with an error code: a directory iterator's increment and entry queries throw otherwise.
  fs::directory_iterator it(dir, ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.extension() != ".csv") continue;
    if (files.size() == lim::kMaxFiles) {
      set_error(error, dir + ": more than " + std::to_string(lim::kMaxFiles) + " *.csv files");
      return false;
    }
    files.push_back(p);  // a non-regular *.csv is refused by read_demo_csv, with its kind
  }
  if (ec) {
    set_error(error, dir + ": cannot read the demonstration directory: " + ec.message());
    return false;
  }
  if (files.empty()) {
    set_error(error, dir + ": no *.csv demonstrations");
    return false;
  }
  std::sort(files.begin(), files.end());
  std::vector<Demo> out;
  for (const auto& p : files) {
    Demo d;
    if (!read_demo_csv(p.string(), d, error)) return false;
    out.push_back(std::move(d));
  }
  demos = std::move(out);
  return true;
}

}  // namespace wbl::demos
