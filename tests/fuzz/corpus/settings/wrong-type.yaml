tracker:
  particles: 1.5
