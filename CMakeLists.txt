cmake_minimum_required(VERSION 3.18)
project(Catena VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "Hybrid direct/iterative multibody dynamics on Trilinos")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "build type" FORCE)
endif()
# Portable by default: every compile option a consumer must share (the
# Eigen alignment that -march=native changes) travels in the exported
# targets, so an outside project built with default flags is ABI-safe either way.
option(CATENA_NATIVE "tune the small 6x6 kernels for this CPU (-march=native); consumers inherit the flag" OFF)
option(BUILD_SHARED_LIBS "build Catena's libraries shared (OFF: static)" ON)
option(CATENA_BUILD_TESTS "build the unit and regression tests" ON)
option(CATENA_BUILD_BENCH "build the benchmarks in bench/" ON)
option(CATENA_BUILD_EXAMPLES "build examples/ in the tree (CTest also builds them against an install)" ON)
option(CATENA_PEERS "build bench/peers: the benchmark against MuJoCo, Simbody, DART, KDL, Bullet" OFF)
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(catena_checks_default ON)
else()
  set(catena_checks_default OFF)
endif()
option(CATENA_CHECKS "check internal invariants at each evaluation (CATENA_ASSERT in Spatial_Assert.hpp; on in Debug builds and the sanitizer job)" ${catena_checks_default})
option(CATENA_FUZZ "build tests/fuzz's libFuzzer target catena-fuzz-deck (clang++; scripts/run-fuzz.sh)" OFF)
# CATENA_SANITIZE=address,undefined: Catena's targets under ASan/UBSan (docs/reliability.md)
include(cmake/CatenaSanitize.cmake)

include(GNUInstallDirs)
add_compile_options(-Wall -Wextra -Wno-unused-parameter $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# the installed driver and libraries find each other relative to themselves
file(RELATIVE_PATH CATENA_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/${CATENA_BIN_TO_LIB}")

# Dependencies: Debian packages only (scripts/install-deps.sh). The same
# list is found again for consumers by cmake/CatenaConfig.cmake.in.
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
set_target_properties(catena_teuchos PROPERTIES EXPORT_NAME teuchos)
target_include_directories(catena_teuchos SYSTEM INTERFACE ${Teuchos_INCLUDE_DIRS} ${Teuchos_TPL_INCLUDE_DIRS})
target_link_libraries(catena_teuchos INTERFACE ${Teuchos_LIBRARIES} ${Teuchos_TPL_LIBRARIES} MPI::MPI_CXX)

# <catena/version.hpp> and <catena/catena.hpp>, generated; installed beside
# the packages' headers in include/catena.
set(CATENA_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(cmake/version.hpp.in ${CATENA_GENERATED_INCLUDE}/catena/version.hpp @ONLY)

# catena_package_target(TARGET NAME): one of Catena's libraries, exported as
# Catena::NAME, its headers installed in include/catena.
set_property(GLOBAL PROPERTY CATENA_EXPORTED catena_teuchos)
#   PRIVATE_HEADERS h...: headers of the package's own sources only, not installed.
function(catena_package_target target export_name)
  cmake_parse_arguments(arg "" "" "PRIVATE_HEADERS" ${ARGN})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_property(GLOBAL APPEND PROPERTY CATENA_EXPORTED ${target})
  file(GLOB headers ${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp)
  foreach(private ${arg_PRIVATE_HEADERS})
    list(REMOVE_ITEM headers ${CMAKE_CURRENT_SOURCE_DIR}/src/${private})
  endforeach()
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/catena)
  # in the build tree, <catena/NAME.hpp> forwards to the source (for
  # add_subdirectory users and the in-tree examples)
  foreach(header ${headers})
    get_filename_component(name ${header} NAME)
    set(forward ${CATENA_GENERATED_INCLUDE}/catena/${name})
    if(NOT EXISTS ${forward})
      file(WRITE ${forward} "#include \"${header}\"\n")
    endif()
  endforeach()
  target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${CATENA_GENERATED_INCLUDE}>)
  get_target_property(type ${target} TYPE)
  if(CATENA_CHECKS AND NOT type STREQUAL "INTERFACE_LIBRARY")
    target_compile_definitions(${target} PRIVATE CATENA_CHECKS)
  endif()
endfunction()

if(CATENA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # waiting ranks yield their core: the 3- and 4-rank tests run on 2 cores
  set(CATENA_MPIEXEC ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe --mca mpi_yield_when_idle 1)
endif()

# Layering: spatial <- model <- dynamics <- cutjoint, decks, results
#           <- component (the facade, Thyra, Pike) <- driver.
foreach(dir spatial model dynamics cutjoint decks results component)
  add_subdirectory(packages/${dir})
endforeach()

# Catena::catena: every package
add_library(catena_all INTERFACE)
set_target_properties(catena_all PROPERTIES EXPORT_NAME catena)
target_link_libraries(catena_all INTERFACE catena_component catena_decks catena_results catena_cutjoint
                                           catena_dynamics catena_model catena_spatial)
target_include_directories(catena_all INTERFACE $<BUILD_INTERFACE:${CATENA_GENERATED_INCLUDE}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(Catena::catena ALIAS catena_all)

add_subdirectory(src)
foreach(dir examples tests bench)
  if((dir STREQUAL "tests" AND NOT CATENA_BUILD_TESTS) OR (dir STREQUAL "bench" AND NOT CATENA_BUILD_BENCH)
     OR (dir STREQUAL "examples" AND NOT CATENA_BUILD_EXAMPLES))
    continue()
  endif()
  add_subdirectory(${dir})
endforeach()
if(CATENA_BUILD_TESTS OR CATENA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The installed package: lib/cmake/Catena/CatenaConfig.cmake and
# CatenaConfigVersion.cmake, relocatable.
include(CMakePackageConfigHelpers)
get_property(CATENA_EXPORTED GLOBAL PROPERTY CATENA_EXPORTED)
install(TARGETS ${CATENA_EXPORTED} catena_all EXPORT CatenaTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CATENA_GENERATED_INCLUDE}/catena/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/catena)
set(CATENA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Catena)
install(EXPORT CatenaTargets NAMESPACE Catena:: DESTINATION ${CATENA_CMAKE_DIR})
configure_package_config_file(cmake/CatenaConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/CatenaConfig.cmake
                              INSTALL_DESTINATION ${CATENA_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/CatenaConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/CatenaConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/CatenaConfigVersion.cmake
        DESTINATION ${CATENA_CMAKE_DIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY input-decks/ DESTINATION ${CMAKE_INSTALL_DATADIR}/catena/input-decks)
