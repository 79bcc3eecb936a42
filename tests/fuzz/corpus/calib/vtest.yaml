# A calibration for OpenCV's sample video vtest.avi (Debian opencv-doc:
# /usr/share/doc/opencv-doc/examples/data/vtest.avi, 768 x 576, a fixed elevated camera).
# Hand-picked: four points on the ground in its first frame — the left and middle traffic cones,
# the lamp post's foot, the tripod's foot — with map coordinates estimated by eye [m]. Nobody
# surveyed the place: the map positions it gives are plausible, not measured.
cameras:
  - name: vtest
    pairs:            # u, v (image px) -> x, y (map m)
      - [170, 195, 0.0, 20.0]
      - [298, 205, 6.0, 19.5]
      - [432, 390, 10.0, 8.0]
      - [495, 470, 13.0, 6.0]
