# The catena driver.
add_executable(catena main.cpp Driver_Deck.cpp Driver_Evaluators.cpp Driver_Run.cpp Driver_Accel.cpp Driver_Info.cpp Driver_Plot.cpp
                      Driver_Compare.cpp Driver_CompareReport.cpp)
target_link_libraries(catena PRIVATE catena_decks catena_results catena_cutjoint catena_dynamics catena_teuchos)
target_compile_definitions(catena PRIVATE CATENA_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts"
                                         CATENA_PYTHON="${CATENA_PYTHON}")
