detection:
  voxel: 0.06
  classifier: opencv
tracking:
  particles: 300
  no-partial-views: true
