# CATENA_SANITIZE: build Catena's own targets with the compiler's sanitizers
# (docs/reliability.md). Empty (the default) changes nothing.
#
#   cmake -S . -B build-asan -DCATENA_SANITIZE=address,undefined -DCMAKE_BUILD_TYPE=RelWithDebInfo
#
# Every target of this tree (libraries, driver, tests, in-tree examples,
# benchmarks) compiles and links with -fsanitize=LIST -fno-omit-frame-pointer,
# and with -fno-sanitize-recover=undefined when LIST has `undefined`, so a
# UBSan report fails its test. Trilinos, Open MPI and HDF5 are the Debian
# builds, not instrumented. The installed targets carry the link flag, so an
# outside project linking the sanitized libraries gets the runtime first.
#
# Tests: catena_sanitize_tests() (called at the end of each CMakeLists.txt
# that adds tests) gives every test of its folder, the discovered GoogleTest
# cases too, the sanitizer environment below (ASAN_OPTIONS, LSAN_OPTIONS and
# UBSAN_OPTIONS with the suppression files of tests/sanitizers/, and what
# Open MPI and nested builds need) through CTest's ENVIRONMENT property.
# Child processes inherit it: the Python driver tests' `catena`, mpirun's ranks.
set(CATENA_SANITIZE "" CACHE STRING
    "sanitizers for Catena's own targets, e.g. address,undefined (empty: none; a portable build: leave CATENA_NATIVE OFF)")

