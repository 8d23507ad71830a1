# A container whose second component throws at construction: the launch must fail at once.
launch:
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: faulty_container
      namespace: /faulty_test
      composable_node:
        - {pkg: mpar, plugin: mpar::rt_test::Talker, name: talker}
        - {pkg: mpar, plugin: mpar::rt_test::Faulty, name: faulty}
  - node:
      pkg: mpar
      exec: rt_test_relay
      name: relay
      namespace: /faulty_test
