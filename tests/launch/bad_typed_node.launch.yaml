# A string value that YAML reads as a list, for a parameter declared double: the node refuses it,
# naming this file, the entry, the node, the key and the rule.
launch:
  - node:
      pkg: mpar
      exec: rt_test_param_echo
      name: echo
      namespace: /bad_typed_node
      param:
        - {name: ratio, value: "[1.5, 2]"}
