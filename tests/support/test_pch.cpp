// The translation unit that carries the test precompiled header (test_pch.hpp) for the test targets that reuse it
// (tests/CMakeLists.txt); it has no code of its own.
