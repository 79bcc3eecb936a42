tracker:
  particles: 100
tracker:
  particles: 200
