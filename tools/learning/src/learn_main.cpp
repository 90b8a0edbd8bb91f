// wbl_learn: learns the model from demonstration CSVs and writes the model file (and optionally a C++ header).
//   wbl_learn --demos DIR --out FILE.wblm [--cpp FILE.hpp --symbol NAME] [--components K] [--points N]
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

#include "wbl/io/file_io.hpp"
#include "wbl/learning/learn.hpp"
#include "wbl/learning/model_writer.hpp"
#include "wbl/model/plausibility.hpp"

namespace {
// Exit codes: 0 = model written; 1 = the demonstrations or an output file were refused (message on stderr);
// 2 = bad command line; 3 = internal error (an exception escaped the learner: a bug, reported, never an abort).
constexpr int kExitData = 1, kExitUsage = 2, kExitInternal = 3;

int usage() {
  std::fprintf(stderr,
               "usage: wbl_learn --demos DIR --out FILE.wblm [--cpp FILE.hpp] [--symbol NAME] [--components K] "
               "[--points N] [--quiet]\n");
  return kExitUsage;
}

/// A whole decimal integer in [lo, hi]; false with a message naming the option otherwise ("12abc", "", "1e3").
bool parse_int(const char* opt, const char* text, long lo, long hi, int& out) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE) {
    std::fprintf(stderr, "wbl_learn: %s: not an integer: '%s'\n", opt, text);
    return false;
  }
  if (v < lo || v > hi) {
    std::fprintf(stderr, "wbl_learn: %s must be in [%ld, %ld], got %ld\n", opt, lo, hi, v);
    return false;
  }
  out = static_cast<int>(v);
  return true;
}

