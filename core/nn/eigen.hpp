#pragma once
// Eigen's core, for every imbrt file that uses Eigen: include this before any
// other Eigen header, so that Eigen's core is always first read here.
// Eigen is third-party: GCC still reports warnings inside its templates once
// they are inlined into our code (-Waggressive-loop-optimizations in
// general_matrix_vector_product for bench-sized products, -Wmaybe-uninitialized
// in its AVX-512 packet code when built with -march=native). They are
// silenced here, for Eigen's own lines only; our code keeps every warning.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Waggressive-loop-optimizations"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Core>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
