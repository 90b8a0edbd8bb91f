#pragma once
/// @file small_solvers.hpp
/// The small Solver instances of the hand-derived HQP tests (2-3 variables, 1-2 levels), declared here and
/// instantiated once in small_solvers.cpp: each instance of the solver template costs several seconds of compile,
/// and hqp_solver_test and hqp_rows_test share most of them. Include this before using one of these sizes.
#include "wbl/hqp/hqp.hpp"

namespace wbl::hqp {

extern template class Solver<2, 1, 1>;
extern template class Solver<2, 2>;
extern template class Solver<3, 1, 1>;
extern template class Solver<3, 1, 2>;
extern template class Solver<3, 3>;

}  // namespace wbl::hqp
