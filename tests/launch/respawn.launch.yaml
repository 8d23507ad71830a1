# A component that fails at construction, respawned: the launcher restarts it until stopped.
launch:
  - node:
      pkg: mpar
      exec: rt_test_faulty
      name: faulty
      namespace: /respawn_test
      respawn: true
      respawn_delay: 0.1
