# Talker and relay composed in one container process (intra-process delivery).
launch:
  - arg: {name: ns, default: /launch_test}
  - arg: {name: offset, default: "0.5"}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: test_container
      namespace: $(var ns)
      composable_node:
        - pkg: mpar
          plugin: mpar::rt_test::Talker
          name: talker
          param:
            - {name: count, value: 10}
        - pkg: mpar
          plugin: mpar::rt_test::Relay
          name: relay
          param:
            - from: $(dirname)/relay.params.yaml
            - {name: offset, value: $(var offset)}
