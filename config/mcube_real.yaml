# Run the M-Cube half on a real copy of the dataset (Yu et al., IROS 2016) instead of the stand-in:
#   snakemake --cores 2 --configfile config/mcube_real.yaml
# Snakemake merges this over config/config.yaml, so only these keys change. Edit `root`.
# The copy is read as it ships: <root>/<surface>/<shape>/<shape>_h5.zip (loose .h5/.json files
# below <shape>/ too, and the authors' straight_push_rep/<surface>/<shape>/<reptype>/ tree).
# The ingest checks the reader's conventions on the data and stops if they do not fit; see
# config/README.md ("The self-check").
mcube:
  source: path
  root: /data/mcube
