# The same talker and relay as composed.launch.yaml, one process each (DDS between them).
launch:
  - arg: {name: ns, default: /launch_test}
  - arg: {name: offset, default: "0.5"}
  - node:
      pkg: mpar
      exec: rt_test_talker
      name: talker
      namespace: $(var ns)
      param:
        - {name: count, value: 10}
  - node:
      pkg: mpar
      exec: rt_test_relay
      name: relay
      namespace: $(var ns)
      param:
        - from: $(dirname)/relay.params.yaml
        - {name: offset, value: $(var offset)}
