# A standalone component given a parameter it does not declare.
launch:
  - node:
      pkg: mpar
      exec: rt_test_relay
      name: relay
      namespace: /bad_param
      param:
        - {name: gian, value: 2.0}
