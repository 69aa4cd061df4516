include(GoogleTest)

# One test executable per source file; each test case is registered with CTest.
function(stirdem_add_test source)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE stirdem::app GTest::gtest_main stirdem_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # The tests' own code needs no -O3 (what they time and run is the library's): -O1 builds
  # them in about half the time.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  target_compile_definitions(${name} PRIVATE
    STIRDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STIRDEM_EXECUTABLE="$<TARGET_FILE:stirdem>"
    STIRDEM_VERSION_TEXT="${PROJECT_VERSION}"
    STIRDEM_HAVE_MPI=$<BOOL:${MPI_CXX_FOUND}>
    STIRDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  # A test that runs two OpenMP threads takes both cores, so that `ctest -j 2` never puts
  # four threads on two cores (spinning OpenMP barriers then wait for descheduled threads).
  set(processors 1)
  if(name IN_LIST two_thread_tests)
    set(processors 2)
  endif()
  # Labelled by their folder (unit, cli, verification, regression): the sanitizer run takes some.
  file(RELATIVE_PATH relative ${CMAKE_CURRENT_SOURCE_DIR} ${source})
  string(REGEX REPLACE "/.*" "" label ${relative})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 PROCESSORS ${processors} LABELS ${label})
endfunction()

# The executables whose tests run simulations on two threads; every other test runs one.
set(two_thread_tests threads_test run_examples_test increments_test removal_test regression_test sweep_test
    calibrate_test resume_threads_test)

# The folders whose tests are built: all of them, or fewer (the sanitizer build takes unit and
# cli).
set(STIRDEM_TEST_FOLDERS "unit;cli;verification;regression" CACHE STRING "test folders to build")
# Test executables left out of those folders (the sanitizer build leaves out those that only
# repeat whole runs of the release suite).
set(STIRDEM_TEST_SKIP "" CACHE STRING "test executables not built")
foreach(folder ${STIRDEM_TEST_FOLDERS})
  file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  foreach(source ${test_sources})
    get_filename_component(name ${source} NAME_WE)
    if(NOT name IN_LIST STIRDEM_TEST_SKIP)
      stirdem_add_test(${source})
    endif()
  endforeach()
endforeach()

# The layer check refuses an include that goes up the layers: a tree where the engine includes
# the application layer.
set(layers_fixture ${CMAKE_CURRENT_BINARY_DIR}/layers_fixture)
file(WRITE ${layers_fixture}/stirdem/engine/upward.hpp "#include \"stirdem/app/mill_job.hpp\"\n")
file(WRITE ${layers_fixture}/stirdem/app/mill_job.hpp "#include \"stirdem/engine/upward.hpp\"\n")
add_test(NAME layers.upward_include_is_refused
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                 --src ${layers_fixture} --layers "${stirdem_layers_arg}"
                 --links "${stirdem_links_arg}")
set_tests_properties(layers.upward_include_is_refused PROPERTIES WILL_FAIL TRUE)
add_test(NAME layers.upward_include_is_named
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                 --src ${layers_fixture} --layers "${stirdem_layers_arg}"
                 --links "${stirdem_links_arg}")
set_tests_properties(layers.upward_include_is_named PROPERTIES
  PASS_REGULAR_EXPRESSION "upward.hpp:1: layer 'engine' includes stirdem/app/ of layer 'app'")
# ... and one between the parts of the model: the contact laws may not include the dynamics (which
# include the contact laws' channels), so that the two cannot grow into a circle.
set(model_fixture ${CMAKE_CURRENT_BINARY_DIR}/layers_model_fixture)
file(WRITE ${model_fixture}/stirdem/contact/wet.hpp "#include \"stirdem/dynamics/slurry.hpp\"\n")
file(WRITE ${model_fixture}/stirdem/dynamics/slurry.hpp "#include \"stirdem/contact/wet.hpp\"\n")
add_test(NAME layers.contact_to_dynamics_is_refused
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                 --src ${model_fixture} --layers "${stirdem_layers_arg}"
                 --links "${stirdem_links_arg}")
set_tests_properties(layers.contact_to_dynamics_is_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "wet.hpp:1: layer 'contact' includes stirdem/dynamics/ of layer 'dynamics'"
  FAIL_REGULAR_EXPRESSION "slurry.hpp:1")

# The Python reader (python/stirdem) and the frames as VTK reads them, with pytest, by Debian's
# python3 (python3-pandas, python3-pytest, python3-vtk9); skipped, saying so, where it lacks them.
add_test(NAME python.reader_and_frames
         COMMAND sh -c "if ! /usr/bin/python3 -c 'import pandas, pytest' 2>/dev/null; then echo 'skipped: /usr/bin/python3 has no pandas or pytest (scripts/install-deps.sh installs them)'; exit 77; fi; exec /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.reader_and_frames PROPERTIES
  ENVIRONMENT "STIRDEM_EXECUTABLE=$<TARGET_FILE:stirdem>;PYTHONDONTWRITEBYTECODE=1"
  SKIP_RETURN_CODE 77 TIMEOUT 600 PROCESSORS 2 LABELS python)

# The cross-validation script (validation/impacts.py) on one impact, both codes: it still runs,
# and stirdem with LIGGGHTS's conventions still gives LIGGGHTS's numbers; skipped without LIGGGHTS.
add_test(NAME python.validation_impacts
         COMMAND sh -c "if ! command -v liggghts >/dev/null; then echo 'skipped: LIGGGHTS is not installed (scripts/install-deps.sh installs it)'; exit 77; fi; exec /usr/bin/python3 ${PROJECT_SOURCE_DIR}/validation/impacts.py --law 'linear e=0.2' --impact 'oblique vt/vn=1, wall' --check"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.validation_impacts PROPERTIES
  ENVIRONMENT "STIRDEM=$<TARGET_FILE:stirdem>;PYTHONDONTWRITEBYTECODE=1"
  SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS python)
