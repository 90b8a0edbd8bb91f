// Writes the model-parser fuzz seeds (tests/fuzz/corpus/model/*.wblm): small valid, plausible models (random_model
// of the learning tests), so mutations start next to every content check. Regenerate:
//   g++ -std=c++20 -Ifirmware/include -Ihal/include -Itools/learning/include -Itools/demos/include -Isim/io/include \
//       -Itests/learning -isystem /usr/include/eigen3 tests/fuzz/write_model_seeds.cpp tools/learning/src/model_writer.cpp \
//       sim/io/src/file_io.cpp firmware/src/model/*.cpp -o /tmp/seeds && /tmp/seeds tests/fuzz/corpus/model
#include <cstdio>
#include <string>

#include "model_test_util.hpp"
#include "wbl/learning/model_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  struct Seed {
    const char* name;
    std::uint64_t seed;
    int t_count, m_count;
  };
  for (const Seed s : {Seed{"small", 1, 12, 5}, Seed{"two_mkmp", 2, 12, 2}, Seed{"medium", 3, 20, 8}}) {
    const auto bytes = wbl::learning::encode_model(*wbl::test::random_model(s.seed, s.t_count, s.m_count));
    std::string err;
    if (!wbl::learning::write_bytes(std::string(argv[1]) + "/" + s.name + ".wblm", bytes, &err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 1;
    }
  }
  return 0;
}
