# expect: YAML syntax error: the parser repeats here without reading on | expected YAML that parses
# Found by the case-file fuzzer (a timeout under its sanitizers: 10^6 values took 14 s to reach).
,N5tlsph12_GLOBAL__N_111A  #<<
