// The 3D partition: grid/partition_p4est.cpp compiled with p4est's 2D-to-3D macros.
#include <p4est_to_p8est.h>

#include "grid/partition_p4est.cpp"  // NOLINT(bugprone-suspicious-include)
