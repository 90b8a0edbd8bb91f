#include <bit>
#include <cmath>

#include <Eigen/Cholesky>

#include "wbl/index.hpp"
#include "wbl/model/crc32.hpp"
#include "wbl/model/model.hpp"
#include "wbl/model/model_format.hpp"
#include "wbl/model/plausibility.hpp"

namespace wbl::model {
namespace {

namespace f = format;

std::uint16_t rd_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (static_cast<unsigned>(p[1]) << 8));
}
std::uint32_t rd_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
double rd_f64(const std::uint8_t* p) noexcept {
  std::uint64_t u = 0;
  for (int i = 7; i >= 0; --i) u = (u << 8) | p[i];
  return std::bit_cast<double>(u);
}

/// Records the first failure; returns its status so call sites read `return fail(...)`.
struct Reporter {
  ModelError* err;
  Status fail(Status s, ModelProblem p, const char* field, std::size_t offset, double expected = 0.0,
              double found = 0.0, int index = -1) const noexcept {
    if (err) *err = ModelError{p, field, index, offset, expected, found};
    return s;
  }
};

/// Checks `n` reals at `off` are finite.
bool all_finite(const std::uint8_t* d, std::size_t off, std::size_t n, std::size_t& bad_off) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(rd_f64(d + off + 8 * i))) {
      bad_off = off + 8 * i;
      return false;
    }
  }
  return true;
}

template <int O>
void read_sigma(const std::uint8_t* p, Eigen::Matrix<double, O, O>& s) noexcept {
  std::size_t k = 0;
  for (int r = 0; r < O; ++r) {
    for (int c = r; c < O; ++c) {
      const double v = rd_f64(p + 8 * k++);
      s(r, c) = v;
      s(c, r) = v;
    }
  }
}

/// ||L^-1||_F^2 of the lower-triangular L stored in the lower part of `l` (column by column forward substitution on
/// the unit vectors; an Eigen matrix-RHS triangular solve would take its blocking path and a heap buffer).
template <int O>
double inverse_factor_norm2(const Eigen::Matrix<double, O, O>& l) noexcept {
  double sum = 0.0;
  for (int c = 0; c < O; ++c) {
    double x[O] = {};
    for (int r = c; r < O; ++r) {
      double v = r == c ? 1.0 : 0.0;
      for (int k = c; k < r; ++k) v -= l(r, k) * x[k];
      x[r] = v / l(r, r);
      sum += x[r] * x[r];
    }
  }
  return sum;
}

/// Validates the records of one reference set (count already range-checked).
template <int I, int O>
Status check_records(const std::uint8_t* d, std::size_t off, int count, bool increasing, const char* name_s,
                     const char* name_mu, const char* name_sigma, const Reporter& rep) noexcept {
  constexpr std::size_t kRec = 8 * f::record_reals(I, O);
  constexpr std::size_t kTri = to_index(O) * (O + 1) / 2;
  double prev = 0.0;
  for (int n = 0; n < count; ++n) {
    const std::size_t r = off + to_index(n) * kRec;
    std::size_t bad = 0;
    if (!all_finite(d, r, I, bad)) {
      return rep.fail(Status::kInvalidArgument, ModelProblem::kNonFinite, name_s, bad, 0, rd_f64(d + bad), n);
    }
    if (!all_finite(d, r + 8 * I, O, bad)) {
      return rep.fail(Status::kInvalidArgument, ModelProblem::kNonFinite, name_mu, bad, 0, rd_f64(d + bad), n);
    }
    if (!all_finite(d, r + 8 * (I + O), kTri, bad)) {
      return rep.fail(Status::kInvalidArgument, ModelProblem::kNonFinite, name_sigma, bad, 0, rd_f64(d + bad), n);
    }
    if (increasing) {
      const double s = rd_f64(d + r);
      if (n > 0 && !(s > prev)) {
        return rep.fail(Status::kInvalidArgument, ModelProblem::kInputsNotIncreasing, name_s, r, prev, s, n);
      }
      prev = s;
    }
    Eigen::Matrix<double, O, O> sigma;
    read_sigma<O>(d + r + 8 * (I + O), sigma);
    const Eigen::LLT<Eigen::Matrix<double, O, O>> llt(sigma);
    if (llt.info() != Eigen::Success) {
      return rep.fail(Status::kInvalidArgument, ModelProblem::kNotPositiveDefinite, name_sigma, r + 8 * (I + O), 0, 0,
                      n);
    }
    // Variances in their plausible range (diagonal entry (k, k) is upper-triangle entry k O - k (k - 1) / 2).
    for (int k = 0; k < O; ++k) {
      const double v = sigma(k, k);
      if (!plausible::in_range(v, plausible::kMinVariance, plausible::kMaxVariance)) {
        const std::size_t tri = to_index(k * O - k * (k - 1) / 2);
        return rep.fail(Status::kInvalidArgument, ModelProblem::kImplausibleValue, name_sigma, r + 8 * (I + O + tri),
                        v < plausible::kMinVariance ? plausible::kMinVariance : plausible::kMaxVariance, v, n);
      }
    }
    // cond_2(S) <= trace(S) trace(S^-1), and trace(S^-1) = ||L^-1||_F^2 for S = L L^T.
    const double cond_bound = sigma.trace() * inverse_factor_norm2<O>(llt.matrixLLT());
    if (!(cond_bound <= plausible::kMaxConditionBound)) {
      return rep.fail(Status::kInvalidArgument, ModelProblem::kIllConditioned, name_sigma, r + 8 * (I + O),
                      plausible::kMaxConditionBound, cond_bound, n);
    }
  }
  return Status::kOk;
}

