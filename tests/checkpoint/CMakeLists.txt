# Checkpoint and restart (issue 12, label "checkpoint", run by .ci/run):
# tests/checkpoint/resume_check.py says what each case requires. The scene
# is the seed-like hard case: the coupled axisymmetric Hanchak slab struck
# at 1058 m/s, perforated, with about 2,000 cracks and 700 released
# particles (680 steps, a checkpoint every 50).
set(SPALL_RESUME_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/resume_check.py)
set(SPALL_RESUME_HANCHAK
  --scene ${CMAKE_SOURCE_DIR}/parameter_files/hanchak-48MPa-axisymmetric-coupled.prm
  --set "Projectile/Striking velocity=1058" --set "Time/End time=4.06e-4"
  --set "Checkpoint/Step interval=50"
  --set "Output/Write particles=false" --set "Output/Write FE mesh=false")

# spall_resume_test(<name> <resume_check.py arguments>...)
function(spall_resume_test name)
  add_test(NAME checkpoint/${name}
    COMMAND ${SPALL_PYTHON3} ${SPALL_RESUME_CHECK} ${ARGN}
      --spall $<TARGET_FILE:spall-bin> --work ${name})
  set_tests_properties(checkpoint/${name} PROPERTIES
    LABELS checkpoint TIMEOUT 300)
endfunction()

add_test(NAME checkpoint/comparison_self_test
  COMMAND ${SPALL_PYTHON3} ${SPALL_RESUME_CHECK} self-test)
set_tests_properties(checkpoint/comparison_self_test PROPERTIES
  LABELS checkpoint)

# Killed (SIGKILL) at about half its steps, resumed: the same summary.json
# (1e-12) and statistics.csv (bytes) as the uninterrupted run.
spall_resume_test(killed_coupled_impact killed ${SPALL_RESUME_HANCHAK})
# The same with reduced FE integration and viscous hourglass control, whose
# hourglass displacements of the last step are state (mutation
# checkpoint-hourglass-rates: not saved, the resumed run differs).
spall_resume_test(killed_coupled_impact_reduced killed ${SPALL_RESUME_HANCHAK}
  --set "FE/Integration=reduced" --set "FE/Hourglass control=viscous")
# A checkpoint write interrupted halfway leaves the last one whole.
spall_resume_test(interrupted_write_coupled_impact interrupted-write
  ${SPALL_RESUME_HANCHAK})
# No checkpoint, a changed scene, a corrupt and a truncated checkpoint.
spall_resume_test(resume_errors errors ${SPALL_RESUME_HANCHAK})

# The same in 3D: the quarter Hanchak slab, coupled, at 8 mm (1,817
# particles, 1,816 cracks, constraint rows solved by conjugate gradients
# between refactorisations), 108 steps, a checkpoint every 15 (at every
# 20 the counter of the solver's work happens not to matter at the
# interrupted checkpoint, and the mutation checkpoint-solver-work survives).
spall_resume_test(interrupted_write_3d_coupled_impact interrupted-write
  --scene ${CMAKE_SOURCE_DIR}/parameter_files/hanchak-48MPa-3d-quarter-coupled.prm
  --set "Geometry/Mesh/Mesh size=0.008" --set "Projectile/Striking velocity=1058"
  --set "Time/End time=1.5e-4" --set "Checkpoint/Step interval=15"
  --set "Output/Write particles=false" --set "Output/Write FE mesh=false")

# Subcycling: checkpoints every 75 steps, mid-cycle (cycles of 4 steps),
# hold the nodes' held forces, the cycling and the levels' steps (the graded
# beam, coupled, 3,000 steps).
spall_resume_test(killed_subcycling killed
  --scene ${CMAKE_SOURCE_DIR}/parameter_files/free-vibration-coupled-graded.prm
  --set "Time/Maximum number of steps=3000" --set "Checkpoint/Step interval=75"
  --set "Output/Write particles=false" --set "Output/Write FE mesh=false")

# Distributed FE on 2 MPI ranks: a file per rank, killed and resumed (the
# wave bar as pure FE, 902 steps, a checkpoint every 10).
spall_resume_test(killed_fe_two_ranks killed --mpi 2
  --scene ${CMAKE_SOURCE_DIR}/parameter_files/wave-bar-efg.prm
  --set "Discretization=fe" --set "Output/Probe points="
  --set "Time/End time=2e-3" --set "Checkpoint/Step interval=10"
  --set "Output/Write particles=false" --set "Output/Write FE mesh=false")

# Re-based rows (large deformation): their patterns and bases are state.
spall_resume_test(interrupted_write_rebasing interrupted-write
  --scene ${CMAKE_SOURCE_DIR}/parameter_files/block-compression-rebasing.prm
  --set "Checkpoint/Step interval=100"
  --set "Output/Write particles=false" --set "Output/Write FE mesh=false")
