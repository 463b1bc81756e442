# Programs that use Catena as a library. This folder is an outside project:
# CTest configures, builds and runs it against a fresh install prefix
# (tests/CMakeLists.txt, "install_*"), with default flags, so packaging
# cannot silently break:
#
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/path/to/prefix
#
# In Catena's own tree it is built too, against the targets of the tree.
cmake_minimum_required(VERSION 3.18)
project(CatenaExamples LANGUAGES CXX)
if(NOT TARGET Catena::catena)
  find_package(Catena 0.2 REQUIRED)
  enable_testing()
endif()
set(CMAKE_CXX_STANDARD 17)
find_package(MPI REQUIRED COMPONENTS CXX)
if(NOT MPIEXEC_EXECUTABLE)
  set(MPIEXEC_EXECUTABLE mpiexec)
endif()
set(mpiexec ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)

# A model built in code, evaluated and integrated by the sequential recursion.
add_executable(build_and_simulate build_and_simulate.cpp)
target_link_libraries(build_and_simulate PRIVATE Catena::catena)

# The double pendulum deck built in code (the install test compares it with `catena accel`).
add_executable(model_in_code model_in_code.cpp)
target_link_libraries(model_in_code PRIVATE Catena::catena)

# The hybrid method under MPI, each rank integrating its share of the state.
add_executable(distributed_chain distributed_chain.cpp)
target_link_libraries(distributed_chain PRIVATE Catena::catena)
add_test(NAME example_distributed_chain_np2 COMMAND ${mpiexec} -np 2 $<TARGET_FILE:distributed_chain>)
set_tests_properties(example_distributed_chain_np2 PROPERTIES LABELS "regression;mpi" PROCESSORS 2 TIMEOUT 300)

# An application that owns MPI (MPI_Init, no ScopeGuard) runs two
# simulations side by side on the two halves of its ranks.
add_executable(application_owns_mpi application_owns_mpi.cpp)
target_link_libraries(application_owns_mpi PRIVATE Catena::catena)
add_test(NAME example_application_owns_mpi_np4
         COMMAND ${mpiexec} -np 4 $<TARGET_FILE:application_owns_mpi>
                 ${CMAKE_CURRENT_SOURCE_DIR}/rythmos_deck.xml ${CMAKE_CURRENT_SOURCE_DIR}/motor_crank.xml)
set_tests_properties(example_application_owns_mpi_np4 PROPERTIES LABELS "regression;mpi" PROCESSORS 4 TIMEOUT 300)

# A deck integrated by Rythmos' explicit RK4 through the Thyra
# ModelEvaluator, against catena's own RK4 (1 and 2 ranks).
find_package(Rythmos REQUIRED)
add_executable(rythmos_integration rythmos_integration.cpp)
target_link_libraries(rythmos_integration PRIVATE Catena::catena ${Rythmos_LIBRARIES})
foreach(np 1 2)
  add_test(NAME example_rythmos_np${np}
           COMMAND ${mpiexec} -np ${np} $<TARGET_FILE:rythmos_integration> ${CMAKE_CURRENT_SOURCE_DIR}/rythmos_deck.xml - 1e-12)
  set_tests_properties(example_rythmos_np${np} PROPERTIES LABELS "regression;mpi" PROCESSORS ${np} TIMEOUT 300)
endforeach()

# A DC motor's circuit (not Catena) coupled with a Catena arm through Pike,
# every step: against the same system integrated as one model, at two
# coupling steps (first order: the error halves with the step); and the
# same coupling with the application's ranks split, Catena on two of them.
foreach(example IN ITEMS pike_motor_crank pike_split_ranks)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE Catena::catena)
endforeach()
add_test(NAME example_pike_coupling_order
         COMMAND ${CMAKE_COMMAND} -DCOUPLED=$<TARGET_FILE:pike_motor_crank> -DDECK=${CMAKE_CURRENT_SOURCE_DIR}/motor_crank.xml
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/pike_order.cmake)
set_tests_properties(example_pike_coupling_order PROPERTIES LABELS regression TIMEOUT 300)
add_test(NAME example_pike_split_ranks_np3
         COMMAND ${mpiexec} -np 3 $<TARGET_FILE:pike_split_ranks> --deck=${CMAKE_CURRENT_SOURCE_DIR}/motor_crank.xml --dt=0.01)
set_tests_properties(example_pike_split_ranks_np3 PROPERTIES LABELS "regression;mpi" PROCESSORS 3 TIMEOUT 300)

# in Catena's tree: the sanitizer environment when CATENA_SANITIZE is set
if(COMMAND catena_sanitize_tests)
  catena_sanitize_tests()
endif()
