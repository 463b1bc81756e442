cmake_minimum_required(VERSION 3.18)
project(Catena VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "build type" FORCE)
endif()
option(CATENA_NATIVE "tune the small 6x6 kernels for this CPU (-march=native)" ON)
option(CATENA_BUILD_TESTS "build the unit and regression tests" ON)
option(CATENA_BUILD_BENCH "build the benchmarks in bench/" ON)
option(CATENA_PEERS "build bench/peers: the benchmark against MuJoCo, Simbody, DART, KDL, Bullet" OFF)

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-maybe-uninitialized)
if(CATENA_NATIVE)
  add_compile_options(-march=native)
endif()

# Dependencies: Debian packages only (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Teuchos REQUIRED)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(WARNING "HDF5 is not the MPI build: install libhdf5-openmpi-dev")
endif()

# The Debian python3 (with python3-h5py, python3-matplotlib) for plots and
# the end-to-end tests, even where another python3 comes first on PATH.
find_program(CATENA_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CATENA_PYTHON)
  find_program(CATENA_PYTHON NAMES python3 REQUIRED)
endif()

# Teuchos as one imported target, so packages name it like any other.
add_library(catena_teuchos INTERFACE)
target_include_directories(catena_teuchos SYSTEM INTERFACE ${Teuchos_INCLUDE_DIRS} ${Teuchos_TPL_INCLUDE_DIRS})
target_link_libraries(catena_teuchos INTERFACE ${Teuchos_LIBRARIES} ${Teuchos_TPL_LIBRARIES} MPI::MPI_CXX)

if(CATENA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(CATENA_MPIEXEC ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)
endif()

# Layering: spatial <- model <- dynamics <- decks, results <- driver.
foreach(dir packages/spatial packages/model packages/dynamics packages/cutjoint packages/decks packages/results
            src examples tests bench)
  if(dir STREQUAL "tests" AND NOT CATENA_BUILD_TESTS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
