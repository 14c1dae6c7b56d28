# GoogleTest suites of the simulation library (included from CMakeLists.txt when present).
if(TARGET predstop::sim)
  predstop_add_gtest(test_sim_plant test_sim_plant.cpp LIBS predstop::sim)
  predstop_add_gtest(test_sim_integrator test_sim_integrator.cpp LIBS predstop::sim)
  predstop_add_gtest(test_sim_sensor test_sim_sensor.cpp LIBS predstop::sim)
  predstop_add_gtest(test_sim_magnet_sensor test_sim_magnet_sensor.cpp LIBS predstop::sim)
  predstop_add_gtest(test_sim_experiment test_sim_experiment.cpp LIBS predstop::sim)
  predstop_add_gtest(test_sim_magnet_loop test_sim_magnet_loop.cpp LIBS predstop::sim)
  predstop_add_gtest(test_sim_drive_aware test_sim_drive_aware.cpp LIBS predstop::sim)
  predstop_add_gtest(test_sim_replay test_sim_replay.cpp LIBS predstop::sim)
  # Replaces malloc for the whole binary, so it lives in a binary of its own.
  predstop_add_malloc_counting_gtest(test_sim_allocation test_sim_allocation.cpp LIBS predstop::sim)
endif()
