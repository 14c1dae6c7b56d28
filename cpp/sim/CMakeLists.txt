# predstop::sim — the compiled simulation library: the stiff plant on SUNDIALS CVODE, the sensor
# model, the drive and the closed-loop experiment engine. Links the header-only core.
find_package(SUNDIALS REQUIRED)

add_library(predstop_sim STATIC
  src/actuation_scatter.cpp
  src/angle_disturbance.cpp
  src/blend_trim.cpp
  src/brake_supervision.cpp
  src/controller_belief.cpp
  src/current_sensor.cpp
  src/delay_line.cpp
  src/drive.cpp
  src/drive_identification.cpp
  src/experiment.cpp
  src/experiment_config.cpp
  src/integrator.cpp
  src/voltage_response.cpp
  src/magnet_decoding.cpp
  src/magnet_field.cpp
  src/magnet_params.cpp
  src/magnet_sensor.cpp
  src/noise.cpp
  src/open_loop.cpp
  src/plant.cpp
  src/replay.cpp
  src/selected_controller.cpp
  src/sensor.cpp
  src/stop_loop.cpp
  src/sundials.cpp)
add_library(predstop::sim ALIAS predstop_sim)
set_target_properties(predstop_sim PROPERTIES
  EXPORT_NAME sim
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(predstop_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(predstop_sim PUBLIC cxx_std_17)
target_link_libraries(predstop_sim
  PUBLIC predstop::predstop
         SUNDIALS::cvode_shared
         SUNDIALS::nvecserial_shared
         SUNDIALS::sunmatrixdense_shared
  # Build-only: warnings must not leak into the export set (a static library exports its private
  # link dependencies).
  PRIVATE $<BUILD_INTERFACE:predstop_warnings>)

install(TARGETS predstop_sim EXPORT predstopTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel)
install(DIRECTORY include/predstop/sim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/predstop
  COMPONENT devel)
