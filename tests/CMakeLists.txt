# Deck-driven regression tests and the shared test support library.
add_library(catena_test_support STATIC support/Support_RandomModel.cpp support/Support_Lagrange.cpp)
target_include_directories(catena_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(catena_test_support PUBLIC catena_dynamics)
# GoogleTest's main under MPI (Tpetra::ScopeGuard), for the tests that run on several ranks
# and the quiet waits of Support_QuietMpi.cpp (its header says why)
add_library(catena_test_mpi_main OBJECT support/Support_MpiGtestMain.cpp support/Support_QuietMpi.cpp)
target_link_libraries(catena_test_mpi_main PUBLIC catena_teuchos GTest::gtest)

add_executable(regression_decks_test Regression_Decks_test.cpp)
target_link_libraries(regression_decks_test PRIVATE catena_decks catena_dynamics catena_test_support GTest::gtest_main)
target_compile_definitions(regression_decks_test PRIVATE CATENA_DECK_DIR="${PROJECT_SOURCE_DIR}/input-decks")
gtest_discover_tests(regression_decks_test PROPERTIES LABELS regression)

# catena_driver_test(NAME SCRIPT [MPI] [PROCESSORS n] [TIMEOUT s] [LABELS l...]):
# a Python test of the driver, run as SCRIPT CATENA SOURCE_DIR [MPIEXEC]; MPI
# hands it mpiexec and adds the label mpi.
function(catena_driver_test name script)
  cmake_parse_arguments(arg "MPI" "PROCESSORS;TIMEOUT" "LABELS" ${ARGN})
  set(command ${CATENA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:catena> ${PROJECT_SOURCE_DIR})
  set(labels regression ${arg_LABELS})
  if(arg_MPI)
    list(APPEND command ${MPIEXEC_EXECUTABLE})
    list(APPEND labels mpi)
  endif()
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 600)
  endif()
  if(NOT arg_PROCESSORS)
    set(arg_PROCESSORS 1)
  endif()
  add_test(NAME ${name} COMMAND ${command})
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" PROCESSORS ${arg_PROCESSORS} TIMEOUT ${arg_TIMEOUT})
endfunction()

# The driver end to end: every command on the example decks, error handling,
# the results file (read back with h5py), the strict command line.
catena_driver_test(driver_cli driver_cli_test.py)
# The driver under MPI: accel and run at 1, 2 and 3 ranks agree with one rank
# and with the uncut recursion.
catena_driver_test(driver_mpi mpi_driver_test.py MPI PROCESSORS 2 TIMEOUT 900)
# catena compare: solver configurations on one trajectory, serially and on 2 ranks.
catena_driver_test(driver_compare compare_test.py)
catena_driver_test(driver_compare_mpi compare_test.py MPI PROCESSORS 2 TIMEOUT 900)
# Same deck, same binary, same rank count: same bits. Every example deck run
# twice (the loop decks projected too, the decks that cut joints on 2 ranks
# too), every dataset but the wall times compared.
catena_driver_test(determinism determinism_test.py MPI PROCESSORS 2 TIMEOUT 900)
# The N four-bar ladder (scripts/four-bar-ladder.py, N = 10) against its
# one-degree-of-freedom reduction through a singular position, direct and CG;
# its 3N redundant rows named by info and in the results.
catena_driver_test(four_bar_ladder four_bar_ladder_test.py TIMEOUT 300)
# Andrews' squeezing mechanism (input-decks/seven-body-mechanism.xml) against
# its published reference at t = 0.03, Baumgarte alone and projected; the
# projected deck five times, the same bits.
catena_driver_test(seven_body seven_body_test.py TIMEOUT 300)
# Hostile input: tests/bad-decks/ (and a device, a FIFO, a folder, deep
# nesting, a huge file), each with its one expected line; no crash, no hang,
# bounded memory, an existing results file left as it was.
catena_driver_test(bad_decks bad_decks_test.py TIMEOUT 900)
# A rank that fails alone takes every rank down with its message, never a
# hang; a deck error all ranks see is said once.
catena_driver_test(driver_mpi_failure mpi_failure_test.py MPI PROCESSORS 3)
# catena run --restart: bit for bit with RK4 after a SIGKILL, from a chosen
# row and on 2 ranks, to the tolerance with Dormand-Prince.
catena_driver_test(driver_restart restart_test.py MPI PROCESSORS 2)
# Poses and the XDMF file: /poses consistent with the model, loop frames that
# meet, and ParaView's XDMF reader (python3-paraview) giving the HDF5 poses
# (skipped, exit 77, without python3-paraview).
catena_driver_test(visual_xdmf visual_test.py TIMEOUT 300)
# catena render on branched-tree and four-bar: PNG, GIF, MP4 (with ffmpeg).
catena_driver_test(render render_test.py TIMEOUT 300)
# URDF import: a branched robot's qdd equal to the same robot as a deck;
# malformed URDF, one line each (skipped, exit 77, without liburdfdom).
catena_driver_test(urdf_import urdf_test.py TIMEOUT 300)
set_tests_properties(visual_xdmf urdf_import PROPERTIES SKIP_RETURN_CODE 77)
# catena plot: drift or energy change, loop violations, no empty panels, units apart.
catena_driver_test(plot plot_test.py TIMEOUT 300)

# The installed package: install into a fresh prefix, build examples/ as an
# outside project against it with default flags and run its tests
# (install_test.sh).
add_test(NAME install_and_build_examples
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_and_build_examples PROPERTIES LABELS "regression;install;mpi" PROCESSORS 2 TIMEOUT 1500
                     RUN_SERIAL TRUE)

catena_sanitize_tests(GTEST regression_decks_test GTEST_LABELS regression)
