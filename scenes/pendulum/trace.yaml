# Teaching trace: TCP poses in the world (metres, seconds), one CSV per task.
version: 1
tasks:
  - part: base_plate
    samples: trace_base_plate.csv
    samples_bytes: 38510
    samples_fnv1a: "1f495f9ebca98cbe"
    grasp_sample: 0
    release_sample: 243
  - part: pillar_left
    samples: trace_pillar_left.csv
    samples_bytes: 62701
    samples_fnv1a: "cf92f77599465ea8"
    grasp_sample: 0
    release_sample: 405
  - part: pillar_right
    samples: trace_pillar_right.csv
    samples_bytes: 56667
    samples_fnv1a: "a103125cf771a3c7"
    grasp_sample: 0
    release_sample: 369
  - part: post_left
    samples: trace_post_left.csv
    samples_bytes: 65739
    samples_fnv1a: "6bff3947bfc0ae15"
    grasp_sample: 0
    release_sample: 423
  - part: post_right
    samples: trace_post_right.csv
    samples_bytes: 58116
    samples_fnv1a: "5c38e07cee1fb98f"
    grasp_sample: 0
    release_sample: 378
  - part: pivot_post
    samples: trace_pivot_post.csv
    samples_bytes: 48207
    samples_fnv1a: "2980025bc8eead41"
    grasp_sample: 0
    release_sample: 324
  - part: crossbar
    samples: trace_crossbar.csv
    samples_bytes: 68573
    samples_fnv1a: "0a6e4f3fa5577801"
    grasp_sample: 0
    release_sample: 441
  - part: pendulum
    samples: trace_pendulum.csv
    samples_bytes: 39171
    samples_fnv1a: "4dd7d79019f4ff83"
    grasp_sample: 0
    release_sample: 243
  - part: cover
    samples: trace_cover.csv
    samples_bytes: 57986
    samples_fnv1a: "12ab118f1967beba"
    grasp_sample: 0
    release_sample: 378
