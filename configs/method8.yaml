# Method 8: modified co-evolution + fitness sharing + inter-generation fitness
base: base.yaml
method: 8
coevolution:
  scheme: modified
  sharing: true
  inter_generation: true
