# Subchain dynamics: the O(n) recursion, the O(n^3) reference, energies,
# time integration. No MPI, Tpetra or HDF5.
add_library(catena_dynamics
  src/Dynamics_BodyKinematics.cpp
  src/Dynamics_SubchainData.cpp
  src/Dynamics_Recursive.cpp
  src/Dynamics_RelativePoses.cpp
  src/Dynamics_PathState.cpp
  src/Dynamics_MassMatrix.cpp
  src/Dynamics_CutSystem.cpp
  src/Dynamics_LoopJoint.cpp
  src/Dynamics_LoopProjection.cpp
  src/Dynamics_HybridPlan.cpp
  src/Dynamics_HybridSteps.cpp
  src/Dynamics_HybridReference.cpp
  src/Dynamics_Hybrid.cpp
  src/Dynamics_HybridBaseFrame.cpp
  src/Dynamics_HybridDistributed.cpp
  src/Dynamics_StatePartition.cpp
  src/Dynamics_Integrator.cpp)
catena_package_target(catena_dynamics dynamics PRIVATE_HEADERS Dynamics_HybridHandles.hpp)
target_link_libraries(catena_dynamics PUBLIC catena_model Boost::boost)

if(CATENA_BUILD_TESTS)
  add_executable(dynamics_test
    test/Dynamics_Recursive_test.cpp
    test/Dynamics_PathState_test.cpp
    test/Dynamics_MassMatrix_test.cpp
    test/Dynamics_Hybrid_test.cpp
    test/Dynamics_HybridPlan_test.cpp
    test/Dynamics_ClosedLoop_test.cpp
    test/Dynamics_Integrator_test.cpp)
  target_link_libraries(dynamics_test PRIVATE catena_dynamics catena_test_support GTest::gtest_main)
  gtest_discover_tests(dynamics_test PROPERTIES LABELS unit)
  catena_sanitize_tests(GTEST dynamics_test)
endif()
