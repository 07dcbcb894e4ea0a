# PROVISIONAL detection table - NOT calibrated: kept for the search's own tests.
#
# d(c, s) for a cell in view and not occluded: detection rate per recognition algorithm over
# distance to the camera x viewing angle (line of sight below the horizontal) x illumination.
# These numbers are hand-set placeholders shaped like the paper's trends (rate falls with distance,
# steep views and dim light); no recognition run has produced them. The search's unit tests use
# them to check the algorithms; runs use the calibrated search/detection_model.yaml
# (docs/search.md, "Detection table").
format: cogrec_detection_table_v1
calibrated: false
source: hand-set placeholder, not measured
interpolation: trilinear
distance_bins_m: [0.8, 1.5, 2.2, 3.0, 4.0]
angle_bins_deg: [0, 30, 60, 90]
light_bins: [0.2, 0.6, 1.0]
algorithms:
  - name: sift
    # detection_rate[distance][angle][light]
    detection_rate:
      - [[0.475, 0.807, 0.95], [0.451, 0.767, 0.902], [0.38, 0.646, 0.76], [0.285, 0.484, 0.57]]  # 0.8 m
      - [[0.45, 0.765, 0.9], [0.427, 0.727, 0.855], [0.36, 0.612, 0.72], [0.27, 0.459, 0.54]]  # 1.5 m
      - [[0.375, 0.637, 0.75], [0.356, 0.606, 0.712], [0.3, 0.51, 0.6], [0.225, 0.382, 0.45]]  # 2.2 m
      - [[0.275, 0.468, 0.55], [0.261, 0.444, 0.522], [0.22, 0.374, 0.44], [0.165, 0.281, 0.33]]  # 3.0 m
      - [[0.15, 0.255, 0.3], [0.142, 0.242, 0.285], [0.12, 0.204, 0.24], [0.09, 0.153, 0.18]]  # 4.0 m
  - name: color_histogram
    # detection_rate[distance][angle][light]
    detection_rate:
      - [[0.297, 0.68, 0.85], [0.283, 0.646, 0.807], [0.238, 0.544, 0.68], [0.178, 0.408, 0.51]]  # 0.8 m
      - [[0.287, 0.656, 0.82], [0.273, 0.623, 0.779], [0.23, 0.525, 0.656], [0.172, 0.394, 0.492]]  # 1.5 m
      - [[0.262, 0.6, 0.75], [0.249, 0.57, 0.712], [0.21, 0.48, 0.6], [0.157, 0.36, 0.45]]  # 2.2 m
      - [[0.227, 0.52, 0.65], [0.216, 0.494, 0.617], [0.182, 0.416, 0.52], [0.136, 0.312, 0.39]]  # 3.0 m
      - [[0.175, 0.4, 0.5], [0.166, 0.38, 0.475], [0.14, 0.32, 0.4], [0.105, 0.24, 0.3]]  # 4.0 m
