// The project's two KMPs, instantiated once so the firmware symbol gate sees the real code (kmp.hpp declares them
// extern). Other sizes (tests, benchmarks) instantiate implicitly from the header.
#include <type_traits>

#include "wbl/kmp/kmp.hpp"

namespace wbl::kmp {

template class Kmp<kTkmpInputDim, kTkmpOutputDim, kTkmpReferenceCapacity, kTkmpViaCapacity, kTkmpDerivPairs>;
template class Kmp<kMkmpInputDim, kMkmpOutputDim, kMkmpReferenceCapacity, kMkmpViaCapacity, 0>;

// Static storage without __cxa_atexit needs trivially destructible objects.
static_assert(std::is_trivially_destructible_v<Tkmp>);
static_assert(std::is_trivially_destructible_v<Mkmp>);

}  // namespace wbl::kmp
