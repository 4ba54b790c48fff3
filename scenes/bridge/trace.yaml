# Teaching trace: TCP poses in the world (metres, seconds), one CSV per task.
version: 1
tasks:
  - part: post_a
    samples: trace_post_a.csv
    samples_bytes: 49544
    samples_fnv1a: "c9da42156540f902"
    grasp_sample: 0
    release_sample: 324
  - part: post_b
    samples: trace_post_b.csv
    samples_bytes: 66298
    samples_fnv1a: "c4326b969ab26eda"
    grasp_sample: 0
    release_sample: 441
  - part: beam
    samples: trace_beam.csv
    samples_bytes: 52476
    samples_fnv1a: "982e6a0cbba0c5fe"
    grasp_sample: 0
    release_sample: 342
  - part: tower
    samples: trace_tower.csv
    samples_bytes: 49586
    samples_fnv1a: "36afdeb5d056e092"
    grasp_sample: 0
    release_sample: 333
