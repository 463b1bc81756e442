# Cut-joint system: Gamma F_c = Psi on Tpetra, solved by Belos/Ifpack2 or
# Amesos2. The only package (with decks) that sees Trilinos beyond Teuchos.
find_package(Tpetra REQUIRED)
find_package(Belos REQUIRED)
find_package(Ifpack2 REQUIRED)
find_package(Amesos2 REQUIRED)

add_library(catena_cutjoint src/CutJoint_WarmStart.cpp src/CutJoint_Solver.cpp src/CutJoint_SolverKrylov.cpp src/CutJoint_SolverSparse.cpp src/CutJoint_Redundancy.cpp src/CutJoint_SolverParameters.cpp
  src/CutJoint_Parallel.cpp src/CutJoint_Gather.cpp src/CutJoint_RankReduction.cpp src/CutJoint_Operators.cpp)
catena_package_target(catena_cutjoint cutjoint PRIVATE_HEADERS CutJoint_Operators.hpp CutJoint_SolverImpl.hpp CutJoint_SolverTypes.hpp CutJoint_RankReduction.hpp)
target_include_directories(catena_cutjoint SYSTEM PRIVATE
  ${Tpetra_INCLUDE_DIRS} ${Belos_INCLUDE_DIRS} ${Ifpack2_INCLUDE_DIRS} ${Amesos2_INCLUDE_DIRS}
  ${Tpetra_TPL_INCLUDE_DIRS} ${Belos_TPL_INCLUDE_DIRS} ${Ifpack2_TPL_INCLUDE_DIRS} ${Amesos2_TPL_INCLUDE_DIRS})
target_link_libraries(catena_cutjoint PUBLIC catena_dynamics PRIVATE catena_teuchos
  ${Amesos2_LIBRARIES} ${Ifpack2_LIBRARIES} ${Belos_LIBRARIES} ${Tpetra_LIBRARIES}
  ${Amesos2_TPL_LIBRARIES} ${Ifpack2_TPL_LIBRARIES} MPI::MPI_CXX)

if(CATENA_BUILD_TESTS)
  add_executable(cutjoint_test test/CutJoint_WarmStart_test.cpp test/CutJoint_Solver_test.cpp test/CutJoint_Krylov_test.cpp test/CutJoint_Redundancy_test.cpp)
  target_link_libraries(cutjoint_test PRIVATE catena_cutjoint catena_test_support catena_test_mpi_main catena_teuchos
    ${Tpetra_LIBRARIES} GTest::gtest)
  target_include_directories(cutjoint_test SYSTEM PRIVATE ${Tpetra_INCLUDE_DIRS} ${Tpetra_TPL_INCLUDE_DIRS})
  gtest_discover_tests(cutjoint_test PROPERTIES LABELS unit)
  foreach(np 2 3 4)
    add_test(NAME cutjoint_test_np${np}
      COMMAND ${CATENA_MPIEXEC} -np ${np} $<TARGET_FILE:cutjoint_test>)
    # 2-6 s on a quiet machine; the limit catches a hang, with room for a
    # machine whose both cores something else keeps busy (np3 took 250 s
    # beside two busy loops, docs/reliability.md "Under MPI")
    set_tests_properties(cutjoint_test_np${np} PROPERTIES LABELS mpi PROCESSORS ${np} TIMEOUT 600)
  endforeach()
  catena_sanitize_tests(GTEST cutjoint_test)
endif()
