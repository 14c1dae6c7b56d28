#pragma once
//! \file predstop.hpp
//! Umbrella header of the predstop real-time core.

#include "predstop/types.hpp"
#include "predstop/kinematics.hpp"
#include "predstop/event_time.hpp"
#include "predstop/predictive_stop.hpp"
#include "predstop/drive_model.hpp"
#include "predstop/drive_aware_stop.hpp"
#include "predstop/reactive_stop.hpp"
#include "predstop/ramp_stop.hpp"
#include "predstop/blend_landing.hpp"
#include "predstop/pid.hpp"
#include "predstop/brake_monitor.hpp"
#include "predstop/observer.hpp"
#include "predstop/kalman_observer.hpp"
#include "predstop/current_observer.hpp"
#include "predstop/magnet_decoder.hpp"
#include "predstop/calibration.hpp"
#include "predstop/identification.hpp"
#include "predstop/adaptation.hpp"
#include "predstop/bridge_cutoff.hpp"
