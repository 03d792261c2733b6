# expect: YAML syntax error | found a YAML alias (*name) inside the node its anchor (&name) names | expected an alias after the end of the node it repeats
# An alias inside the node it names makes the tree a cycle: the key checks recursed until the stack
# ran out (a fuzzed case found it).
problem: dynamics
dimension: 1
bodies:
  - name: bar
    material: &copper
      library: *copper  #<<
time:
  end_time: 1.0e-6
