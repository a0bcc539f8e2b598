# A path controller (docs/formats.md), written by hand for path_run.test.
format: 1
path: path.yaml
segments:
  - waypoint: [0.7, 0.0]
    cpg_params: segment_0/cpg_params.yaml
    policy: ""
  - waypoint: [1.6, 0.3]
    cpg_params: segment_1/cpg_params.yaml
    policy: ""
