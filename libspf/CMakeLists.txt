# The library: one module per directory (libspf/<module>/), each an OBJECT library that names
# the modules it builds on, all combined into the one shared object libspf.so so that the stock
# MRPT apps can load it (LD_PRELOAD / rawlog-edit -p) and find our map and observation classes.
#
# A module may include its own headers and those of the modules listed in its DEPENDS, nothing
# else; a module can only depend on modules declared above it, so the graph has no cycles. The
# test "layering: ..." (cmake/CheckLayering.cmake) checks every #include "libspf/<module>/..."
# against this graph. Sources are globbed per module: adding a file to a module needs no edit
# here; adding a module does. The modules, bottom-up, and what they hold: docs/architecture.md.

# What every module compiles and links against (third-party libraries).
add_library(spf_external INTERFACE)
target_include_directories(spf_external INTERFACE ${PROJECT_SOURCE_DIR})
target_include_directories(spf_external SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(spf_external INTERFACE
  mrpt::maps mrpt::obs mrpt::slam mrpt::topography
  GDAL::GDAL ${OpenCV_LIBS} yaml-cpp Eigen3::Eigen ZLIB::ZLIB PkgConfig::LZ4)

set(SPF_MODULE_GRAPH_FILE ${PROJECT_BINARY_DIR}/spf_module_graph.txt)
file(WRITE ${SPF_MODULE_GRAPH_FILE} "# module: the modules it may include (generated from libspf/CMakeLists.txt)\n")
set_property(GLOBAL PROPERTY SPF_MODULES "")

# spf_module(NAME [DEPENDS module...]): the OBJECT library spf_NAME from libspf/NAME/**.cpp.
function(spf_module name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "DEPENDS")
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    message(FATAL_ERROR "libspf/${name}: a module without sources")
  endif()
  add_library(spf_${name} OBJECT ${sources})
  target_compile_definitions(spf_${name} PRIVATE spf_EXPORTS)
  # Calls inside the library go straight to their target and can be inlined (GCC otherwise
  # routes them through the PLT, in case another object interposes the symbol): the ray
  # cast's per-ray result was built by such a call, once for every ray of every particle.
  target_compile_options(spf_${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
  target_link_libraries(spf_${name} PUBLIC spf_external)
  foreach(dep IN LISTS arg_DEPENDS)
    if(NOT TARGET spf_${dep})
      message(FATAL_ERROR "libspf/${name} depends on '${dep}', which is not a module declared above it")
    endif()
    target_link_libraries(spf_${name} PUBLIC spf_${dep})
  endforeach()
  set_property(GLOBAL APPEND PROPERTY SPF_MODULES ${name})
  string(REPLACE ";" " " deps "${arg_DEPENDS}")
  file(APPEND ${SPF_MODULE_GRAPH_FILE} "${name}: ${deps}\n")
endfunction()

spf_module(core)                                  # errors, types, YAML options reader
spf_module(geo         DEPENDS core)              # WGS84 <-> local ENU, survey files (GDAL)
spf_module(gps         DEPENDS core)              # GPS error models
spf_module(geometry    DEPENDS core geo)          # map content, ray casting, rows, alignment
spf_module(obs         DEPENDS core geo)          # MRPT observation classes
spf_module(likelihood  DEPENDS core geo geometry obs)
spf_module(map         DEPENDS core geo geometry likelihood)
spf_module(io          DEPENDS core geo gps obs)  # dataset folders, rawlogs, TUM files
spf_module(frontend    DEPENDS core geometry io obs)
spf_module(eval        DEPENDS core geometry io)
spf_module(localization DEPENDS core frontend geometry io likelihood map obs)  # the online localiser
spf_module(run         DEPENDS core eval frontend geometry io likelihood localization map obs)  # spf localize: files in, files out
spf_module(sim         DEPENDS core eval frontend geo geometry gps io map obs)
spf_module(baseline    DEPENDS core eval geo io obs)

# spf_forbid(NAME module...): NAME must not depend on these modules, not even through its
# dependencies (checked by the layering test).
function(spf_forbid name)
  string(REPLACE ";" " " forbidden "${ARGN}")
  file(APPEND ${SPF_MODULE_GRAPH_FILE} "!${name}: ${forbidden}\n")
endfunction()
# The localiser runs online, without ground truth: it never uses the evaluation. Geometry
# both need (rows, corridors, alignment) lives below both, in geometry.
spf_forbid(localization eval)
spf_forbid(likelihood eval)

# Every directory of libspf/ must be a declared module (or its sources would be left out).
get_property(spf_modules GLOBAL PROPERTY SPF_MODULES)
file(GLOB spf_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS spf_dirs)
  get_filename_component(dir_name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND NOT dir_name IN_LIST spf_modules)
    message(FATAL_ERROR "libspf/${dir_name} is not declared with spf_module() in libspf/CMakeLists.txt")
  endif()
endforeach()

# The shared library: every module's objects plus the class registration (which sees them all).
add_library(spf SHARED ${CMAKE_CURRENT_SOURCE_DIR}/Registration.cpp)
foreach(module IN LISTS spf_modules)
  target_sources(spf PRIVATE $<TARGET_OBJECTS:spf_${module}>)
endforeach()
target_link_libraries(spf PUBLIC spf_external)
