#pragma once
//! \file sim.hpp
//! Umbrella header of the predstop simulation library (predstop::sim).

#include "predstop/sim/errors.hpp"
#include "predstop/sim/paper.hpp"
#include "predstop/sim/sundials.hpp"
#include "predstop/sim/plant.hpp"
#include "predstop/sim/integrator.hpp"
#include "predstop/sim/delay_line.hpp"
#include "predstop/sim/noise.hpp"
#include "predstop/sim/actuation_scatter.hpp"
#include "predstop/sim/angle_disturbance.hpp"
#include "predstop/sim/magnet_params.hpp"
#include "predstop/sim/sensor.hpp"
#include "predstop/sim/magnet_field.hpp"
#include "predstop/sim/magnet_sensor.hpp"
#include "predstop/sim/magnet_decoding.hpp"
#include "predstop/sim/drive.hpp"
#include "predstop/sim/brake_supervision.hpp"
#include "predstop/sim/experiment.hpp"
#include "predstop/sim/open_loop.hpp"
