#pragma once
// The shipped model (sim/run default_model_path(): host/data/model/default.wblm), loaded once per test binary through
// the simulator's loader, for tests that run the simulator (they link wbl::sim_run).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "wbl/model/model.hpp"
#include "wbl/sim/run/model_files.hpp"

namespace wbl::test {

inline const std::string& shipped_sim_model_path() {
  static const std::string path = sim::run::default_model_path();
  return path;
}

inline const model::ModelImage& shipped_sim_model() {
  static const std::unique_ptr<model::ModelImage> m = [] {
    auto p = std::make_unique<model::ModelImage>();
    std::string err;
    const bool loaded = sim::run::load_model_file(shipped_sim_model_path(), *p, &err);
    EXPECT_TRUE(loaded) << err;
    return p;
  }();
  return *m;
}

}  // namespace wbl::test
