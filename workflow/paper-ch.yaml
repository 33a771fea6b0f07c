# workflow/paper-ch.yaml -- the paper's Coulomb-Hertz diagram (its Fig. 2a: mean n_C against
# mu0 per phi), sized for a cluster: the 16 packing fractions of workflow/paper.yaml, mu0 =
# 0.001 ... 2 as the paper scans it, 10 seeds, strain 30, U = 0.1 cm/s: 1440 shear runs, each
# some 1-7 core-hours (workflow/paper.yaml says how that was estimated).
#   snakemake --snakefile workflow/Snakefile --configfile workflow/paper-ch.yaml --slurm --jobs 200 \
#     --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
outdir: results/paper-ch
base: simulator/scenes/paper.ini
bin: build/bin
model: ch
phi: [0.767, 0.745, 0.725, 0.706, 0.688, 0.671, 0.655, 0.641, 0.622, 0.61, 0.596, 0.583, 0.571, 0.559, 0.548, 0.537]
mu0: [0.001, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
prepare_model: ch
strain: 30
wall_speed: 0.001
dt: auto
dt_prepare: 5e-5
sample_strain: 5e-4
sample_every: 100
checkpoint_every: 2000000
threads: 1
options: []
quakes_options: []
resources:
  prepare: {runtime: 60, mem_mb: 1000}
  shear: {runtime: 720, mem_mb: 1500}
  analyse: {runtime: 30, mem_mb: 4000}
  aggregate: {runtime: 120, mem_mb: 16000}
