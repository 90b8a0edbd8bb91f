#pragma once
/// @file test_pch.hpp
/// The precompiled header of the test targets (tests/CMakeLists.txt, WBL_TEST_PCH): what nearly every test file
/// parses, compiled once per build tree instead of once per test file. The Eigen hook comes first, as everywhere
/// (firmware/include/wbl/eigen_hook.hpp: the project's eigen_assert must be defined before any Eigen header); the
/// targets that use this header do not force-include the hook themselves (property WBL_EIGEN_HOOK_IN_PCH).
#include "wbl/eigen_hook.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>
