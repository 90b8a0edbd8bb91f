// wbl_make_demos: writes the synthetic demonstrations (generator.hpp) as CSV files.
//   wbl_make_demos [--seed S] [--count M] --out DIR
#include <cstdio>
#include <exception>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "wbl/demos/generator.hpp"

static int run(int argc, char** argv) {
  std::uint64_t seed = 2402;  // default data set: arXiv 2402.13915 (paper ref. [16])
  std::string out;
  wbl::demos::GeneratorConfig cfg;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--count" && i + 1 < argc) {
      cfg.count = std::atoi(argv[++i]);
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::fprintf(stderr, "usage: wbl_make_demos [--seed S] [--count M] --out DIR\n");
      return 2;
    }
  }
  if (out.empty() || cfg.count < 1) {
    std::fprintf(stderr, "usage: wbl_make_demos [--seed S] [--count M] --out DIR\n");
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  const auto demos = wbl::demos::generate_demos(seed, cfg);
  for (const auto& d : demos) {
    std::string err;
    const std::string path = (std::filesystem::path(out) / (d.name + ".csv")).string();
    if (!wbl::demos::write_demo_csv(path, d, &err)) {
      std::fprintf(stderr, "wbl_make_demos: %s\n", err.c_str());
      return 1;
    }
    std::printf("%s: %zu samples, t_pick %.2f s, t_place %.2f s, duration %.2f s\n", path.c_str(), d.samples.size(),
                d.truth.t_pick, d.truth.t_place, d.samples.back().t);
  }
  return 0;
}

/// An exception that reaches here (a bug, or the C++ library refusing something the checks missed) is reported
/// and ends the program with exit status 3, never an abort.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", "wbl_make_demos", e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: internal error (unknown exception)\n", "wbl_make_demos");
  }
  return 3;
}
