// The 3D forest: grid/forest_p4est.cpp compiled with p4est's 2D-to-3D macros, as p4est
// builds p8est from its own sources.
#include <p4est_to_p8est.h>

#include "grid/forest_p4est.cpp"  // NOLINT(bugprone-suspicious-include)
