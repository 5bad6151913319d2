# Method 6: modified co-evolution (section 4.3, top 3)
base: base.yaml
method: 6
coevolution:
  scheme: modified