template <int I, int O, int C>
void decode_records(const std::uint8_t* d, std::size_t off, int count, kmp::ReferenceSet<I, O, C>& out) noexcept {
  constexpr std::size_t kRec = 8 * f::record_reals(I, O);
  for (int n = 0; n < count; ++n) {
    const std::uint8_t* r = d + off + to_index(n) * kRec;
    auto& pt = out.points[to_index(n)];
    for (int i = 0; i < I; ++i) pt.s(i) = rd_f64(r + 8 * i);
    for (int o = 0; o < O; ++o) pt.mu(o) = rd_f64(r + 8 * (I + o));
    read_sigma<O>(r + 8 * (I + O), pt.sigma);
  }
  out.count = count;
}

Vec3 rd_vec3(const std::uint8_t* p) noexcept { return Vec3(rd_f64(p), rd_f64(p + 8), rd_f64(p + 16)); }

namespace pl = plausible;

/// kImplausibleValue unless lo <= v <= hi; `expected` is the bound that was crossed.
Status range(double v, double lo, double hi, const char* field, std::size_t off, int index,
             const Reporter& rep) noexcept {
  if (pl::in_range(v, lo, hi)) return Status::kOk;
  return rep.fail(Status::kInvalidArgument, ModelProblem::kImplausibleValue, field, off, v < lo ? lo : hi, v, index);
}
/// An EE position in W at `off` (3 reals).
Status ee_position(const std::uint8_t* d, std::size_t off, const char* field, int index, const Reporter& rep) noexcept {
  const double lo[3] = {-pl::kWorkspaceHalfExtent, -pl::kWorkspaceHalfExtent, pl::kEeMinZ};
  const double hi[3] = {pl::kWorkspaceHalfExtent, pl::kWorkspaceHalfExtent, pl::kEeMaxZ};
  for (std::size_t i = 0; i < 3; ++i) {
    const Status s = range(rd_f64(d + off + 8 * i), lo[i], hi[i], field, off + 8 * i, index, rep);
    if (s != Status::kOk) return s;
  }
  return Status::kOk;
}
/// A base pose [x, y, yaw] in W at `off`: position (field_xy) in the workspace, yaw (field_yaw) plausible.
Status base_pose(const std::uint8_t* d, std::size_t off, const char* field_xy, const char* field_yaw, int index,
                 const Reporter& rep) noexcept {
  for (std::size_t i = 0; i < 2; ++i) {
    const Status s = range(rd_f64(d + off + 8 * i), -pl::kWorkspaceHalfExtent, pl::kWorkspaceHalfExtent, field_xy,
                           off + 8 * i, index, rep);
    if (s != Status::kOk) return s;
  }
  return range(rd_f64(d + off + 16), -pl::kMaxYaw, pl::kMaxYaw, field_yaw, off + 16, index, rep);
}
/// A speed (norm) at most `max`.
Status speed(double v, double max, const char* field, std::size_t off, int index, const Reporter& rep) noexcept {
  if (v <= max) return Status::kOk;
  return rep.fail(Status::kInvalidArgument, ModelProblem::kImplausibleValue, field, off, max, v, index);
}
Status bad_length(const char* field, std::size_t off, double bound, double l, const Reporter& rep) noexcept {
  return rep.fail(Status::kInvalidArgument, ModelProblem::kBadHyperParameter, field, off, bound, l);
}
/// Kernel length `l` against its absolute range [lo, hi].
Status length_absolute(double l, double lo, double hi, const char* field, std::size_t off,
                       const Reporter& rep) noexcept {
  if (l < lo) return bad_length(field, off, lo, l, rep);
  if (l > hi) return bad_length(field, off, hi, l, rep);
  return Status::kOk;
}
/// Kernel length against the input extent: <= kMaxLengthToExtent * extent.
Status length_vs_extent(double l, double extent, const char* field, std::size_t off, const Reporter& rep) noexcept {
  if (l > pl::kMaxLengthToExtent * extent) return bad_length(field, off, pl::kMaxLengthToExtent * extent, l, rep);
  return Status::kOk;
}
/// Kernel length against the typical input spacing: >= kMinLengthToSpacing * spacing.
Status length_vs_spacing(double l, double spacing, const char* field, std::size_t off, const Reporter& rep) noexcept {
  if (l < pl::kMinLengthToSpacing * spacing) return bad_length(field, off, pl::kMinLengthToSpacing * spacing, l, rep);
  return Status::kOk;
}

