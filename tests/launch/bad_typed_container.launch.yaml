# A string value that YAML reads as a double, for a parameter declared integer, in a container.
launch:
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: echo_container
      namespace: /bad_typed_container
      composable_node:
        - pkg: mpar
          plugin: mpar::rt_test::ParamEcho
          name: echo
          param:
            - {name: count, value: "2.5"}
