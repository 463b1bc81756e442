# Catena as a Trilinos component: catena::Simulation (a deck's ParameterList
# and a caller's communicator in; q-double-dot, stepping and results out), the
# Thyra ModelEvaluator over it and the Pike black-box adapter. Above every
# other package; nothing below sees it.
find_package(Tpetra REQUIRED)
find_package(Thyra REQUIRED)
find_package(ThyraTpetraAdapters REQUIRED)
find_package(PikeBlackBox REQUIRED)

add_library(catena_component
  src/Catena_Evaluator.cpp
  src/Catena_Output.cpp
  src/Catena_Poses.cpp
  src/Catena_Simulation.cpp)
foreach(adapter Catena_ThyraModelEvaluator Catena_PikeBlackBox)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${adapter}.cpp)
    target_sources(catena_component PRIVATE src/${adapter}.cpp)
  endif()
endforeach()
catena_package_target(catena_component component PRIVATE_HEADERS Catena_Output.hpp Catena_Evaluator.hpp Catena_Poses.hpp)
# its public headers name Teuchos, Thyra and Pike types: consumers need their
# include folders (one folder on Debian) and libraries
target_link_libraries(catena_component
  PUBLIC catena_cutjoint catena_decks catena_results catena_dynamics catena_teuchos
         ${ThyraTpetraAdapters_LIBRARIES} ${Thyra_LIBRARIES} ${PikeBlackBox_LIBRARIES} ${Tpetra_LIBRARIES})
target_include_directories(catena_component SYSTEM PUBLIC
  ${ThyraTpetraAdapters_INCLUDE_DIRS} ${Thyra_INCLUDE_DIRS} ${PikeBlackBox_INCLUDE_DIRS} ${Tpetra_INCLUDE_DIRS})

if(CATENA_BUILD_TESTS)
  add_executable(component_test test/Component_Simulation_test.cpp test/Component_Thyra_test.cpp)
  target_link_libraries(component_test PRIVATE catena_component catena_test_mpi_main GTest::gtest MPI::MPI_CXX)
  target_compile_definitions(component_test PRIVATE CATENA_DECK_DIR="${PROJECT_SOURCE_DIR}/input-decks")
  gtest_discover_tests(component_test PROPERTIES LABELS unit)
  # 2 ranks: one simulation over both; 3 and 4: two on split communicators
  foreach(np 2 3 4)
    add_test(NAME component_test_np${np} COMMAND ${CATENA_MPIEXEC} -np ${np} $<TARGET_FILE:component_test>)
    set_tests_properties(component_test_np${np} PROPERTIES LABELS mpi PROCESSORS ${np} TIMEOUT 300)
  endforeach()
  catena_sanitize_tests(GTEST component_test)
endif()
