# workflow/ch-line.yaml -- the CH line of the paper's Fig. 2a at its two paths' packing
# fractions, phi = 0.671 and 0.622, at its U = 0.1 cm/s: mean n_C against mu0 (which should
# run from near the frictionless isostatic 6 at mu0 -> 0 towards the mu -> infinity value 4),
# and the check that no CH run quakes (its Fig. 2b). Two seeds, strain 2 (the issue's size).
# A campaign (README "A campaign longer than a session"), run after workflow/paper-paths.yaml:
#   workflow/campaign.sh workflow/ch-line.yaml            # and: ... status
outdir: results/ch-line
products: data-samples/ch-line/u0.1
base: simulator/scenes/paper.ini
bin: build/bin
model: ch
phi: [0.671, 0.622]
mu0: [0.001, 0.01, 0.1, 0.2, 0.5, 1, 2]
seeds: [1, 2]
prepare_model: ch
strain: 2
wall_speed: 0.001
dt: auto
dt_prepare: 5e-5
sample_strain: 5e-4
sample_every: 100
checkpoint_every: 500000
threads: 1
options: [--integration.dt_safety=0.7]
quakes_options: []
resources:
  prepare: {runtime: 30, mem_mb: 1000}
  shear: {runtime: 120, mem_mb: 1000}
  analyse: {runtime: 10, mem_mb: 2000}
  aggregate: {runtime: 30, mem_mb: 4000}