constexpr std::size_t kTkmpRec = 8 * f::record_reals(kTkmpInputDim, kTkmpOutputDim);
constexpr std::size_t kMkmpRec = 8 * f::record_reals(kMkmpInputDim, kMkmpOutputDim);

/// T-KMP values (records already finite, increasing, with a valid covariance). The kernel length first: its
/// absolute range and at most kMaxLengthToExtent spans (so that "duplicates" below are measured with a sane l), no
/// duplicate times (a dt of 1e-12 s is a duplicate, not a fast path); then per record times in [0, kMaxTimeSpan],
/// the mean's EE position, EE velocity and base pose, the path between consecutive means no faster than the robot;
/// last the kernel length against the spacing.
Status check_tkmp_values(const std::uint8_t* d, std::size_t off, int count, const Reporter& rep) noexcept {
  namespace ti = tkmp_index;
  constexpr const char* kField = "tkmp.hyper.length_scale";
  const double l = rd_f64(d + f::kOffTkmpHyper);
  const double span = rd_f64(d + off + to_index(count - 1) * kTkmpRec) - rd_f64(d + off);
  Status s =
      length_absolute(l, pl::kMinTkmpLength, pl::kMaxLengthToExtent * pl::kMaxTimeSpan, kField, f::kOffTkmpHyper, rep);
  if (s == Status::kOk && count >= 2) s = length_vs_extent(l, span, kField, f::kOffTkmpHyper, rep);
  if (s != Status::kOk) return s;
  for (int n = 1; n < count; ++n) {
    const std::size_t r = off + to_index(n) * kTkmpRec;
    const double dt = rd_f64(d + r) - rd_f64(d + r - kTkmpRec);
    if (dt < pl::kMinSeparationToLength * l) {
      return rep.fail(Status::kInvalidArgument, ModelProblem::kInputsTooClose, "tkmp.s", r,
                      pl::kMinSeparationToLength * l, dt, n);
    }
  }
  for (int n = 0; n < count; ++n) {
    const std::size_t r = off + to_index(n) * kTkmpRec;
    const std::size_t mu = r + 8 * kTkmpInputDim;
    s = range(rd_f64(d + r), 0.0, pl::kMaxTimeSpan, "tkmp.s", r, n, rep);
    if (s == Status::kOk) s = ee_position(d, mu + 8 * ti::kPos, "tkmp.mu.ee_position", n, rep);
    if (s == Status::kOk) {
      s = speed(rd_vec3(d + mu + 8 * ti::kVel).norm(), pl::kMaxEeSpeed, "tkmp.mu.ee_velocity", mu + 8 * ti::kVel, n,
                rep);
    }
    if (s == Status::kOk) s = base_pose(d, mu + 8 * ti::kBase, "tkmp.mu.base_position", "tkmp.mu.base_yaw", n, rep);
    if (s != Status::kOk) return s;
    if (n == 0) continue;
    const std::size_t prev = mu - kTkmpRec;
    const double dt = rd_f64(d + r) - rd_f64(d + r - kTkmpRec);  // >= 1e-3 l > 0: checked above
    const Vec3 dp = rd_vec3(d + mu + 8 * ti::kPos) - rd_vec3(d + prev + 8 * ti::kPos);
    const Vec3 db = rd_vec3(d + mu + 8 * ti::kBase) - rd_vec3(d + prev + 8 * ti::kBase);
    s = speed(dp.norm() / dt, pl::kMaxEeSpeed, "tkmp.mu.ee_path_speed", mu + 8 * ti::kPos, n, rep);
    if (s == Status::kOk) {
      s = speed(db.head<2>().norm() / dt, pl::kMaxBaseSpeed, "tkmp.mu.base_path_speed", mu + 8 * ti::kBase, n, rep);
    }
    if (s == Status::kOk) {
      s = speed(std::fabs(db(2)) / dt, pl::kMaxBaseYawRate, "tkmp.mu.base_yaw_rate", mu + 8 * (ti::kBase + 2), n, rep);
    }
    if (s != Status::kOk) return s;
  }
  if (count < 2) return Status::kOk;
  return length_vs_spacing(l, span / (count - 1), kField, f::kOffTkmpHyper, rep);
}

