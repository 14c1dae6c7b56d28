# Magnet decoder, calibration and speed observers (eq. 11; docs/design.md §5).
predstop_add_gtest(test_magnet_decoder test_magnet_decoder.cpp)
predstop_add_gtest(test_calibration test_calibration.cpp)
predstop_add_gtest(test_observers test_observers.cpp)
