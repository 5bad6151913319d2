# Method 2: GA, a new random start each generation
base: base.yaml
method: 2
coevolution:
  scheme: ga_random