/// M-KMP values: inputs (EE positions) in the workspace, means (base poses) plausible; then the kernel length: its
/// absolute range, at most kMaxLengthToExtent x the largest input distance (unless every input is the same point),
/// no duplicate inputs, and at least kMinLengthToSpacing x the median nearest-neighbour distance.
Status check_mkmp_values(const std::uint8_t* d, std::size_t off, int count, const Reporter& rep) noexcept {
  for (int n = 0; n < count; ++n) {
    const std::size_t r = off + to_index(n) * kMkmpRec;
    Status s = ee_position(d, r, "mkmp.s", n, rep);
    if (s == Status::kOk) s = base_pose(d, r + 8 * kMkmpInputDim, "mkmp.mu.base_position", "mkmp.mu.base_yaw", n, rep);
    if (s != Status::kOk) return s;
  }
  constexpr const char* kField = "mkmp.hyper.length_scale";
  const double l = rd_f64(d + f::kOffMkmpHyper);
  // Absolute ceiling: kMaxLengthToExtent x the sum of the workspace box's sides (>= its diagonal, the largest
  // distance two inputs can have).
  constexpr double kWorld = 4.0 * pl::kWorkspaceHalfExtent + (pl::kEeMaxZ - pl::kEeMinZ);
  Status s = length_absolute(l, pl::kMinMkmpLength, pl::kMaxLengthToExtent * kWorld, kField, f::kOffMkmpHyper, rep);
  if (s != Status::kOk) return s;
  // Nearest-neighbour distances (O(N^2), N <= kMkmpReferenceCapacity), the largest distance and the closest pair.
  double nn[kMkmpReferenceCapacity];
  double extent = 0.0, closest = 1e300;
  int closest_later = 0;
  for (int i = 0; i < count; ++i) {
    const Vec3 a = rd_vec3(d + off + to_index(i) * kMkmpRec);
    nn[i] = 1e300;
    for (int j = 0; j < count; ++j) {
      if (j == i) continue;
      const double dist = (a - rd_vec3(d + off + to_index(j) * kMkmpRec)).norm();
      if (dist < nn[i]) nn[i] = dist;
      if (dist > extent) extent = dist;
      if (j < i && dist < closest) {
        closest = dist;
        closest_later = i;
      }
    }
  }
  if (count < 2) return Status::kOk;
  if (extent > 0.0) {
    s = length_vs_extent(l, extent, kField, f::kOffMkmpHyper, rep);
    if (s != Status::kOk) return s;
  }
  if (closest < pl::kMinSeparationToLength * l) {
    return rep.fail(Status::kInvalidArgument, ModelProblem::kInputsTooClose, "mkmp.s",
                    off + to_index(closest_later) * kMkmpRec, pl::kMinSeparationToLength * l, closest, closest_later);
  }
  // Median nearest-neighbour distance (insertion sort of <= kMkmpReferenceCapacity values).
  for (int i = 1; i < count; ++i) {
    const double v = nn[i];
    int j = i - 1;
    for (; j >= 0 && nn[j] > v; --j) nn[j + 1] = nn[j];
    nn[j + 1] = v;
  }
  return length_vs_spacing(l, nn[count / 2], kField, f::kOffMkmpHyper, rep);
}

