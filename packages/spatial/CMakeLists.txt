# Spatial algebra: 6x6 shift operator, rotations, many sines at once.
# Header-only: Eigen, and glibc's vector math library for Spatial_SinCos.hpp.
add_library(catena_spatial INTERFACE)
catena_package_target(catena_spatial spatial PRIVATE_HEADERS Spatial_Assert.hpp)
if(CATENA_NATIVE)
  # travels with every target that uses the 6x6 kernels, consumers' too: the
  # Eigen types' alignment must be the same on both sides of a call
  target_compile_options(catena_spatial INTERFACE -march=native)
endif()
find_library(CATENA_MVEC mvec)
target_link_libraries(catena_spatial INTERFACE Eigen3::Eigen $<$<BOOL:${CATENA_MVEC}>:${CATENA_MVEC}>)
# a sanitized build: every consumer (an installed one too) links the runtime
catena_sanitize_link_interface(catena_spatial)

if(CATENA_BUILD_TESTS)
  add_executable(spatial_test test/Spatial_test.cpp)
  target_link_libraries(spatial_test PRIVATE catena_spatial GTest::gtest_main)
  gtest_discover_tests(spatial_test PROPERTIES LABELS unit)
  catena_sanitize_tests(GTEST spatial_test)
endif()
