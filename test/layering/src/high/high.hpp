#pragma once
// Fixture for the layering test: a node library using the one below it (allowed).
#include "low/low.hpp"
#include "forearm/imu_t.hpp"
