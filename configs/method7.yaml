# Method 7: modified co-evolution + fitness sharing
base: base.yaml
method: 7
coevolution:
  scheme: modified
  sharing: true
