# Method 5: standard co-evolution + fitness sharing + inter-generation fitness
base: base.yaml
method: 5
coevolution:
  scheme: standard
  sharing: true
  inter_generation: true
