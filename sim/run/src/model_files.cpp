#include "wbl/sim/run/model_files.hpp"

#include <algorithm>
#include <filesystem>
#include <vector>

#include <cstdio>

#include "wbl/io/file_io.hpp"
#include "wbl/model/model.hpp"
#include "wbl/model/model_format.hpp"
#include "wbl/skill/skill_file.hpp"

#ifndef WBL_SOURCE_DIR
#define WBL_SOURCE_DIR "."
#endif

namespace wbl::sim::run {

bool load_model_file(const std::string& path, model::ModelImage& out, std::string* error) {
  // Regular files only, at most kMaxHostFileBytes: a directory, /dev/zero or a FIFO is refused, never read.
  std::vector<std::uint8_t> bytes;
  if (!io::read_file(path, model::format::kMaxHostFileBytes, bytes, error, "model file")) return false;
  model::ModelError me;
  // parse_model leaves `out` untouched unless the whole file is valid.
  const Status st = model::parse_model(bytes.data(), bytes.size(), out, &me);
  if (!ok(st)) {
    if (error) {
      std::string msg = path;
      msg += ": ";
      msg += to_string(st);
      msg += " (";
      msg += model::to_string(me.problem);
      msg += ", field ";
      msg += me.field;
      if (me.index >= 0) {
        msg += '[';
        msg += std::to_string(me.index);
        msg += ']';
      }
      msg += ", offset ";
      msg += std::to_string(me.offset);
      if (me.expected != 0.0 || me.found != 0.0) {
        char b[96];
        std::snprintf(b, sizeof b, ", bound %g, found %g", me.expected, me.found);
        msg += b;
      }
      msg += ')';
      *error = msg;
    }
    return false;
  }
  return true;
}

bool load_model_skill(const std::string& model_path, skill::SkillConfig& out, std::string* skill_file,
                      std::string* error) {
  out = skill::SkillConfig{};
  if (skill_file) skill_file->clear();
  const std::string sp = skill_path_for(model_path);
  std::error_code ec;
  if (!std::filesystem::exists(sp, ec)) return true;
  if (!load_skill(sp, out, error)) return false;
  if (skill_file) *skill_file = sp;
  return true;
}

bool load_skill(const std::string& path, skill::SkillConfig& out, std::string* error) {
  // Regular files only, with a cap: a skill file is 1 KiB.
  std::vector<std::uint8_t> bytes;
  if (!io::read_file(path, 64 * 1024, bytes, error, "skill file")) return false;
  skill::SkillError se;
  const Status st = skill::parse_skill(bytes.data(), bytes.size(), out, &se);
  if (!ok(st)) {
    if (error) {
      char index[24] = "";
      if (se.index >= 0) std::snprintf(index, sizeof index, "[%d]", static_cast<int>(se.index));
      char buf[192];
      std::snprintf(buf, sizeof buf, " (%s, field %s%s, offset %zu, found %g, allowed [%g, %g])",
                    skill::to_string(se.problem), se.field, index, se.offset, se.found, se.min, se.max);
      *error = path + ": " + to_string(st) + buf;
    }
    return false;
  }
  return true;
}

std::string skill_path_for(const std::string& model_path) {
  return std::filesystem::path(model_path).replace_extension(".wbls").string();
}

std::string default_model_path() {
  namespace fs = std::filesystem;
  const char* rel = "host/data/model/default.wblm";
  const fs::path bases[] = {fs::path("."), fs::path(WBL_SOURCE_DIR)};
  for (const fs::path& base : bases) {
    const fs::path p = base / rel;
    std::error_code ec;
    if (fs::exists(p, ec)) return p.lexically_normal().string();
    // Any .wblm in the model folder, if the default name differs.
    const fs::path dir = base / "host/data/model";
    if (fs::is_directory(dir, ec)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::directory_iterator(dir, ec)) {
        if (e.path().extension() == ".wblm") found.push_back(e.path());
      }
      std::sort(found.begin(), found.end());
      if (!found.empty()) return found.front().lexically_normal().string();
    }
  }
  return (fs::path(WBL_SOURCE_DIR) / rel).lexically_normal().string();
}

}  // namespace wbl::sim::run
