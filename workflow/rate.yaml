# workflow/rate.yaml -- the rate question: the same Sl (so V_c scaled with U) at four wall
# speeds, U = 0.03, 0.3 and 1 cm/s here and 0.1 cm/s from workflow/paper-paths.yaml (the same
# points, seeds 1 and 2 of its products), at phi 0.622 / Sl 1, phi 0.622 / Sl 0.1 and
# phi 0.671 / Sl 0.01; two seeds, strain 5. Is the state a function of Sl, or of V_c? The
# table of n_C, rho_EE, the label and the inertia number's distribution against U comes from
# the summaries of both campaigns (`quakes diagram --summaries`). The distribution of contact
# sliding speeds inside and between quakes needs snapshots and an analysis that is not
# written yet; these runs write none.
# A campaign (README "A campaign longer than a session"), after workflow/paper-paths.yaml:
#   workflow/campaign.sh workflow/rate.yaml               # and: ... status
outdir: results/rate
products: data-samples/rate
base: simulator/scenes/paper.ini
bin: build/bin
model: sh
seeds: [1, 2]
prepare_model: ch
strain: 5
dt: auto
dt_prepare: 5e-5
sample_strain: 5e-4
sample_every: 100
checkpoint_every: 500000
threads: 1
options: [--integration.dt_safety=0.7]
grid:
  - {phi: [0.622], sl: [0.1, 1], wall_speed: 0.0003}
  - {phi: [0.671], sl: [0.01], wall_speed: 0.0003}
  - {phi: [0.622], sl: [0.1, 1], wall_speed: 0.003}
  - {phi: [0.671], sl: [0.01], wall_speed: 0.003}
  - {phi: [0.622], sl: [0.1, 1], wall_speed: 0.01}
  - {phi: [0.671], sl: [0.01], wall_speed: 0.01}
quakes_options: []
resources:
  prepare: {runtime: 30, mem_mb: 1000}
  shear: {runtime: 480, mem_mb: 1000}
  analyse: {runtime: 10, mem_mb: 2000}
  aggregate: {runtime: 30, mem_mb: 4000}
