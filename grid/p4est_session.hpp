// sc and p4est are initialised once per process (MPI first, if no one has), and finalised at
// exit in BUILD-NOTES.md's order. Internal to grid/.
#pragma once

namespace ignis::grid {
void ensure_p4est();
}
