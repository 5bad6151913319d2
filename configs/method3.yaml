# Method 3: standard co-evolution (section 4.2)
base: base.yaml
method: 3
coevolution:
  scheme: standard
