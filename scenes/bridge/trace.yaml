# Teaching trace: TCP poses in the world (metres, seconds), one CSV per task.
version: 1
tasks:
  - part: post_a
    samples: trace_post_a.csv
    grasp_sample: 0
    release_sample: 324
  - part: post_b
    samples: trace_post_b.csv
    grasp_sample: 0
    release_sample: 441
  - part: beam
    samples: trace_beam.csv
    grasp_sample: 0
    release_sample: 342
  - part: tower
    samples: trace_tower.csv
    grasp_sample: 0
    release_sample: 333
