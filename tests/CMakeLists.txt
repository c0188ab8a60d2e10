# One Catch2 executable per library module (tests/<module>/ mirrors libspf/<module>/),
# so a module's tests build and run on their own.
find_package(Catch2 REQUIRED)
include(Catch)

add_library(spf_test_main STATIC ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(spf_test_main PUBLIC spf Catch2::Catch2)
target_compile_definitions(spf_test_main PUBLIC
  SPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPF_BINARY_DIR="${PROJECT_BINARY_DIR}")

# Preloaded by the writer kill tests: SIGKILLs an spf process in the middle of writing an
# output (tests/support/KillAtOutput.cpp). Without sanitizers: it is loaded before their runtime.
add_library(spf_kill_at_output SHARED ${CMAKE_CURRENT_SOURCE_DIR}/support/KillAtOutput.cpp)
target_compile_options(spf_kill_at_output PRIVATE -fno-sanitize=all)
target_link_options(spf_kill_at_output PRIVATE -fno-sanitize=all)
target_link_libraries(spf_kill_at_output PRIVATE ${CMAKE_DL_LIBS})

file(GLOB SPF_TEST_MODULES LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(module_dir ${SPF_TEST_MODULES})
  if(IS_DIRECTORY ${module_dir})
    get_filename_component(module ${module_dir} NAME)
    file(GLOB module_sources CONFIGURE_DEPENDS ${module_dir}/*.cpp)
    if(module_sources)
      add_executable(test_${module} ${module_sources})
      target_link_libraries(test_${module} PRIVATE spf_test_main)
      if(TARGET spf_cli)
        add_dependencies(test_${module} spf_cli)
      endif()
      target_compile_definitions(test_${module} PRIVATE SPF_CLI="$<TARGET_FILE:spf_cli>"
        SPF_KILL_AT_OUTPUT="$<TARGET_FILE:spf_kill_at_output>")
      add_dependencies(test_${module} spf_kill_at_output)
      catch_discover_tests(test_${module} TEST_PREFIX "${module}: "
        WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    endif()
  endif()
endforeach()

# The sanitizer build's libspf.so, preloaded into MRPT's pf-localization, needs the sanitizer
# runtime preloaded before it.
if(SPF_SANITIZER_RUNTIME)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/run/test_StockApp.cpp PROPERTIES
    COMPILE_DEFINITIONS "SPF_SANITIZER_RUNTIME=\"${SPF_SANITIZER_RUNTIME}\"")
endif()

# The layering of libspf/ (cmake/CheckLayering.cmake against the graph of libspf/CMakeLists.txt),
# and that the check catches both kinds of violation (fixture: tests/layering/fixture).
if(POLICY CMP0110)
  cmake_policy(SET CMP0110 NEW)  # test names with spaces, like the Catch2 tests'
endif()
set(SPF_LAYERING_CHECK ${PROJECT_SOURCE_DIR}/cmake/CheckLayering.cmake)
set(SPF_LAYERING_FIXTURE ${CMAKE_CURRENT_SOURCE_DIR}/layering/fixture)
add_test(NAME "layering: libspf includes follow the declared module graph"
  COMMAND ${CMAKE_COMMAND} -DSPF_MODULE_GRAPH=${PROJECT_BINARY_DIR}/spf_module_graph.txt
          -DSPF_LIB_DIR=${PROJECT_SOURCE_DIR}/libspf -P ${SPF_LAYERING_CHECK})
add_test(NAME "layering: an include against the graph fails the check"
  COMMAND ${CMAKE_COMMAND} -DSPF_MODULE_GRAPH=${SPF_LAYERING_FIXTURE}/graph.txt
          -DSPF_LIB_DIR=${SPF_LAYERING_FIXTURE}/libspf -P ${SPF_LAYERING_CHECK})
set_tests_properties("layering: an include against the graph fails the check" PROPERTIES
  PASS_REGULAR_EXPRESSION "libspf/low/Low.h:4: includes libspf/high/High.h, but module low does not depend on high")
add_test(NAME "layering: a cyclic module graph fails the check"
  COMMAND ${CMAKE_COMMAND} -DSPF_MODULE_GRAPH=${SPF_LAYERING_FIXTURE}/graph-cycle.txt
          -DSPF_LIB_DIR=${SPF_LAYERING_FIXTURE}/libspf -P ${SPF_LAYERING_CHECK})
set_tests_properties("layering: a cyclic module graph fails the check" PROPERTIES
  PASS_REGULAR_EXPRESSION "the module graph has a cycle through: low, high")
add_test(NAME "layering: a dependency a rule forbids fails the check"
  COMMAND ${CMAKE_COMMAND} -DSPF_MODULE_GRAPH=${SPF_LAYERING_FIXTURE}/graph-forbidden.txt
          -DSPF_LIB_DIR=${SPF_LAYERING_FIXTURE}/libspf -P ${SPF_LAYERING_CHECK})
set_tests_properties("layering: a dependency a rule forbids fails the check" PROPERTIES
  PASS_REGULAR_EXPRESSION "module low must not depend on high, but its dependencies reach it")
