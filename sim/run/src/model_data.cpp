#include "wbl/sim/run/model_data.hpp"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "wbl/io/file_io.hpp"
#include "wbl/model/model.hpp"
#include "wbl/model/model_format.hpp"

#ifndef WBL_SOURCE_DIR
#define WBL_SOURCE_DIR "."
#endif

namespace wbl::sim::run {

bool load_model(const std::string& path, ModelData& out, std::string* error) {
  // Regular files only, at most kMaxHostFileBytes: a directory, /dev/zero or a FIFO is refused, never read.
  std::vector<std::uint8_t> bytes;
  if (!io::read_file(path, model::format::kMaxHostFileBytes, bytes, error, "model file")) return false;
  auto image = std::make_unique<model::ModelImage>();
  model::ModelError me;
  const Status st = model::parse_model(bytes.data(), bytes.size(), *image, &me);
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
      msg += ')';
      *error = msg;
    }
    return false;
  }
  out.tkmp_config = kmp::KmpConfig{};
  out.tkmp_config.hyper = image->tkmp_hyper;
  out.tkmp_reference = image->tkmp;
  out.tkmp_prior = kmp::Tkmp::Prior{};
  out.mkmp_config = kmp::KmpConfig{};
  out.mkmp_config.hyper = image->mkmp_hyper;
  out.mkmp_reference = image->mkmp;
  out.mkmp_prior = image->mkmp_prior;
  out.contact_velocity = image->task.contact_velocity;
  out.t_pick = image->task.t_pick;
  out.pick_position = image->task.pick_position;
  out.t_place = image->task.t_place;
  out.place_position = image->task.place_position;
  out.path = path;
  return true;
}

std::string default_model_path() {
  namespace fs = std::filesystem;
  const char* rel = "host/data/model/default.wblm";
  const fs::path bases[] = {fs::path("."), fs::path(WBL_SOURCE_DIR)};
  for (const fs::path& base : bases) {
    const fs::path p = base / rel;
    if (fs::exists(p)) return p.lexically_normal().string();
    // Any .wblm in the model folder, if the default name differs.
    const fs::path dir = base / "host/data/model";
    std::error_code ec;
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
