# Spatial algebra: 6x6 shift operator, rotations, many sines at once.
# Header-only: Eigen, and glibc's vector math library for Spatial_SinCos.hpp.
add_library(catena_spatial INTERFACE)
target_include_directories(catena_spatial INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_library(CATENA_MVEC mvec)
target_link_libraries(catena_spatial INTERFACE Eigen3::Eigen $<$<BOOL:${CATENA_MVEC}>:${CATENA_MVEC}>)

if(CATENA_BUILD_TESTS)
  add_executable(spatial_test test/Spatial_test.cpp)
  target_link_libraries(spatial_test PRIVATE catena_spatial GTest::gtest_main)
  gtest_discover_tests(spatial_test PROPERTIES LABELS unit)
endif()
