include(GoogleTest)

set(IGNIS_TEST_ENV "")
set(IGNIS_MPI_TEST_ENV "")
if(IGNIS_SANITIZE)
  # MPI's runtime leaks at initialisation; the suppressions name only those libraries.
  set(IGNIS_TEST_ENV "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/cmake/lsan.supp")
  # A test that starts MPI (p4est, PETSc) also leaks from MPI's dynamically loaded
  # components, unloaded by then, which no suppression can name: no leak detection there.
  set(IGNIS_MPI_TEST_ENV "ASAN_OPTIONS=detect_leaks=0")
endif()

function(ignis_test_with_env name env)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "${env}")
endfunction()

function(ignis_test name)
  ignis_test_with_env(${name} "${IGNIS_TEST_ENV}" ${ARGN})
endfunction()

function(ignis_mpi_test name)
  ignis_test_with_env(${name} "${IGNIS_MPI_TEST_ENV}" ${ARGN})
endfunction()

# A test of code that runs on several MPI ranks: its own main starts MPI, and it runs as
# name_np1 and name_np2 under mpiexec (registered only with IGNIS_WITH_MPI_TESTS). ctest -j
# counts the two ranks (PROCESSORS), so it does not run one beside them.
function(ignis_ranks_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest)
  if(NOT IGNIS_WITH_MPI_TESTS)
    return()
  endif()
  if(NOT MPIEXEC_EXECUTABLE)
    message(WARNING "no mpiexec found: ${name} is not registered (IGNIS_WITH_MPI_TESTS)")
    return()
  endif()
  foreach(np 1 2)
    add_test(NAME ${name}_np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --allow-run-as-root --oversubscribe
                     --bind-to none ${MPIEXEC_PREFLAGS} $<TARGET_FILE:${name}> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(${name}_np${np} PROPERTIES TIMEOUT 600 PROCESSORS ${np}
                         ENVIRONMENT "${IGNIS_MPI_TEST_ENV}")
  endforeach()
endfunction()

ignis_test(kernel_test ignis_particles)
ignis_test(neighbours_test ignis_particles)
ignis_test(smoothing_length_test ignis_particles)
ignis_test(contact_core_test ignis_particles)
ignis_test(elastic_plastic_test ignis_core)
ignis_test(materials_test ignis_materials)
ignis_test(reaction_test ignis_materials)
ignis_test(strength_test ignis_materials)
ignis_test(verification_test ignis_verification)
ignis_test(gas_dynamics_test ignis_core ignis_verification)
ignis_test(compare_test ignis_core)
ignis_test(deck_test ignis_core)
ignis_test(json_test ignis_core)
ignis_test(shock_test ignis_core)
ignis_test(run_test ignis_core)
ignis_test(reactive_run_test ignis_core)
ignis_test(moving_domain_test ignis_core)
ignis_test(flyer_2d_3d_test ignis_core)
ignis_mpi_test(dependencies_test ignis_grid ignis_coupling)
ignis_mpi_test(h_field_test ignis_coupling)
target_compile_definitions(deck_test PRIVATE IGNIS_BINARY="$<TARGET_FILE:ignis>"
                           IGNIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(run_test PRIVATE IGNIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(deck_test ignis)
ignis_test(golden_test ignis_core)
target_compile_definitions(golden_test PRIVATE IGNIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ignis_test(explosives_test ignis_materials)
ignis_test(material_table_test ignis_core)
target_compile_definitions(material_table_test PRIVATE IGNIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME verify_gas_tool COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/test_verify_gas.py)
target_compile_definitions(gas_dynamics_test PRIVATE IGNIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ignis_test(pair_terms_test ignis_particles)
ignis_test(output_test ignis_core)
ignis_ranks_test(snapshot_mpi_test ignis_core)
add_test(NAME restart_after_kill COMMAND bash ${PROJECT_SOURCE_DIR}/tests/restart_after_kill.sh $<TARGET_FILE:ignis> ${PROJECT_SOURCE_DIR})
# 2D in mode ahead, regularised less often than the periodic sort: the restarted run sorts
# along the forest's curve as the uninterrupted one (without it in the checkpoint, the gauges
# and the snapshots after the restart differed).
add_test(NAME restart_after_kill_ahead_2d
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/restart_after_kill.sh $<TARGET_FILE:ignis> ${PROJECT_SOURCE_DIR}
                 tests/decks/critical_2d.toml resolution.mode=ahead resolution.regularise_every=150
                 time.end_us=0.2 output.snapshots=true output.snapshot_interval_us=0.02)
add_test(NAME xdmf_readers COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/xdmf_readers.py $<TARGET_FILE:ignis> ${PROJECT_SOURCE_DIR})
ignis_test(sweep_test ignis_core)
target_compile_definitions(sweep_test PRIVATE IGNIS_BINARY="$<TARGET_FILE:ignis>"
                           IGNIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(sweep_test ignis)
ignis_mpi_test(grid_test ignis_grid)
ignis_mpi_test(adaptive_test ignis_grid ignis_particles)
ignis_mpi_test(transfer_test ignis_grid ignis_particles)  # ignis_grid: MPI's headers (coupling/sharing.hpp)
add_test(NAME artefacts_tool COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/test_artefacts.py)
ignis_ranks_test(distributed_test ignis_core)
if(IGNIS_WITH_MPI_TESTS AND MPIEXEC_EXECUTABLE)
  add_test(NAME critical_over_ranks
           COMMAND ${PROJECT_SOURCE_DIR}/tests/critical_over_ranks.sh $<TARGET_FILE:ignis>
                   ${PROJECT_SOURCE_DIR}/tests/decks/critical_2d.toml)
  add_test(NAME run_over_ranks
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/run_over_ranks.py $<TARGET_FILE:ignis>
                   ${PROJECT_SOURCE_DIR}/tests/decks/critical_2d.toml)
  add_test(NAME restart_over_ranks
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/restart_over_ranks.sh $<TARGET_FILE:ignis> ${PROJECT_SOURCE_DIR})
  # Mode ahead with a band too short for its waves: disturbed particles coarser than their
  # leaf are split, and their children's ids are numbered by their parents' ids, the same on
  # any number of ranks (rank order gave other ids and failed this).
  add_test(NAME split_over_ranks
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/run_over_ranks.py $<TARGET_FILE:ignis>
                   ${PROJECT_SOURCE_DIR}/tests/decks/critical_2d.toml --expect-split resolution.mode=ahead
                   resolution.regularise_every=100 resolution.lead_factor=0.05)
  # Section 6.2's moving domain over the ranks: the reserve, both buffers and the ledger.
  add_test(NAME open_domain_over_ranks
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/run_over_ranks.py $<TARGET_FILE:ignis>
                   ${PROJECT_SOURCE_DIR}/tests/decks/open_domain_2d.toml time.end_us=0.2 output.snapshot_interval_us=0.05)
  add_test(NAME open_domain_over_ranks_3d  # a lattice's layers in the outflow buffer, both lateral faces open
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/run_over_ranks.py $<TARGET_FILE:ignis>
                   ${PROJECT_SOURCE_DIR}/tests/decks/open_domain_2d.toml time.end_us=0.15 output.snapshot_interval_us=0.05
                   scene.kind=flyer_3d domain.symmetry=quarter pellet.width_mm=0.8 pellet.length_mm=1.0
                   resolution.d_over_dx=4 gauges.positions_mm=[0.02,0.2,0.4] domain.outflow_distance_um=200)
  add_test(NAME open_domain_restart_over_ranks
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/restart_over_ranks.sh $<TARGET_FILE:ignis> ${PROJECT_SOURCE_DIR}
                   ${PROJECT_SOURCE_DIR}/tests/decks/open_domain_2d.toml 2)
  # Quiet material is merged by the cells of its initial positions, whose particles may lie on
  # two ranks: a distributed run refuses it before it starts (exit 64, the key named).
  add_test(NAME quiet_material_refused_over_ranks
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:ignis> run
                   ${PROJECT_SOURCE_DIR}/tests/decks/critical_2d.toml --overwrite --out ${CMAKE_CURRENT_BINARY_DIR}/quiet_refused
                   --set resolution.mode=ahead --set resolution.coarsen_burnt=true)
  set_tests_properties(quiet_material_refused_over_ranks PROPERTIES PASS_REGULAR_EXPRESSION "coarsens no quiet material \\(resolution.coarsen_burnt" PROCESSORS 2)
  set_tests_properties(critical_over_ranks run_over_ranks split_over_ranks restart_over_ranks open_domain_over_ranks
                       open_domain_over_ranks_3d open_domain_restart_over_ranks PROPERTIES TIMEOUT 600 PROCESSORS 2)
endif()
