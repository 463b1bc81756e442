# Results output: time histories and the model description in one HDF5 file
# (Debian's Open MPI build of HDF5, used serially through the sec2 driver).
# HDF5 stays private: the public headers have no HDF5 types.
add_library(catena_results src/Results_Writer.cpp src/Results_Reader.cpp src/Results_Hdf5.cpp src/Results_Xdmf.cpp)
catena_package_target(catena_results results PRIVATE_HEADERS Results_Hdf5.hpp)
target_include_directories(catena_results SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(catena_results PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(catena_results PUBLIC catena_model PRIVATE ${HDF5_LIBRARIES} MPI::MPI_CXX)

if(CATENA_BUILD_TESTS)
  add_executable(results_test test/Results_Writer_test.cpp)
  # the test also opens files with the HDF5 C API to check what other tools see
  target_include_directories(results_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(results_test PRIVATE catena_results ${HDF5_LIBRARIES} MPI::MPI_C GTest::gtest_main)
  gtest_discover_tests(results_test PROPERTIES LABELS unit)
  catena_sanitize_tests(GTEST results_test)
endif()
