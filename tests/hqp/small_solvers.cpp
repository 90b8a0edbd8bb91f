/// @file small_solvers.cpp
/// The explicit instantiations declared in small_solvers.hpp.
#include "small_solvers.hpp"

namespace wbl::hqp {

template class Solver<2, 1, 1>;
template class Solver<2, 2>;
template class Solver<3, 1, 1>;
template class Solver<3, 1, 2>;
template class Solver<3, 3>;

}  // namespace wbl::hqp
