# Method 12 (beyond the paper): method 2 (the GA, a new random start each generation) with CMA-ES
# robots (docs/MODEL.md "The robots' optimiser"): every robot a fresh sample of CMA-ES, none
# surviving (no inter-generation fitness). 100 evaluations per generation, as method 2.
base: base.yaml
method: 12
robots:
  optimizer: cma
coevolution:
  scheme: ga_random
