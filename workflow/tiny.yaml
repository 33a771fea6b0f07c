# workflow/tiny.yaml -- a 2 x 2 grid of the tiny scene (two phi, two Sl, one seed) that runs
# through every stage in a few minutes on 2 cores; the tests use it.
#   snakemake --snakefile workflow/Snakefile --configfile workflow/tiny.yaml --config outdir=DIR --cores 2
outdir: results/tiny            # relative paths are taken from the working directory
base: simulator/scenes/tiny.ini # relative to the repository root
bin: build/bin
model: sh                       # sh: the grid's friction parameter is sl; ch: mu0
phi: [0.64, 0.671]
sl: [0.01, 1]
seeds: [1]
prepare_model: ch               # contact law of the shared preparation (independent of sl)
strain: 0.05                    # shear strain per run
wall_speed: 0.01                # m/s, U
dt: auto                        # integration.dt (a time in s, or auto)
dt_prepare: 5e-5                # s, compression and rest
sample_strain: 5e-4             # dt = auto: strain between samples
sample_every: 100               # fixed dt: steps between samples
checkpoint_every: 20000         # steps
threads: 1                      # per run
options: []                     # more --section.key=value for every shear run
prepare_options: []
quakes_options: []              # options of quakes summary / diagram
resources:                      # per rule, for --slurm: runtime in minutes, mem_mb
  prepare: {runtime: 10, mem_mb: 500}
  shear: {runtime: 10, mem_mb: 500}
  analyse: {runtime: 5, mem_mb: 500}
  aggregate: {runtime: 5, mem_mb: 500}
