# Side by side with the peers (-DCATENA_PEERS=ON): catena-bench-peers runs the
# benchmark models in each rigid-body engine found here (Debian packages
# libmujoco-dev, libsimbody-dev, libdart-dev, liborocos-kdl-dev,
# libbullet-dev). Each engine is looked for separately and a missing one is
# skipped with a message. Each adapter is its own object library, so its
# include folders and flags (Simbody: no NDEBUG) stay with it.
add_executable(catena-bench-peers Bench_Peers.cpp Peer_Description.cpp Peer_Registry.cpp)
target_include_directories(catena-bench-peers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(catena-bench-peers PRIVATE catena_decks catena_dynamics)

set(CATENA_PEERS_FOUND "")
# catena_add_peer(NAME DEFINE SOURCE LIBS...): one adapter, compiled in.
# Adapters are compiled for the packaged engines' target, without
# -march=native: DART and KDL keep Eigen fixed-size members in their classes,
# whose alignment (16 bytes as packaged, 32 with AVX) changes their layout.
function(catena_add_peer name define source)
  add_library(catena_peer_${name} OBJECT ${source})
  get_target_property(options catena_peer_${name} COMPILE_OPTIONS)
  list(REMOVE_ITEM options -march=native)
  set_target_properties(catena_peer_${name} PROPERTIES COMPILE_OPTIONS "${options}")
  target_include_directories(catena_peer_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(catena_peer_${name} PUBLIC ${ARGN})
  target_link_libraries(catena-bench-peers PRIVATE catena_peer_${name})
  target_compile_definitions(catena-bench-peers PRIVATE ${define})
  set(CATENA_PEERS_FOUND "${CATENA_PEERS_FOUND} ${name}" PARENT_SCOPE)
endfunction()

# MuJoCo: Debian's mujocoConfig.cmake names an absent /usr/include/libqhull_r/,
# so the library is linked directly
find_path(CATENA_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(CATENA_MUJOCO_LIBRARY mujoco)
if(CATENA_MUJOCO_INCLUDE_DIR AND CATENA_MUJOCO_LIBRARY)
  catena_add_peer(mujoco CATENA_PEER_MUJOCO Peer_MuJoCo.cpp ${CATENA_MUJOCO_LIBRARY})
  target_include_directories(catena_peer_mujoco SYSTEM PRIVATE ${CATENA_MUJOCO_INCLUDE_DIR})
else()
  message(STATUS "peers: MuJoCo not found (apt-get install libmujoco-dev), skipped")
endif()

# Simbody: Debian builds it with asserts on and its headers change class
# layout under NDEBUG, so its adapter is compiled with NDEBUG undefined
find_package(Simbody CONFIG QUIET)
if(Simbody_FOUND)
  catena_add_peer(simbody CATENA_PEER_SIMBODY Peer_Simbody.cpp ${Simbody_LIBRARIES})
  target_compile_options(catena_peer_simbody PRIVATE -UNDEBUG)
  # the closed-loop reference (Peer_FourBar.hpp), for later comparisons
  target_sources(catena_peer_simbody PRIVATE Peer_SimbodyFourBar.cpp)
else()
  message(STATUS "peers: Simbody not found (apt-get install libsimbody-dev), skipped")
endif()

find_package(DART CONFIG QUIET)
if(DART_FOUND)
  catena_add_peer(dart CATENA_PEER_DART Peer_Dart.cpp dart)
else()
  message(STATUS "peers: DART not found (apt-get install libdart-dev), skipped")
endif()

# KDL's config file defines no target; the library is linked by name
find_path(CATENA_KDL_INCLUDE_DIR kdl/chain.hpp)
find_library(CATENA_KDL_LIBRARY orocos-kdl)
if(CATENA_KDL_INCLUDE_DIR AND CATENA_KDL_LIBRARY)
  catena_add_peer(kdl CATENA_PEER_KDL Peer_Kdl.cpp ${CATENA_KDL_LIBRARY} Eigen3::Eigen)
  target_include_directories(catena_peer_kdl SYSTEM PRIVATE ${CATENA_KDL_INCLUDE_DIR})
else()
  message(STATUS "peers: Orocos KDL not found (apt-get install liborocos-kdl-dev), skipped")
endif()

# Bullet in double precision (bullet-float64.pc sets BT_USE_DOUBLE_PRECISION)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(CATENA_BULLET QUIET IMPORTED_TARGET bullet-float64)
endif()
if(CATENA_BULLET_FOUND)
  catena_add_peer(bullet CATENA_PEER_BULLET Peer_Bullet.cpp PkgConfig::CATENA_BULLET)
else()
  message(STATUS "peers: Bullet (double precision) not found (apt-get install libbullet-dev), skipped")
endif()

message(STATUS "peers: engines found:${CATENA_PEERS_FOUND}")

# the Simbody four-bar checked against a dense KKT solve
if(Simbody_FOUND AND CATENA_BUILD_TESTS)
  add_executable(peers_fourbar_test Peer_SimbodyFourBar_test.cpp Peer_CatenaFourBar_test.cpp)
  target_include_directories(peers_fourbar_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(peers_fourbar_test PRIVATE catena_peer_simbody catena_dynamics Eigen3::Eigen GTest::gtest_main)
  gtest_discover_tests(peers_fourbar_test PROPERTIES LABELS peers)
endif()
