# Small programs that use Catena as a library.
add_executable(build_and_simulate build_and_simulate.cpp)
target_link_libraries(build_and_simulate PRIVATE catena_dynamics)