int run(int argc, char** argv) {
  std::string demos_dir, out, cpp, symbol = "kWblDefaultModel";
  bool quiet = false;
  wbl::learning::LearnOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--demos" && (v = next())) {
      demos_dir = v;
    } else if (a == "--out" && (v = next())) {
      out = v;
    } else if (a == "--cpp" && (v = next())) {
      cpp = v;
    } else if (a == "--symbol" && (v = next())) {
      symbol = v;
    } else if (a == "--components" && (v = next())) {
      if (!parse_int("--components", v, wbl::model::plausible::kMinGmmComponents,
                     wbl::model::plausible::kMaxGmmComponents, opt.gmm_components)) {
        return kExitUsage;
      }
    } else if (a == "--points" && (v = next())) {
      if (!parse_int("--points", v, 2, wbl::kTkmpReferenceCapacity, opt.tkmp_points)) return kExitUsage;
    } else if (a == "--quiet") {
      quiet = true;
    } else {
      return usage();
    }
  }
  if (demos_dir.empty() || out.empty()) return usage();
  std::string err;
  // Outputs first: learning takes seconds, a typo in --out should not cost them.
  if (!wbl::io::check_writable(out, &err, "model file") ||
      (!cpp.empty() && !wbl::io::check_writable(cpp, &err, "C++ header"))) {
    std::fprintf(stderr, "wbl_learn: %s\n", err.c_str());
    return kExitData;
  }
  std::vector<wbl::demos::Demo> demos;
  if (!wbl::demos::read_demo_dir(demos_dir, demos, &err)) {
    std::fprintf(stderr, "wbl_learn: %s\n", err.c_str());
    return kExitData;
  }
  auto model = std::make_unique<wbl::model::ModelImage>();
  wbl::learning::LearnReport rep;
  try {
    wbl::learning::learn_model(demos, opt, *model, &rep);
  } catch (const std::invalid_argument& e) {  // unusable demonstrations (named in the message)
    std::fprintf(stderr, "wbl_learn: %s\n", e.what());
    return kExitData;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "wbl_learn: %s\n", e.what());
    return kExitData;
  }
  const auto bytes = wbl::learning::encode_model(*model);
  // Self-check: the firmware parser must accept what we write.
  auto check = std::make_unique<wbl::model::ModelImage>();
  wbl::model::ModelError perr;
  const wbl::Status st = wbl::model::parse_model(bytes.data(), bytes.size(), *check, &perr);
  if (st != wbl::Status::kOk) {
    // The demonstrations passed the reader but what was learned from them is not a plausible model (e.g. faster
    // than the robot): name the field, the bound and the value, and write nothing.
    std::fprintf(stderr, "wbl_learn: the learned model is refused by the firmware parser: %s (%s, field %s",
                 wbl::to_string(st), wbl::model::to_string(perr.problem), perr.field);
    if (perr.index >= 0) std::fprintf(stderr, "[%d]", perr.index);
    std::fprintf(stderr, ", bound %g, value %g); nothing written\n", perr.expected, perr.found);
    return kExitData;
  }
  if (!wbl::learning::write_bytes(out, bytes, &err) ||
      (!cpp.empty() && !wbl::learning::write_cpp_array(cpp, bytes, symbol, &err))) {
    std::fprintf(stderr, "wbl_learn: %s\n", err.c_str());
    return kExitData;
  }
  if (!quiet) {
    const auto& t = model->task;
    std::printf("wbl_learn: %zu demos from %s -> %s (%zu bytes)\n", demos.size(), demos_dir.c_str(), out.c_str(),
                bytes.size());
    std::printf("  GMM: K = %d, EM %d iterations (%s), penalised log-likelihood %.4f nats/sample\n",
                opt.gmm_components, rep.em.iterations, rep.em.converged ? "converged" : "max iterations",
                rep.em.log_likelihood.empty() ? 0.0 : rep.em.log_likelihood.back());
    std::printf("  T-KMP: N = %d over [0, %.2f] s, l = %.3f s, lambda1 = %.3g, lambda2 = %.3g\n", model->tkmp.count,
                rep.span_end, model->tkmp_hyper.length_scale, model->tkmp_hyper.lambda1, model->tkmp_hyper.lambda2);
    std::printf("  M-KMP: N = %d (EE path %.2f m, spacing %.3f m), l = %.3f m, lambda1 = %.3g, lambda2 = %.3g\n",
                model->mkmp.count, rep.ee_path_length, rep.mkmp_spacing, model->mkmp_hyper.length_scale,
                model->mkmp_hyper.lambda1, model->mkmp_hyper.lambda2);
    std::printf("  M-KMP prior: base = [EE_x, EE_y, 0] + (%.4f, %.4f, %.4f) (%d samples)\n",
                model->mkmp_prior.offset(0), model->mkmp_prior.offset(1), model->mkmp_prior.offset(2),
                rep.prior_samples);
    std::printf("  task: t_pick %.3f s, t_place %.3f s, duration %.3f s, contact velocity (%.4f, %.4f, %.4f) m/s\n",
                t.t_pick, t.t_place, t.duration, t.contact_velocity(0), t.contact_velocity(1), t.contact_velocity(2));
    std::printf("        base at pick (%.4f, %.4f, %.4f), base at place (%.4f, %.4f, %.4f)\n", t.base_at_pick(0),
                t.base_at_pick(1), t.base_at_pick(2), t.base_at_place(0), t.base_at_place(1), t.base_at_place(2));
    for (std::size_t m = 0; m < rep.events.size(); ++m) {
      const auto& e = rep.events[m];
      std::printf("  %s: t_pick %.2f (|EE-A| %.4f m), t_place %.2f (|EE-B| %.4f m), v_c (%.3f, %.3f, %.3f)\n",
                  demos[m].name.c_str(), e.t_pick, e.pick_distance, e.t_place, e.place_distance,
                  e.contact_velocity(0), e.contact_velocity(1), e.contact_velocity(2));
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Catch at main: whatever escapes is reported with an exit code, never an abort (std::terminate).
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "wbl_learn: out of memory\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbl_learn: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "wbl_learn: internal error: unknown exception\n");
  }
  return kExitInternal;
}
