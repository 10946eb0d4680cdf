#pragma once
// Fixture for the layering test: a node library inside src/core/ (a violation).
