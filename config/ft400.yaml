# The F/T sensor (and tracker) at 400 Hz, each engine stepping once per sample, the velocities'
# Savitzky-Golay window the same 0.1 s as 11 samples at 100 Hz. The window counts samples of
# every dataset, and M-Cube records at 100 Hz, so use it with the sim datasets only
# (config/ft_study.yaml); the simulation costs 3.5 times as long.
simulate: {timestep_s: 0.0025, mujoco_timestep_s: 0.0025, sample_rate_hz: 400}
signals: {savgol_window: 41}
