# One Catch2 executable per library module (tests/<module>/ mirrors libspf/<module>/),
# so a module's tests build and run on their own.
find_package(Catch2 REQUIRED)
include(Catch)

add_library(spf_test_main STATIC ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(spf_test_main PUBLIC spf Catch2::Catch2)
target_compile_definitions(spf_test_main PUBLIC
  SPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPF_BINARY_DIR="${PROJECT_BINARY_DIR}")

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
      target_compile_definitions(test_${module} PRIVATE SPF_CLI="$<TARGET_FILE:spf_cli>")
      catch_discover_tests(test_${module} TEST_PREFIX "${module}: "
        WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    endif()
  endif()
endforeach()
