# Local runs: `snakemake` picks this profile up by itself.
cores: 2
printshellcmds: true
show-failed-logs: true
