# The reverse twin of paper-realistic.yaml: the same world, sensors and errors, driven from
# the other end.
base: paper-realistic.yaml
name: paper-realistic-reverse
trajectory:
  direction: reverse
