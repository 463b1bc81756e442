# Small programs that use Catena as a library.
add_executable(build_and_simulate build_and_simulate.cpp)
target_link_libraries(build_and_simulate PRIVATE catena_dynamics)

# The hybrid method under MPI, each rank integrating its share of the state.
add_executable(distributed_chain distributed_chain.cpp)
target_link_libraries(distributed_chain PRIVATE catena_cutjoint catena_teuchos)
if(CATENA_BUILD_TESTS)
  add_test(NAME example_distributed_chain_np2 COMMAND ${CATENA_MPIEXEC} -np 2 $<TARGET_FILE:distributed_chain>)
  set_tests_properties(example_distributed_chain_np2 PROPERTIES LABELS "regression;mpi" PROCESSORS 2 TIMEOUT 300)
endif()
