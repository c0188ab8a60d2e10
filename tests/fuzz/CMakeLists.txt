# libFuzzer harnesses (clang, -DSPF_FUZZ=ON; scripts/fuzz.sh builds and runs them). Each
# fuzz_<name>.cpp is one executable; its seed corpus is corpus/<name>/.
file(GLOB SPF_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source ${SPF_FUZZ_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE spf)
  target_compile_definitions(${name} PRIVATE SPF_LIBFUZZER)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
