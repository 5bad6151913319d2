# Method 1: GA, start fixed at the centre
base: base.yaml
method: 1
coevolution:
  scheme: ga_fixed
