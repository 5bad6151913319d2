# Method 4: standard co-evolution + fitness sharing
base: base.yaml
method: 4
coevolution:
  scheme: standard
  sharing: true
