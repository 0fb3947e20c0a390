#pragma once
// HO2_BUILD_FINGERPRINT: the BuildFingerprint (ho2/abi.hpp) of the translation unit
// it is expanded in, a constant expression computed from that TU's compiler,
// standard library and Eigen macros. HO2_PLUGIN_MANIFEST expands it in the plugin,
// plugin_loader.cpp in libho2.so; the loader refuses a plugin whose fingerprint
// differs. A macro, not an inline function, because its value deliberately depends
// on the compile flags of the TU that uses it.
#include <string>
#include <type_traits>
#include <vector>
#include <version>

#include "ho2/abi.hpp"
#include "ho2/ad/tape.hpp"  // ho2::Matrix (and Eigen/Core: its configuration macros)

#if defined(__clang__)
#define HO2_DETAIL_COMPILER_FAMILY ::ho2::CompilerFamily::Clang
#define HO2_DETAIL_COMPILER_MAJOR __clang_major__
#elif defined(__GNUC__)
#define HO2_DETAIL_COMPILER_FAMILY ::ho2::CompilerFamily::Gcc
#define HO2_DETAIL_COMPILER_MAJOR __GNUC__
#else
#define HO2_DETAIL_COMPILER_FAMILY ::ho2::CompilerFamily::Other
#define HO2_DETAIL_COMPILER_MAJOR 0
#endif

#if defined(__GLIBCXX__)
#define HO2_DETAIL_STD_LIBRARY ::ho2::StdLibrary::Libstdcxx
#elif defined(_LIBCPP_VERSION)
#define HO2_DETAIL_STD_LIBRARY ::ho2::StdLibrary::Libcxx
#else
#define HO2_DETAIL_STD_LIBRARY ::ho2::StdLibrary::Other
#endif

#if defined(_GLIBCXX_USE_CXX11_ABI)
#define HO2_DETAIL_CXX11_ABI _GLIBCXX_USE_CXX11_ABI
#else
#define HO2_DETAIL_CXX11_ABI ::ho2::kNotApplicable
#endif

#if defined(EIGEN_DEFAULT_TO_ROW_MAJOR)
#define HO2_DETAIL_EIGEN_ROW_MAJOR 1
#else
#define HO2_DETAIL_EIGEN_ROW_MAJOR 0
#endif

#define HO2_BUILD_FINGERPRINT                                                                      \
  (::ho2::BuildFingerprint{                                                                        \
      HO2_DETAIL_COMPILER_FAMILY,                                                                  \
      static_cast<std::uint32_t>(HO2_DETAIL_COMPILER_MAJOR),                                       \
      HO2_DETAIL_STD_LIBRARY,                                                                      \
      static_cast<std::uint32_t>(HO2_DETAIL_CXX11_ABI),                                            \
      static_cast<std::uint32_t>(EIGEN_WORLD_VERSION * 10000 + EIGEN_MAJOR_VERSION * 100 +         \
                                 EIGEN_MINOR_VERSION),                                             \
      static_cast<std::uint32_t>(EIGEN_MAX_ALIGN_BYTES),                                           \
      static_cast<std::uint32_t>(EIGEN_MAX_STATIC_ALIGN_BYTES),                                    \
      static_cast<std::uint32_t>(EIGEN_MALLOC_ALREADY_ALIGNED),                                    \
      static_cast<std::uint32_t>(sizeof(::Eigen::Index)),                                          \
      static_cast<std::uint32_t>(HO2_DETAIL_EIGEN_ROW_MAJOR),                                      \
      static_cast<std::uint32_t>(sizeof(::ho2::Matrix::Scalar)),                                   \
      static_cast<std::uint32_t>(std::is_same_v<::ho2::Matrix::Scalar, float>),                    \
      static_cast<std::uint32_t>(sizeof(std::string)),                                             \
      static_cast<std::uint32_t>(sizeof(std::vector<int>))})
