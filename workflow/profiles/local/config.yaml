# Snakemake profile for one machine: one test per core.
#   snakemake -s workflow/Snakefile --profile workflow/profiles/local --config out=results/paper
cores: all
keep-going: true
rerun-incomplete: true
printshellcmds: true
