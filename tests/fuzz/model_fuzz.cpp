// libFuzzer harness of the model-file parser (firmware/src/model). Before parsing, the input is fixed up so that a
// mutation reaches the content checks instead of stopping at the CRC: a declared file size outside [16, input size]
// is set to the input size, and the trailing CRC is recomputed. Oracle:
//   refused  -> a named problem and field, and the output image untouched (byte pattern compared);
//   accepted -> every decoded real finite, and the writer re-encodes the image to the same bytes (the two
//               informational capacity fields aside): the parser accepts nothing it cannot represent exactly.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "wbl/learning/model_writer.hpp"
#include "wbl/model/crc32.hpp"
#include "wbl/model/model.hpp"
#include "wbl/model/model_format.hpp"

namespace {
namespace f = wbl::model::format;

[[noreturn]] void violated(const char* why) {
  std::fprintf(stderr, "model parser oracle violated: %s\n", why);
  std::abort();
}
std::uint32_t rd_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
void wr_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
template <typename M>
bool finite(const M& m) {
  for (int i = 0; i < m.size(); ++i) {
    if (!std::isfinite(m.data()[i])) return false;
  }
  return true;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> b(data, data + size);
  if (b.size() >= f::kPreambleSize + f::kCrcSize && b.size() <= UINT32_MAX) {
    std::uint32_t declared = rd_u32(b.data() + f::kOffFileSize);
    if (declared < f::kPreambleSize + f::kCrcSize || declared > b.size()) {
      declared = static_cast<std::uint32_t>(b.size());
      wr_u32(b.data() + f::kOffFileSize, declared);
    }
    wr_u32(b.data() + declared - f::kCrcSize, wbl::model::crc32(b.data(), declared - f::kCrcSize));
  }
  static auto* img = static_cast<wbl::model::ModelImage*>(std::malloc(sizeof(wbl::model::ModelImage)));
  static auto* pattern = static_cast<unsigned char*>(std::malloc(sizeof(wbl::model::ModelImage)));
  std::memset(img, 0xA5, sizeof(wbl::model::ModelImage));  // raw bytes: "untouched" is a memcmp
  std::memset(pattern, 0xA5, sizeof(wbl::model::ModelImage));
  wbl::model::ModelError err;
  const wbl::Status st = wbl::model::parse_model(b.data(), b.size(), *img, &err);
  if (st != wbl::Status::kOk) {
    if (err.problem == wbl::model::ModelProblem::kNone) violated("refused without a problem");
    if (err.field == nullptr || err.field[0] == '\0') violated("refused without a field");
    if (std::memcmp(img, pattern, sizeof(wbl::model::ModelImage)) != 0) violated("refused but wrote the image");
    return 0;
  }
  if (err.problem != wbl::model::ModelProblem::kNone) violated("accepted with a problem");
  for (int n = 0; n < img->tkmp.count; ++n) {
    const auto& p = img->tkmp.points[static_cast<std::size_t>(n)];
    if (!finite(p.s) || !finite(p.mu) || !finite(p.sigma)) violated("accepted a non-finite T-KMP record");
  }
  for (int n = 0; n < img->mkmp.count; ++n) {
    const auto& p = img->mkmp.points[static_cast<std::size_t>(n)];
    if (!finite(p.s) || !finite(p.mu) || !finite(p.sigma)) violated("accepted a non-finite M-KMP record");
  }
  const std::vector<std::uint8_t> again = wbl::learning::encode_model(*img);
  const std::size_t declared = rd_u32(b.data() + f::kOffFileSize);
  if (again.size() != declared) violated("re-encoded size differs");
  for (std::size_t i = 0; i < declared; ++i) {
    const bool capacity = (i >= f::kOffTkmpCapacity && i < f::kOffTkmpCapacity + 2) ||
                          (i >= f::kOffMkmpCapacity && i < f::kOffMkmpCapacity + 2);
    const bool crc = i >= declared - f::kCrcSize;  // differs when a capacity byte does
    if (!capacity && !crc && again[i] != b[i]) violated("re-encoded bytes differ");
  }
  return 0;
}
