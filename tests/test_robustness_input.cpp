// Robustness (input side): see tests/CMakeLists.txt.
#include "cli_harness.h"
