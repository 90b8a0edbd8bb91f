#pragma once
/// @file model_files.hpp
/// The files a run loads before it starts: the model file (into the firmware's parsed model::ModelImage: both KMP
/// reference sets, hyper-parameters, the M-KMP prior, the task metadata) and the skill file next to it (same name,
/// extension .wbls; built-in defaults when there is none). The adapters over the firmware parsers
/// (wbl/model/model.hpp, wbl/skill/skill_file.hpp) with file handling and messages naming the file.
#include <string>

#include "wbl/model/model.hpp"
#include "wbl/skill/skill_config.hpp"

namespace wbl::sim::run {

/// Reads and parses the model file `path` into `out` (~110 KB: hold it on the heap). Regular files only, at most
/// model::format::kMaxHostFileBytes. false + *error (naming the file, the field, its offset) on failure; `out` is
/// then untouched.
[[nodiscard]] bool load_model_file(const std::string& path, model::ModelImage& out, std::string* error);

/// Loads a skill file. false + *error (file, field, offset) on failure.
[[nodiscard]] bool load_skill(const std::string& path, skill::SkillConfig& out, std::string* error);

/// The skill configuration that goes with the model file `model_path`: its skill file (skill_path_for) if it
/// exists, else the built-in defaults. *skill_file = the file read, "" for the defaults. false + *error (file,
/// field, offset) when the skill file exists but is refused.
[[nodiscard]] bool load_model_skill(const std::string& model_path, skill::SkillConfig& out, std::string* skill_file,
                                    std::string* error);

/// The skill file that goes with a model file: the same path with the extension .wbls.
[[nodiscard]] std::string skill_path_for(const std::string& model_path);

/// The shipped default model, relative to the repository (resolved against WBL_SOURCE_DIR and the working dir).
[[nodiscard]] std::string default_model_path();

}  // namespace wbl::sim::run
