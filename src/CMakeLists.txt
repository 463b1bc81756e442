# The catena driver, installed in bin/ with its plotting scripts in
# share/catena/ (found relative to the executable; the build tree has the
# same layout: build/src/../share/catena).
add_executable(catena main.cpp Driver_Deck.cpp Driver_Run.cpp Driver_Accel.cpp Driver_Info.cpp Driver_Plot.cpp
                      Driver_Compare.cpp Driver_CompareReport.cpp Driver_Import.cpp)
target_link_libraries(catena PRIVATE catena_component catena_decks catena_results catena_cutjoint catena_dynamics
                                     catena_teuchos)
target_include_directories(catena PRIVATE ${CATENA_GENERATED_INCLUDE})
target_compile_definitions(catena PRIVATE CATENA_PYTHON="${CATENA_PYTHON}")
foreach(script plot_results.py plot_compare.py render_results.py)
  configure_file(${PROJECT_SOURCE_DIR}/scripts/${script} ${PROJECT_BINARY_DIR}/share/catena/${script} COPYONLY)
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/${script} DESTINATION ${CMAKE_INSTALL_DATADIR}/catena)
endforeach()
install(TARGETS catena RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
