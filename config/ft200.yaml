# The F/T sensor (and tracker) at 200 Hz, each engine stepping once per sample (the velocities'
# Savitzky-Golay window spans signals.savgol_window_s, 0.1 s at every rate). As config/ft400.yaml,
# use it after config/ft_study.yaml (sim datasets only).
simulate: {timestep_s: 0.005, mujoco_timestep_s: 0.005, sample_rate_hz: 200}