# CATENA_FUZZ: libFuzzer's coverage in every target, ASan and UBSan unless
# CATENA_SANITIZE names others (tests/fuzz/CMakeLists.txt)
if(CATENA_FUZZ)
  if(NOT CATENA_SANITIZE)
    set(CATENA_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

set(CATENA_SANITIZER_ENVIRONMENT "")
if(CATENA_SANITIZE)
  string(REPLACE "," ";" _catena_sanitizers "${CATENA_SANITIZE}")
  set(_catena_sanitize_flags -fsanitize=${CATENA_SANITIZE} -fno-omit-frame-pointer)
  if("undefined" IN_LIST _catena_sanitizers)
    list(APPEND _catena_sanitize_flags -fno-sanitize-recover=undefined)
  endif()
  if(CATENA_NATIVE)
    message(WARNING "CATENA_SANITIZE with CATENA_NATIVE=ON: valgrind cannot run -march=native code on every host")
  endif()
  message(STATUS "Catena: sanitizers ${CATENA_SANITIZE}: ${_catena_sanitize_flags}")
  add_compile_options(${_catena_sanitize_flags})
  add_link_options(${_catena_sanitize_flags})

  set(_catena_supp ${PROJECT_SOURCE_DIR}/tests/sanitizers)
  # LeakSanitizer: Open MPI's components must stay loaded until the report
  # (tests/sanitizers/Sanitize_KeepLoaded.c), a library of no sanitizer
  if("address" IN_LIST _catena_sanitizers AND CATENA_BUILD_TESTS)
    add_library(catena_sanitize_keep_loaded SHARED ${_catena_supp}/Sanitize_KeepLoaded.c)
    set_target_properties(catena_sanitize_keep_loaded PROPERTIES COMPILE_OPTIONS "" LINK_OPTIONS ""
                          LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/sanitizers)
    list(APPEND CATENA_SANITIZER_ENVIRONMENT
      "LD_PRELOAD=${PROJECT_BINARY_DIR}/tests/sanitizers/${CMAKE_SHARED_LIBRARY_PREFIX}catena_sanitize_keep_loaded${CMAKE_SHARED_LIBRARY_SUFFIX}")
  endif()
  # ASan: stop at the first error; LSan: leaks fail the process, but those
  # allocated inside Open MPI are suppressed (lsan.supp says which and why);
  # UBSan: a stack for every report, stop at the first
  list(APPEND CATENA_SANITIZER_ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:check_initialization_order=1:strict_init_order=1"
    "LSAN_OPTIONS=suppressions=${_catena_supp}/lsan.supp:print_suppressions=0"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=${_catena_supp}/ubsan.supp"
    # a project a test builds against the sanitized libraries (the install
    # test's examples) links the same compiler's sanitizer runtime
    "CC=${CMAKE_C_COMPILER}" "CXX=${CMAKE_CXX_COMPILER}")
endif()

# catena_sanitize_link_interface(TARGET): consumers of TARGET link the
# sanitizer runtime (the installed package's targets).
function(catena_sanitize_link_interface target)
  if(CATENA_SANITIZE)
    target_link_options(${target} INTERFACE -fsanitize=${CATENA_SANITIZE})
  endif()
endfunction()

# The tests the sanitizer job leaves out (it runs `ctest -L sanitizer`), each
# for its reason; all of them run in the plain job (docs/reliability.md):
#  - the SWMR kill test: killed at an unlucky moment a results file can hold
#    metadata that fails HDF5's checksum, and the reader retries with
#    doubling sleeps for hours;
#  - driver_mpi and determinism: every deck at 1 to 4 ranks, twice; 877 s of
#    driver_mpi's 900 s limit under ASan on 2 cores, and neither checks
#    anything about memory that the unit tests and driver_cli do not;
#  - install_and_build_examples: a second build of examples/ against the
#    install, the in-tree examples run here already;
#  - the Pike split-ranks example: LSan reports MPI_Init's communicator state,
#    referenced at exit by a communicator Pike's distributor leaves unfreed.
set(CATENA_SANITIZE_SKIP
    "^(ResultsTest.SigkillAtRandomMomentsLeavesAConsistentSwmrFile|driver_mpi|determinism|install_and_build_examples|example_pike_split_ranks_np3)$"
    CACHE STRING "tests left out of the sanitizer label (a regular expression)")

# catena_sanitize_tests([GTEST target... [GTEST_LABELS label...]]): the
# sanitizer environment and the label `sanitizer` on every add_test() test of
# the calling folder and on the GoogleTest cases discovered from the named
# targets (whose own labels, GTEST_LABELS, default `unit`, are kept), but
# those matching CATENA_SANITIZE_SKIP (which get the environment only); a
# test's own TIMEOUT is tripled. Call after the folder's tests.
function(catena_sanitize_tests)
  if(NOT CATENA_SANITIZE)
    return()
  endif()
  cmake_parse_arguments(arg "" "" "GTEST;GTEST_LABELS" ${ARGN})
  if(NOT arg_GTEST_LABELS)
    set(arg_GTEST_LABELS unit)
  endif()
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(test ${tests})
    set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT "${CATENA_SANITIZER_ENVIRONMENT}")
    # instrumented code runs 2 to 5 times slower: three times the time
    get_test_property(${test} TIMEOUT timeout)
    if(timeout)
      math(EXPR timeout "${timeout} * 3")
      set_tests_properties(${test} PROPERTIES TIMEOUT ${timeout})
    endif()
    if(NOT test MATCHES "${CATENA_SANITIZE_SKIP}")
      set_property(TEST ${test} APPEND PROPERTY LABELS sanitizer)
    endif()
  endforeach()
  # discovered tests exist only when CTest reads the folder: a file included
  # after gtest_discover_tests' own sets the properties on <target>_TESTS
  # (CTest's scripts know set_tests_properties, not set_property, so the
  # labels are written whole; and a hang fails in 5 minutes, not 25)
  if(arg_GTEST)
    set(script ${CMAKE_CURRENT_BINARY_DIR}/catena_sanitize_tests.cmake)
    set(content "")
    foreach(target ${arg_GTEST})
      string(APPEND content
        "foreach(test IN LISTS ${target}_TESTS)\n"
        "  if(test MATCHES [==[${CATENA_SANITIZE_SKIP}]==])\n"
        "    set(labels [==[${arg_GTEST_LABELS}]==])\n"
        "  else()\n"
        "    set(labels [==[${arg_GTEST_LABELS};sanitizer]==])\n"
        "  endif()\n"
        "  set_tests_properties(\${test} PROPERTIES ENVIRONMENT [==[${CATENA_SANITIZER_ENVIRONMENT}]==]\n"
        "                      LABELS \"\${labels}\" TIMEOUT 300)\n"
        "endforeach()\n")
    endforeach()
    file(WRITE ${script} "${content}")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
  endif()
endfunction()
