find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(_core MODULE
  module.cpp
  core.cpp
  drive.cpp
  errors.cpp
  identification.cpp
  magnet.cpp)
target_link_libraries(_core PRIVATE predstop::predstop predstop_warnings)
if(TARGET predstop_sim)
  target_sources(_core PRIVATE sim.cpp replay.cpp)
  target_link_libraries(_core PRIVATE predstop::sim)
  target_compile_definitions(_core PRIVATE PREDSTOP_BINDINGS_HAVE_SIM=1)
endif()
target_compile_definitions(_core PRIVATE PREDSTOP_VERSION="${PROJECT_VERSION}")
install(TARGETS _core LIBRARY DESTINATION predstop COMPONENT python)
