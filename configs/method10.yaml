# Method 10 (beyond the paper): standard co-evolution + competitive fitness sharing + a hall of
# fame + inter-generation fitness (docs/MODEL.md "Methods 9 and 10"). The robots see each new
# pattern once, not twice, so that the whole archive (20) fits in method 5's 6,000 evaluations:
# 100 x 20 + 100 x 20 x 1 + 100 x 20.
base: base.yaml
method: 10
coevolution:
  scheme: standard
  sharing: true
  pattern_sharing: competitive
  inter_generation: true
  robot_repeats: 1
  archive_size: 20
  archive_sample: 20
