// Robustness (output side): see tests/CMakeLists.txt.
#include "cli_harness.h"