/// The M-KMP prior: offset a plausible base pose, gain entries bounded.
Status check_prior(const std::uint8_t* d, const Reporter& rep) noexcept {
  const Status s = base_pose(d, f::kOffPriorOffset, "mkmp.prior.offset", "mkmp.prior.offset", -1, rep);
  if (s != Status::kOk) return s;
  for (std::size_t i = 0; i < 9; ++i) {
    const std::size_t o = f::kOffPriorGain + 8 * i;
    const Status g = range(rd_f64(d + o), -pl::kMaxPriorGain, pl::kMaxPriorGain, "mkmp.prior.gain", o, -1, rep);
    if (g != Status::kOk) return g;
  }
  return Status::kOk;
}

/// Task metadata ranges (the consistency with the T-KMP span: check_task_consistency).
Status check_task_values(const std::uint8_t* d, const Reporter& rep) noexcept {
  Status s = range(rd_f64(d + f::kOffTask + 16), 0.0, pl::kMaxTimeSpan, "task.duration", f::kOffTask + 16, -1, rep);
  if (s == Status::kOk) s = ee_position(d, f::kOffPickPosition, "task.pick_position", -1, rep);
  if (s == Status::kOk) s = ee_position(d, f::kOffPlacePosition, "task.place_position", -1, rep);
  if (s == Status::kOk) {
    s = speed(rd_vec3(d + f::kOffContactVelocity).norm(), pl::kMaxEeSpeed, "task.contact_velocity",
              f::kOffContactVelocity, -1, rep);
  }
  if (s == Status::kOk) s = base_pose(d, f::kOffBaseAtPick, "task.base_at_pick", "task.base_at_pick", -1, rep);
  if (s == Status::kOk) s = base_pose(d, f::kOffBaseAtPlace, "task.base_at_place", "task.base_at_place", -1, rep);
  if (s == Status::kOk) {
    s = range(rd_f64(d + f::kOffArmMountX), -pl::kMaxArmMountX, pl::kMaxArmMountX, "task.arm_mount_x", f::kOffArmMountX,
              -1, rep);
  }
  if (s != Status::kOk) return s;
  const std::uint32_t k = rd_u32(d + f::kOffGmmComponents);
  if (k < pl::kMinGmmComponents || k > pl::kMaxGmmComponents) {
    return rep.fail(Status::kInvalidArgument, ModelProblem::kBadMetadata, "task.gmm_components", f::kOffGmmComponents,
                    k < pl::kMinGmmComponents ? pl::kMinGmmComponents : pl::kMaxGmmComponents, k);
  }
  return Status::kOk;
}

/// Where the header says the records are: the dimensions and counts it declares and the byte offset of each
/// reference set (the T-KMP records follow the header, the M-KMP records follow the T-KMP ones).
struct Layout {
  int t_in = 0, t_out = 0, t_count = 0;
  int m_in = 0, m_out = 0, m_count = 0;
  std::size_t t_off = 0, m_off = 0;
};

