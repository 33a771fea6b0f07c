# workflow/paper.yaml -- the paper's whole SH state diagram (its Fig. 3), sized for a cluster:
# 16 packing fractions, Z0 = 14 d ... 20 d in steps of 0.4 d (0.641 and 0.622 are the paper's
# own values in place of 0.639 and 0.624), 13 slipperiness values 1e-3 ... 1e3, 10 seeds,
# strain 30, the paper's U = 0.1 cm/s: 2080 shear runs. Each is some 1e8 steps of the paper's
# box: about 1-7 hours on one core of the machine described in README "Speed" (dt = auto at
# the default safety 0.5), so budget 6-12 h per job on a cluster and about 10^4 core-hours in all.
#   snakemake --snakefile workflow/Snakefile --configfile workflow/paper.yaml --slurm --jobs 200 \
#     --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
# The CH diagram of Fig. 2a is workflow/paper-ch.yaml.
outdir: results/paper
base: simulator/scenes/paper.ini
bin: build/bin
model: sh
phi: [0.767, 0.745, 0.725, 0.706, 0.688, 0.671, 0.655, 0.641, 0.622, 0.61, 0.596, 0.583, 0.571, 0.559, 0.548, 0.537]
sl: [0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1, 3, 10, 30, 100, 300, 1000]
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
