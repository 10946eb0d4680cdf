#pragma once
// Fixture for the layering test: includes a library above it (a violation).
#include "high/high.hpp"
#include <lcm/lcm-cpp.hpp>
