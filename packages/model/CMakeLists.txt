# Model and topology: bodies, joints, loads. No MPI, Tpetra or HDF5.
add_library(catena_model src/Model_Joint.cpp src/Model_Loads.cpp src/Model_Model.cpp src/Model_CutSet.cpp src/Model_PlanarLoops.cpp
            src/Model_Text.cpp)
catena_package_target(catena_model model)
target_link_libraries(catena_model PUBLIC catena_spatial PRIVATE Boost::boost)

if(CATENA_BUILD_TESTS)
  add_executable(model_test test/Model_Joint_test.cpp test/Model_Model_test.cpp test/Model_PlanarLoops_test.cpp)
  target_link_libraries(model_test PRIVATE catena_model GTest::gtest_main)
  gtest_discover_tests(model_test PROPERTIES LABELS unit)
  catena_sanitize_tests(GTEST model_test)
endif()