/// Framing and integrity: the frozen preamble (magic, length, declared file size), the trailing CRC-32 over the
/// declared size, then the format version.
Status check_framing(const std::uint8_t* d, std::size_t size, const Reporter& rep) noexcept {
  if (size >= 4) {
    for (std::size_t i = 0; i < 4; ++i) {
      if (d[i] != f::kMagic[i]) {
        return rep.fail(Status::kCorrupt, ModelProblem::kBadMagic, "header.magic", i, f::kMagic[i], d[i]);
      }
    }
  }
  if (size < f::kPreambleSize) {
    return rep.fail(Status::kTruncated, ModelProblem::kTruncated, "header.preamble", size,
                    static_cast<double>(f::kPreambleSize), static_cast<double>(size));
  }
  const std::uint32_t file_size = rd_u32(d + f::kOffFileSize);
  if (file_size < f::kPreambleSize + f::kCrcSize) {
    return rep.fail(Status::kCorrupt, ModelProblem::kBadFileSize, "header.file_size", f::kOffFileSize,
                    static_cast<double>(f::kPreambleSize + f::kCrcSize), file_size);
  }
  if (size < file_size) {
    return rep.fail(Status::kTruncated, ModelProblem::kTruncated, "file", size, file_size, static_cast<double>(size));
  }
  const std::uint32_t stored_crc = rd_u32(d + file_size - f::kCrcSize);
  const std::uint32_t crc = crc32(d, file_size - f::kCrcSize);
  if (crc != stored_crc) {
    return rep.fail(Status::kCorrupt, ModelProblem::kBadChecksum, "crc32", file_size - f::kCrcSize, stored_crc, crc);
  }
  const std::uint16_t version = rd_u16(d + f::kOffVersion);
  if (version != f::kVersion) {
    return rep.fail(Status::kVersionMismatch, ModelProblem::kUnsupportedVersion, "header.format_version",
                    f::kOffVersion, f::kVersion, version);
  }
  return Status::kOk;
}

/// The version-1 layout (framing already checked, so the declared file size is available): room for the whole
/// header, reserved fields zero, and the declared file size equal to the one the dimensions and counts imply. Fills
/// `lay` from the header.
Status check_layout(const std::uint8_t* d, Layout& lay, const Reporter& rep) noexcept {
  const std::uint32_t file_size = rd_u32(d + f::kOffFileSize);
  if (file_size < f::kHeaderSize + f::kCrcSize) {
    return rep.fail(Status::kCorrupt, ModelProblem::kBadFileSize, "header.file_size", f::kOffFileSize,
                    static_cast<double>(f::kHeaderSize + f::kCrcSize), file_size);
  }
  if (rd_u16(d + f::kOffReserved0) != 0) {
    return rep.fail(Status::kCorrupt, ModelProblem::kReservedNotZero, "header.reserved0", f::kOffReserved0, 0,
                    rd_u16(d + f::kOffReserved0));
  }
  if (rd_u32(d + f::kOffReserved1) != 0) {
    return rep.fail(Status::kCorrupt, ModelProblem::kReservedNotZero, "header.reserved1", f::kOffReserved1, 0,
                    rd_u32(d + f::kOffReserved1));
  }
  lay.t_in = rd_u16(d + f::kOffTkmpInputDim);
  lay.t_out = rd_u16(d + f::kOffTkmpOutputDim);
  lay.t_count = rd_u16(d + f::kOffTkmpCount);
  lay.m_in = rd_u16(d + f::kOffMkmpInputDim);
  lay.m_out = rd_u16(d + f::kOffMkmpOutputDim);
  lay.m_count = rd_u16(d + f::kOffMkmpCount);
  lay.t_off = f::kHeaderSize;
  lay.m_off = lay.t_off + 8 * to_index(lay.t_count) * f::record_reals(lay.t_in, lay.t_out);
  const std::size_t layout = f::file_size(lay.t_in, lay.t_out, lay.t_count, lay.m_in, lay.m_out, lay.m_count);
  if (layout != file_size) {
    return rep.fail(Status::kCorrupt, ModelProblem::kBadFileSize, "header.file_size", f::kOffFileSize,
                    static_cast<double>(layout), file_size);
  }
  return Status::kOk;
}

/// Sizes against this build (config.hpp): the four dimensions exactly, each count in [1, its capacity].
Status check_build_sizes(const Layout& lay, const Reporter& rep) noexcept {
  struct DimCheck {
    int found, expected;
    const char* field;
    std::size_t off;
  };
  const DimCheck dims[4] = {{lay.t_in, kTkmpInputDim, "tkmp.input_dim", f::kOffTkmpInputDim},
                            {lay.t_out, kTkmpOutputDim, "tkmp.output_dim", f::kOffTkmpOutputDim},
                            {lay.m_in, kMkmpInputDim, "mkmp.input_dim", f::kOffMkmpInputDim},
                            {lay.m_out, kMkmpOutputDim, "mkmp.output_dim", f::kOffMkmpOutputDim}};
  for (const auto& dc : dims) {
    if (dc.found != dc.expected) {
      return rep.fail(Status::kSizeMismatch, ModelProblem::kDimensionMismatch, dc.field, dc.off, dc.expected, dc.found);
    }
  }
  if (lay.t_count < 1 || lay.t_count > kTkmpReferenceCapacity) {
    return rep.fail(Status::kSizeMismatch, ModelProblem::kCountOutOfRange, "tkmp.count", f::kOffTkmpCount,
                    kTkmpReferenceCapacity, lay.t_count);
  }
  if (lay.m_count < 1 || lay.m_count > kMkmpReferenceCapacity) {
    return rep.fail(Status::kSizeMismatch, ModelProblem::kCountOutOfRange, "mkmp.count", f::kOffMkmpCount,
                    kMkmpReferenceCapacity, lay.m_count);
  }
  return Status::kOk;
}

