version: 1
rate_hz: 1e12
tasks:
  - part: p
    grasp: {position: [0, 0, 0]}
    keyframes:
      - {t: 0, position: [0, 0, 0]}
      - {t: 1e9, position: [0, 0, 1]}
