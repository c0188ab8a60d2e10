# cfg/camera.yaml for a GPS whose error is biased over tens of seconds (paper 2's gm model,
# cfg/sim/stress-gps-bias.yaml): consecutive fixes are not independent evidence of the
# corridor, so the corridor switch needs far more of it, and the scan keeps the paper's weight.
base: camera.yaml
likelihood:
  obs_scale: 1
aliasing:
  switch_threshold: 60  # [nats], as if independent: >= 14 s of a one-corridor disagreement
