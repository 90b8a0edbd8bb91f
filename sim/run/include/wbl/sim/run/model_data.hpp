#pragma once
/// @file model_data.hpp
/// What a run loads before it starts: the learned model (the firmware's parsed ModelImage: both KMP reference sets,
/// hyper-parameters, the M-KMP prior, the task metadata) and the skill configuration from the skill file next to
/// it (same name, extension .wbls; built-in defaults when there is none). The adapters over the firmware parsers
/// (wbl/model/model.hpp, wbl/skill/skill_file.hpp) with file handling and messages naming the file.
#include <memory>
#include <string>

#include "wbl/model/model.hpp"
#include "wbl/skill/skill_config.hpp"

namespace wbl::sim::run {

struct ModelData {
  model::ModelImage image{};       ///< the parsed model (~110 KB: hold ModelData on the heap)
  std::string path;                ///< model file it came from
  skill::SkillConfig skill{};      ///< the skill file's configuration (or the built-in defaults)
  std::string skill_path;          ///< skill file it came from, "" = built-in defaults
};

/// Loads the model `path` and the skill file next to it (if it exists) into `out`. false + *error (naming the
/// file and the field) on failure; `out` is then unspecified.
[[nodiscard]] bool load_model(const std::string& path, ModelData& out, std::string* error);

/// Loads a skill file. false + *error (file, field, offset) on failure.
[[nodiscard]] bool load_skill(const std::string& path, skill::SkillConfig& out, std::string* error);

/// The skill file that goes with a model file: the same path with the extension .wbls.
[[nodiscard]] std::string skill_path_for(const std::string& model_path);

/// The shipped default model, relative to the repository (resolved against WBL_SOURCE_DIR and the working dir).
[[nodiscard]] std::string default_model_path();

}  // namespace wbl::sim::run
