# workflow/paper-paths.yaml -- the paper's two paths of constant packing fraction (its Figs. 3
# right, 4 and 7) at the paper's own wall speed U = 0.1 cm/s, everywhere: phi = 0.671 and 0.622
# in the paper's box (simulator/scenes/paper.ini), SH friction with mu(0) = 1, alpha = 1,
# along Sl (V_c = U / Sl). Three seeds and strain 5 per run (the paper: >= 30 and 10 seeds;
# workflow/paper.yaml). dt = auto with dt_safety 0.7 (docs/accuracy.md).
# A campaign of many sessions: each finished point's products are committed under
# data-samples/paper-paths/u0.1/points/ and never rerun. Run and inspect it with
#   workflow/campaign.sh workflow/paper-paths.yaml          # seed 1 of every point first, then 2, 3
#   workflow/campaign.sh workflow/paper-paths.yaml status   # done / left, core-hours
outdir: results/paper-paths
products: data-samples/paper-paths/u0.1
base: simulator/scenes/paper.ini
bin: build/bin
model: sh
seeds: [1, 2, 3]
prepare_model: ch
strain: 5
wall_speed: 0.001
dt: auto
dt_prepare: 5e-5
sample_strain: 5e-4               # about 12 samples per increment interval dt_q = 0.006
sample_every: 100
checkpoint_every: 500000
threads: 1
options: [--integration.dt_safety=0.7]
grid:
  - {phi: [0.671], sl: [0.001, 0.01, 0.1, 1, 10]}
  - {phi: [0.622], sl: [0.001, 0.01, 0.02, 0.03, 0.05, 0.1, 0.3, 1, 10, 100]}
quakes_options: []
resources:                        # minutes and MB per job on a cluster
  prepare: {runtime: 30, mem_mb: 1000}
  shear: {runtime: 240, mem_mb: 1000}
  analyse: {runtime: 10, mem_mb: 2000}
  aggregate: {runtime: 30, mem_mb: 4000}
# the three scatter plots of drho_EE/mean against dn_C (the paper's Fig. 4): Type-I, the
# crossover, Type-II along phi = 0.622
scatter: [phi0.622_sh_sl0.01_u0.001_s1, phi0.622_sh_sl0.05_u0.001_s1, phi0.622_sh_sl1_u0.001_s1]
