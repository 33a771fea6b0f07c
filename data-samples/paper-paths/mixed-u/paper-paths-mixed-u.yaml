# The config of the earlier, mixed-wall-speed table (workflow/paper-paths.yaml at commit efbc743),
# kept with the table it made. Superseded by workflow/paper-paths.yaml (U = 0.1 cm/s everywhere).
# workflow/paper-paths.yaml -- the paper's two paths of constant packing fraction (its Figs. 3
# right, 4 and 7): phi = 0.671 and 0.622 in the paper's box (simulator/scenes/paper.ini), SH
# friction with mu(0) = 1, alpha = 1, along Sl. Sized for a 2-core machine: two seeds and
# strain 5 per run (the paper shears to >= 30). Wall speeds as README "Regimes": U = 1 cm/s, and
# the paper's 0.1 cm/s at phi 0.622 and Sl >= 1, where 1 cm/s came close to the inertial bound.
# dt = auto with dt_safety 0.7, which the accuracy study (README "Error against run time")
# found within the statistical errors of a step 8 times smaller at phi 0.671.
#   snakemake --snakefile workflow/Snakefile --configfile workflow/paper-paths.yaml --cores 2
outdir: results/paper-paths
base: simulator/scenes/paper.ini
bin: build/bin
model: sh
seeds: [1, 2]
prepare_model: ch
strain: 5
dt: auto
dt_prepare: 5e-5
sample_strain: 5e-4               # about 12 samples per increment interval dt_q = 0.006
sample_every: 100
checkpoint_every: 500000
threads: 1
options: [--integration.dt_safety=0.7]
grid:
  - {phi: [0.671], sl: [0.01, 0.1, 1, 10], wall_speed: 0.01}
  - {phi: [0.622], sl: [0.01, 0.1], wall_speed: 0.01}
  - {phi: [0.622], sl: [1, 10, 100], wall_speed: 0.001}
quakes_options: []
resources:                        # minutes and MB per job on a cluster
  prepare: {runtime: 30, mem_mb: 1000}
  shear: {runtime: 120, mem_mb: 1000}
  analyse: {runtime: 10, mem_mb: 2000}
  aggregate: {runtime: 30, mem_mb: 4000}