/// The six hyper-parameters (T-KMP then M-KMP: length scale, lambda1, lambda2): finite, > 0, lambdas in their
/// plausible range. The length scales' range depends on the inputs: check_tkmp_values / check_mkmp_values.
Status check_hyper_params(const std::uint8_t* d, const Reporter& rep) noexcept {
  std::size_t bad = 0;
  if (!all_finite(d, f::kOffTkmpHyper, 6, bad)) {
    return rep.fail(Status::kInvalidArgument, ModelProblem::kNonFinite, "hyper", bad, 0, rd_f64(d + bad));
  }
  static constexpr const char* kHyperFields[6] = {"tkmp.hyper.length_scale", "tkmp.hyper.lambda1",
                                                  "tkmp.hyper.lambda2",      "mkmp.hyper.length_scale",
                                                  "mkmp.hyper.lambda1",      "mkmp.hyper.lambda2"};
  for (std::size_t i = 0; i < 6; ++i) {
    const std::size_t off = f::kOffTkmpHyper + 8 * i;
    const double v = rd_f64(d + off);
    if (!(v > 0.0)) {
      return rep.fail(Status::kInvalidArgument, ModelProblem::kBadHyperParameter, kHyperFields[i], off, 0, v);
    }
    if (i % 3 != 0 && !plausible::in_range(v, plausible::kMinLambda, plausible::kMaxLambda)) {
      return rep.fail(Status::kInvalidArgument, ModelProblem::kBadHyperParameter, kHyperFields[i], off,
                      v < plausible::kMinLambda ? plausible::kMinLambda : plausible::kMaxLambda, v);
    }
  }
  return Status::kOk;
}

/// The rest of the header's reals, the M-KMP prior then the task metadata, are finite (their ranges: check_prior,
/// check_task_values).
Status check_prior_and_task_finite(const std::uint8_t* d, const Reporter& rep) noexcept {
  std::size_t bad = 0;
  if (!all_finite(d, f::kOffPriorOffset, 12, bad)) {
    return rep.fail(Status::kInvalidArgument, ModelProblem::kNonFinite, "mkmp.prior", bad, 0, rd_f64(d + bad));
  }
  if (!all_finite(d, f::kOffTask, (f::kHeaderSize - f::kOffTask) / 8, bad)) {
    return rep.fail(Status::kInvalidArgument, ModelProblem::kNonFinite, "task", bad, 0, rd_f64(d + bad));
  }
  return Status::kOk;
}

/// The records of both reference sets, T-KMP (times strictly increasing) then M-KMP: finite, valid covariances.
Status check_reference_records(const std::uint8_t* d, const Layout& lay, const Reporter& rep) noexcept {
  const Status s = check_records<kTkmpInputDim, kTkmpOutputDim>(d, lay.t_off, lay.t_count, true, "tkmp.s", "tkmp.mu",
                                                                "tkmp.sigma", rep);
  if (s != Status::kOk) return s;
  return check_records<kMkmpInputDim, kMkmpOutputDim>(d, lay.m_off, lay.m_count, false, "mkmp.s", "mkmp.mu",
                                                      "mkmp.sigma", rep);
}

