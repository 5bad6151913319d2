# Method 11 (beyond the paper): method 8 (modified co-evolution + fitness sharing + inter-generation
# fitness) with CMA-ES robots (docs/MODEL.md "The robots' optimiser"): the patterns as method 8's,
# the robots sampled and updated by pycma's CMA-ES, the best 3 of a generation surviving with their
# record. 660 evaluations per generation at the paper's sizes, as method 8.
base: base.yaml
method: 11
robots:
  optimizer: cma
coevolution:
  scheme: modified
  sharing: true
  inter_generation: true
