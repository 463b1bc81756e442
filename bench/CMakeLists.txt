# Benchmarks: programs, not tests. Run them through scripts/run-benchmarks.sh.
add_executable(catena-bench-recursion Bench_Recursion.cpp)
target_include_directories(catena-bench-recursion PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(catena-bench-recursion PRIVATE catena_decks catena_dynamics)

add_executable(catena-bench-hybrid Bench_Hybrid.cpp)
target_include_directories(catena-bench-hybrid PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(catena-bench-hybrid PRIVATE catena_component catena_decks catena_cutjoint catena_dynamics catena_teuchos)

add_executable(catena-bench-paper Bench_Paper.cpp)
target_include_directories(catena-bench-paper PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(catena-bench-paper PRIVATE catena_component catena_decks catena_cutjoint catena_dynamics catena_teuchos)

add_executable(catena-bench-fig5 Bench_Fig5.cpp)
target_include_directories(catena-bench-fig5 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(catena-bench-fig5 PRIVATE catena_component catena_decks catena_cutjoint catena_dynamics catena_teuchos)

add_executable(catena-bench-scale Bench_Scale.cpp)
target_include_directories(catena-bench-scale PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(catena-bench-scale PRIVATE catena_component catena_decks catena_cutjoint catena_dynamics catena_teuchos)

add_executable(catena-bench-pingpong Bench_PingPong.cpp)
target_link_libraries(catena-bench-pingpong PRIVATE MPI::MPI_CXX)

# Side by side with MuJoCo, Simbody, DART, KDL, Bullet: optional, never needed
# by the core build (bench/peers/CMakeLists.txt).
if(CATENA_PEERS)
  add_subdirectory(peers)
endif()
