#pragma once
// Eigen/Core for the framework's sources. GCC 12's AVX-512 intrinsics self-initialise
// "undefined" vectors, which its -Wmaybe-uninitialized and -Wuninitialized report
// inside every vectorised Eigen kernel (GCC PR 105593). The pragma covers the
// intrinsic headers' lines, so it must wrap Eigen's first include.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <Eigen/Core>
#pragma GCC diagnostic pop
#else
#include <Eigen/Core>
#endif
