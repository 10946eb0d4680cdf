#pragma once
// Fixture for the layering test: a pure library that includes only itself.
#include "low/other.hpp"
