# Finds the Debian 12 packages the project is built from. A missing package stops
# the configure step and names the apt package that provides it.
include_guard(GLOBAL)
find_package(PkgConfig QUIET)

function(ho2_require found what apt_package)
  if(NOT ${found})
    message(FATAL_ERROR "${what} was not found. Install it with:\n  sudo apt-get install ${apt_package}\n"
                        "(./ho2.sh does this for you).")
  endif()
endfunction()

find_package(Eigen3 3.4 QUIET NO_MODULE)
ho2_require(Eigen3_FOUND "Eigen 3.4" libeigen3-dev)

find_package(Boost 1.74 QUIET COMPONENTS filesystem)
ho2_require(Boost_FOUND "Boost 1.74 (Boost.DLL, Boost.Filesystem)" "libboost-dev libboost-filesystem-dev")

find_package(tomlplusplus 3.3 QUIET)
if(NOT tomlplusplus_FOUND AND PkgConfig_FOUND)
  pkg_check_modules(TOMLPP QUIET IMPORTED_TARGET tomlplusplus>=3.3)
  if(TOMLPP_FOUND)
    add_library(tomlplusplus::tomlplusplus ALIAS PkgConfig::TOMLPP)
    set(tomlplusplus_FOUND TRUE)
  endif()
endif()
ho2_require(tomlplusplus_FOUND "toml++ 3.3" libtomlplusplus-dev)

find_package(nlohmann_json 3.11 QUIET)
ho2_require(nlohmann_json_FOUND "nlohmann-json 3.11" nlohmann-json3-dev)

find_package(OpenMP QUIET COMPONENTS CXX)
ho2_require(OpenMP_CXX_FOUND "OpenMP for C++ (libgomp)" libgomp1)

find_package(Threads REQUIRED)

# Distributed runs (runner.distributed = "mpi", docs/distributed.md): any MPI with the
# MPI-3 matched probe; Debian's is Open MPI 4.1. HO2_MPI=OFF builds without it.
option(HO2_MPI "build distributed training over MPI" ON)
if(HO2_MPI AND NOT HO2_PACKAGE_CONSUMER)
  # The C API from C++ (the project enables no C compiler), without the removed C++ bindings.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI 3.0 QUIET COMPONENTS CXX)
  ho2_require(MPI_CXX_FOUND "MPI (distributed training; HO2_MPI=OFF builds without it)" "libopenmpi-dev openmpi-bin")
endif()

# Needed by the project's own programs, tests and physics plugins (not by an
# out-of-tree plugin built against the installed package).
if(NOT HO2_PACKAGE_CONSUMER)
  find_package(CLI11 2.1 QUIET)
  ho2_require(CLI11_FOUND "CLI11 (command-line parsing for the ho2 program)" libcli11-dev)
  # PNG frames of `ho2 video` (the library MuJoCo itself depends on).
  find_path(HO2_LODEPNG_INCLUDE_DIR lodepng.h)
  find_library(HO2_LODEPNG_LIBRARY lodepng)
  if(HO2_LODEPNG_INCLUDE_DIR AND HO2_LODEPNG_LIBRARY)
    set(HO2_LODEPNG_FOUND TRUE)
  endif()
  ho2_require(HO2_LODEPNG_FOUND "lodepng (PNG frames of ho2 video)" liblodepng-dev)
  find_package(doctest 2.4 QUIET)
  ho2_require(doctest_FOUND "doctest (unit tests)" doctest-dev)
  find_package(mujoco 2.2 QUIET)
  ho2_require(mujoco_FOUND "MuJoCo 2.2.2" libmujoco-dev)
  # Debian's libmujoco-dev lists /usr/include/libqhull_r/ (package libqhull-dev) in
  # mujoco::mujoco's include path although no MuJoCo header includes it; a missing
  # folder there stops the generate step, so folders that do not exist are dropped.
  get_target_property(mujoco_include_dirs mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(mujoco_existing_include_dirs "")
  foreach(dir ${mujoco_include_dirs})
    if(EXISTS "${dir}")
      list(APPEND mujoco_existing_include_dirs "${dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${mujoco_existing_include_dirs}")
  find_package(Bullet 3.24 QUIET)
  ho2_require(BULLET_FOUND "Bullet 3.24" libbullet-dev)
  # Offscreen rendering of the MuJoCo tasks: EGL (glvnd) with Mesa's llvmpipe when
  # no GPU is there; libOpenGL is the GL that MuJoCo's own loader finds in-process.
  find_package(OpenGL QUIET COMPONENTS EGL OpenGL)
  ho2_require(OpenGL_EGL_FOUND "EGL (offscreen rendering)" "libegl-dev libegl-mesa0 libgl1-mesa-dri")
  ho2_require(OpenGL_OpenGL_FOUND "OpenGL (offscreen rendering)" "libgl-dev libgl1-mesa-dri")
endif()
