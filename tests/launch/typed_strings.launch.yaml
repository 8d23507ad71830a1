# Parameter values written as strings are read as YAML, as ROS 2 launch reads them (issue 11,
# item 12): "2.25" is a double, "[a, b]" a string list, "'2.0'" the string 2.0. The same values
# once for a standalone process (-p name:=value) and once for a composed node (container spec).
launch:
  - arg: {name: ns, default: /typed_strings}
  - arg: {name: ratio, default: "0.75"}
  - node:
      pkg: mpar
      exec: rt_test_param_echo
      name: echo_node
      namespace: $(var ns)
      param:
        - {name: ratio, value: "2.25"}
        - {name: count, value: "7"}
        - {name: enabled, value: "true"}
        - {name: label, value: "'2.0'"}
        - {name: names, value: "[a, b]"}
        - {name: weights, value: "[0.5, 1, 2.5]"}
        - {name: ids, value: ["1", "2", "3"]}
        - {name: flags, value: "[true, false]"}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: echo_container
      namespace: $(var ns)
      composable_node:
        - pkg: mpar
          plugin: mpar::rt_test::ParamEcho
          name: echo_composed
          param:
            - {name: ratio, value: "$(var ratio)"}
            - {name: count, value: '-3'}
            - {name: enabled, value: "False"}
            - {name: label, value: "\"key: value\""}
            - {name: names, value: [x, 1, "2"]}
            - {name: weights, value: ["1", "2.5"]}
            - {name: ids, value: "[]"}
            - {name: flags, value: [True, "false"]}
