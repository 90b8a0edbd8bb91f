#include "wbl/world/demonstration_novelty.hpp"

namespace wbl::world {

Status demonstration_novelty(const kmp::Mkmp& mkmp, const MkmpInput& target, double& novelty) noexcept {
  if (!mkmp.initialized()) return Status::kNotInitialized;
  if (!target.allFinite()) return Status::kInvalidArgument;
  kmp::Mkmp::Output mean;
  kmp::Mkmp::OutputCov cov;
  const Status s = mkmp.predict(target, mean, cov);
  if (s != Status::kOk) return s;
  // Far field of eq. 4: (N / lambda2) k(s, s) I with k(s, s) = 1; the base position is outputs 0 (x) and 1 (y).
  const double n = static_cast<double>(mkmp.reference_count() + mkmp.via_count());
  const double far = 2.0 * n / mkmp.config().hyper.lambda2;
  novelty = (cov.coeff(0, 0) + cov.coeff(1, 1)) / far;
  return Status::kOk;
}

}  // namespace wbl::world