/// Task metadata must describe this reference: pick before place, both inside the T-KMP span; a positive duration;
/// at least one demonstration.
Status check_task_consistency(const std::uint8_t* d, const Layout& lay, const Reporter& rep) noexcept {
  const double t_first = rd_f64(d + lay.t_off);
  const double t_last = rd_f64(d + lay.t_off + 8 * to_index(lay.t_count - 1) * f::record_reals(lay.t_in, lay.t_out));
  const double t_pick = rd_f64(d + f::kOffTask), t_place = rd_f64(d + f::kOffTask + 8);
  const double duration = rd_f64(d + f::kOffTask + 16);
  if (!(t_pick >= t_first && t_pick <= t_last)) {
    return rep.fail(Status::kInvalidArgument, ModelProblem::kBadMetadata, "task.t_pick", f::kOffTask, t_first, t_pick);
  }
  if (!(t_place > t_pick && t_place <= t_last)) {
    return rep.fail(Status::kInvalidArgument, ModelProblem::kBadMetadata, "task.t_place", f::kOffTask + 8, t_pick,
                    t_place);
  }
  if (!(duration > 0.0)) {
    return rep.fail(Status::kInvalidArgument, ModelProblem::kBadMetadata, "task.duration", f::kOffTask + 16, 0,
                    duration);
  }
  if (rd_u32(d + f::kOffDemoCount) < 1) {
    return rep.fail(Status::kInvalidArgument, ModelProblem::kBadMetadata, "task.demo_count", f::kOffDemoCount, 1, 0);
  }
  return Status::kOk;
}

kmp::KmpHyperParams decode_hyper(const std::uint8_t* p) noexcept {
  kmp::KmpHyperParams h;
  h.length_scale = rd_f64(p);
  h.lambda1 = rd_f64(p + 8);
  h.lambda2 = rd_f64(p + 16);
  return h;
}

/// Decodes a fully validated file into `out`.
void decode_image(const std::uint8_t* d, const Layout& lay, ModelImage& out) noexcept {
  out.tkmp_hyper = decode_hyper(d + f::kOffTkmpHyper);
  out.mkmp_hyper = decode_hyper(d + f::kOffMkmpHyper);
  decode_records(d, lay.t_off, lay.t_count, out.tkmp);
  decode_records(d, lay.m_off, lay.m_count, out.mkmp);
  out.mkmp_prior.offset = rd_vec3(d + f::kOffPriorOffset);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.mkmp_prior.gain(r, c) = rd_f64(d + f::kOffPriorGain + 8 * (3 * r + c));
  }
  TaskMetadata& tm = out.task;
  tm.t_pick = rd_f64(d + f::kOffTask);
  tm.t_place = rd_f64(d + f::kOffTask + 8);
  tm.duration = rd_f64(d + f::kOffTask + 16);
  tm.pick_position = rd_vec3(d + f::kOffPickPosition);
  tm.place_position = rd_vec3(d + f::kOffPlacePosition);
  tm.contact_velocity = rd_vec3(d + f::kOffContactVelocity);
  tm.base_at_pick = rd_vec3(d + f::kOffBaseAtPick);
  tm.base_at_place = rd_vec3(d + f::kOffBaseAtPlace);
  tm.arm_mount_x = rd_f64(d + f::kOffArmMountX);
  tm.demo_count = rd_u32(d + f::kOffDemoCount);
  tm.gmm_components = rd_u32(d + f::kOffGmmComponents);
}

}  // namespace

Status parse_model(const std::uint8_t* data, std::size_t size, ModelImage& out, ModelError* err) noexcept {
  const Reporter rep{err};
  if (err) *err = ModelError{};
  if (data == nullptr) return rep.fail(Status::kInvalidArgument, ModelProblem::kNullInput, "data", 0);
  // Every step validates straight from the bytes and reports the first failure; `out` is written only after all pass.
  Layout layout;
  Status s = check_framing(data, size, rep);
  if (s == Status::kOk) s = check_layout(data, layout, rep);
  if (s == Status::kOk) s = check_build_sizes(layout, rep);
  if (s == Status::kOk) s = check_hyper_params(data, rep);
  if (s == Status::kOk) s = check_prior_and_task_finite(data, rep);
  if (s == Status::kOk) s = check_reference_records(data, layout, rep);
  if (s == Status::kOk) s = check_tkmp_values(data, layout.t_off, layout.t_count, rep);
  if (s == Status::kOk) s = check_mkmp_values(data, layout.m_off, layout.m_count, rep);
  if (s == Status::kOk) s = check_prior(data, rep);
  if (s == Status::kOk) s = check_task_consistency(data, layout, rep);
  if (s == Status::kOk) s = check_task_values(data, rep);
  if (s != Status::kOk) return s;
  decode_image(data, layout, out);
  return Status::kOk;
}

}  // namespace wbl::model
