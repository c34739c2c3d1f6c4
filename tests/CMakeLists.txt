# USER-RBC tests: GoogleTest programs with in-process LAMMPS, example decks under mpirun, pytest
find_package(GTest REQUIRED)
find_program(MPIEXEC_BIN NAMES mpirun mpiexec REQUIRED)
find_program(RBC_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)

# Open MPI refuses to run as root unless told; oversubscribe so "-np 2" works on any core count
set(RBC_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_btl_vader_single_copy_mechanism=none;OMPI_MCA_mpi_yield_when_idle=1")
if(RBC_LAMMPS STREQUAL "source")
  set(_exc 1)
else()
  set(_exc 0)
endif()

add_library(rbc_testing STATIC cpp/rbc_testing.cpp cpp/test_main.cpp)
target_link_libraries(rbc_testing PUBLIC ${RBC_LAMMPS_TARGET} MPI::MPI_CXX GTest::gtest Eigen3::Eigen PkgConfig::FFTW3)
target_include_directories(rbc_testing BEFORE PUBLIC cpp ${CMAKE_SOURCE_DIR}/src/driver ${RBC_LAMMPS_INCLUDES})
target_compile_definitions(rbc_testing PUBLIC RBC_LAMMPS_EXCEPTIONS=${_exc} RBC_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(RBC_REGISTER)
  target_sources(rbc_testing PRIVATE $<TARGET_OBJECTS:rbc_styles>)
  target_compile_definitions(rbc_testing PUBLIC RBC_REGISTER_STYLES=1)
  target_include_directories(rbc_testing PUBLIC ${CMAKE_BINARY_DIR}/generated ${RBC_PKG_DIR})
else()
  target_include_directories(rbc_testing PUBLIC ${RBC_PKG_DIR})
endif()

# rbc_add_test(name source [RANKS 1 2]): one ctest entry per rank count
function(rbc_add_test name src)
  cmake_parse_arguments(T "" "" "RANKS;LABELS" ${ARGN})
  if(NOT T_RANKS)
    set(T_RANKS 1 2)
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rbc_testing)
  # the long physics validations take 550 s on an idle 2-core machine and about twice that beside the other
  # tests under ctest -j 2 on a busy host: their time-out guards against a hang, not against a slow machine
  set(_timeout 900)
  if("physics" IN_LIST T_LABELS)
    set(_timeout 2400)
  endif()
  foreach(np ${T_RANKS})
    add_test(NAME ${name}.np${np} COMMAND ${MPIEXEC_BIN} -np ${np} $<TARGET_FILE:${name}>)
    set_tests_properties(${name}.np${np} PROPERTIES ENVIRONMENT "${RBC_MPI_ENV}" LABELS "cpp;${T_LABELS}"
                         TIMEOUT ${_timeout})
  endforeach()
endfunction()

file(GLOB _cpp_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/test_*.cpp)
list(FILTER _cpp_tests EXCLUDE REGEX "test_main\\.cpp$")
# a test file may say, in a comment line of its own:
#   // RBC_TEST_RANKS: 1 2 4        the rank counts to run it on (default 1 2)
#   // RBC_TEST_LABELS: physics     extra ctest labels; "physics" = long validation runs, which scripts/test.sh
#                                   runs in the system and 4Feb2025 flavours but not again in the in-tree
#                                   29Sep2021 one (the same LAMMPS version as the system flavour)
foreach(t ${_cpp_tests})
  get_filename_component(_n ${t} NAME_WE)
  file(STRINGS ${t} _ranks REGEX "^// RBC_TEST_RANKS:")
  file(STRINGS ${t} _labels REGEX "^// RBC_TEST_LABELS:")
  string(REGEX REPLACE "^// RBC_TEST_RANKS:[ ]*" "" _ranks "${_ranks}")
  string(REGEX REPLACE "^// RBC_TEST_LABELS:[ ]*" "" _labels "${_labels}")
  separate_arguments(_ranks)
  separate_arguments(_labels)
  rbc_add_test(${_n} ${t} RANKS ${_ranks} LABELS ${_labels})
endforeach()

# the plugin in a PLUGIN-enabled LAMMPS (only the in-tree build has PLUGIN)
if(RBC_LAMMPS STREQUAL "source")
  add_test(NAME plugin_load COMMAND ${CMAKE_COMMAND} -E env ${RBC_MPI_ENV}
           ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/integration/check_plugin.py $<TARGET_FILE:lmp> $<TARGET_FILE:rbcplugin>)
  set_tests_properties(plugin_load PROPERTIES LABELS integration)
else()
  add_test(NAME lmp_rbc_help COMMAND ${CMAKE_COMMAND} -E env ${RBC_MPI_ENV}
           ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/integration/check_help.py ${RBC_LMP} ${RBC_STYLE_NAMES})
  set_tests_properties(lmp_rbc_help PROPERTIES LABELS integration)
endif()

# "--OPT VALUE" of a decks.txt line: VALUE into OUT (empty if absent), both removed from the list LST
function(_deck_take_option LST OPT OUT)
  set(_l "${${LST}}")
  list(FIND _l "${OPT}" _i)
  set(_val "")
  if(_i GREATER -1)
    math(EXPR _v "${_i} + 1")
    list(GET _l ${_v} _val)
    list(REMOVE_AT _l ${_v} ${_i})
  endif()
  set(${LST} "${_l}" PARENT_SCOPE)
  set(${OUT} "${_val}" PARENT_SCOPE)
endfunction()

# example decks, reduced, under mpirun -np 2 (tests/integration/decks.txt lists them)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/integration/decks.txt _decks REGEX "^[^#]")
foreach(d ${_decks})
  separate_arguments(_d UNIX_COMMAND "${d}")
  list(GET _d 0 _dname)
  string(REPLACE "/" "_" _tn "${_dname}")
  # per-line options, removed from the deck's arguments: "--name S" (the test is deck.<dir>.S: the same deck
  # at other settings), "--np N" (N ranks instead of 2; the name gets ".npN"), "--label L" (an extra ctest
  # label; physics: a long validation, not run in the in-tree 29Sep2021 flavour)
  _deck_take_option(_d --name _nm)
  _deck_take_option(_d --np _npo)
  _deck_take_option(_d --label _lb)
  if(_nm)
    set(_tn "${_tn}.${_nm}")
  elseif(TEST deck.${_tn})    # a second deck of the same example dir: deck.<dir>.<input without "in.">
    list(GET _d 1 _dinput)
    string(REGEX REPLACE "^in\\." "" _dinput "${_dinput}")
    set(_tn "${_tn}.${_dinput}")
  endif()
  set(_np 2)
  if(_npo)
    set(_np ${_npo})
    set(_tn "${_tn}.np${_np}")
  endif()
  set(_labels integration ${_lb})
  if(TEST deck.${_tn})
    message(FATAL_ERROR "tests/integration/decks.txt: two lines give the test name deck.${_tn} (use --name)")
  endif()
  add_test(NAME deck.${_tn} COMMAND ${CMAKE_COMMAND} -E env ${RBC_MPI_ENV}
           ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/integration/run_deck.py --mpirun ${MPIEXEC_BIN} --np ${_np}
           --lmp ${RBC_LMP} --root ${CMAKE_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/decks/${_tn} ${_d})
  set(_timeout 1200)
  if("physics" IN_LIST _labels)
    set(_timeout 2400)       # as the other physics validations: a busy host runs them 2x slower
  endif()
  set_tests_properties(deck.${_tn} PROPERTIES LABELS "${_labels}" TIMEOUT ${_timeout})
endforeach()

# in-situ gel analysis (compute rbc/shape, rbc/clusters, rbc/structure, rbc/pores) = the Python analysis, on 1 and 2 ranks
foreach(np 1 2)
  add_test(NAME insitu_vs_python.np${np} COMMAND ${CMAKE_COMMAND} -E env ${RBC_MPI_ENV} MPLBACKEND=Agg
           ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/integration/check_insitu.py ${RBC_LMP} ${np} ${MPIEXEC_BIN})
  set_tests_properties(insitu_vs_python.np${np} PROPERTIES LABELS integration TIMEOUT 600)
endforeach()

# Python tests
add_test(NAME pytest COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_SOURCE_DIR}/python MPLBACKEND=Agg
         ${RBC_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(pytest PROPERTIES LABELS python TIMEOUT 1800)
