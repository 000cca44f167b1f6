# Run the M-Cube half on a real copy of the dataset (Yu et al., IROS 2016) instead of the stand-in:
#   snakemake --cores 2 --configfile config/mcube_real.yaml
# Snakemake merges this over config/config.yaml, so only these keys change. Edit `root`.
mcube:
  source: path
  root: /data/mcube  # laid out as <root>/<surface>/<shape>/motion_*.h5 (or <shape>_h5.zip)
