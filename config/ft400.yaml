# The F/T sensor (and tracker) at 400 Hz, each engine stepping once per sample (the velocities'
# Savitzky-Golay window spans signals.savgol_window_s, 0.1 s at every rate). M-Cube is read at
# mcube.rate_hz, 100 Hz, and a model is not cross-tested at another rate than it trained on,
# so use it with the sim datasets only (config/ft_study.yaml); the simulation costs 3.5 times
# as long.
simulate: {timestep_s: 0.0025, mujoco_timestep_s: 0.0025, sample_rate_hz: 400}
