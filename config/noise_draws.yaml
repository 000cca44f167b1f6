# Train the best configuration (and its learner and ablation comparisons) on three sensor-noise
# draws of every training push instead of one:
#   snakemake --cores 2 --configfile config/noise_draws.yaml
# Snakemake merges this over config/config.yaml, so only this key changes. The pushes a model is
# validated and tested on keep their one draw. Its fits learn from three times the rows: about
# three times the best configuration's fit time (the measured gain: config/README.md, `noise_draws`).
compare:
  best: {noise_draws: 3}
